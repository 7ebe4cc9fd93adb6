// The bare 3D page of the browser tests (GET /scene-test): attach the one view to its scene.
// A file of its own, not an inline script: the app's Content-Security-Policy allows no inline script.
(function () {
  const view = document.getElementById("view");
  window.scene = ScrewzmpScene.attach(view, view.dataset.page);
})();
