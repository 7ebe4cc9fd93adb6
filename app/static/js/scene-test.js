/* The bare 3D view of /scene-test (browser tests): attach the view to the scene page named by
 * its data-page. A file, not an inline script: the Content-Security-Policy allows only 'self'. */
(function () {
  const view = document.getElementById("view");
  window.scene = ScrewzmpScene.attach(view, view.dataset.page);
})();
