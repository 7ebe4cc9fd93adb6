/* screwzmp 3D scenes in the browser.
 *
 * Needs the meshcat viewer first:  <script src="/vendor/meshcat/main.min.js"></script>
 * then this file:                  <script src="/static/js/scene.js"></script>
 *
 *   const view = ScrewzmpScene.attach(element, pageId);            // or
 *   const view = ScrewzmpScene.attach(element, pageId, {controls: false});
 *
 * creates a MeshCat.Viewer filling `element` and connects it to the page's scene,
 * (meshcat's "Open Controls" panel, which covered the top of the view, is hidden; a small
 * "scene" button shows it, `controls: false` removes that button; a "reset view" button puts
 * the camera back where the server last framed it, view.resetView() does the same; option
 * `tools: false` shows neither button),
 * ws(s)://<host>/ws/scene/<pageId>. The server replays the current scene on every (re)connect
 * and then pushes meshcat commands (msgpack, one per binary message); the connection is
 * re-opened with a back-off when it drops. `pageId` is made by the page (1-64 of A-Z a-z 0-9 _ -;
 * ScrewzmpScene.newPageId() makes a random one) and is the id server code draws into
 * (app.scene_hub.hub.send(pageId, commands)).
 *
 * The returned view has:
 *   view.viewer        the MeshCat.Viewer
 *   view.applied       number of commands applied so far (replays included)
 *   view.rendered      the value `applied` had at the last render of the 3D view
 *   view.connected     true while the websocket is open
 *   view.whenApplied(n)  Promise resolved right after the first render that includes the
 *                      first n commands, with performance.now() then (for latency measurements)
 *   view.close()       close the connection and stop reconnecting
 *
 * Every time the websocket opens, `element` receives the DOM event "screwzmp-scene-connected"
 * (bubbling; detail {pageId, reconnect}). The server keeps a closed page's scene for a grace
 * period (30 s) and replays it; a page that was away longer gets an empty scene and may redraw
 * on this event when detail.reconnect is true.
 *
 * Labels: set_property "label" (a string) on a path shows that text in the page, as an HTML
 * label that follows the node's origin on screen (hidden with the node, removed with it);
 * set_property "label_color" (a CSS colour) colours it. screwzmp.scenes.label() builds these.
 *
 * Beyond meshcat's own commands it understands one convention: set_property "target" on
 * /Cameras/default/rotated/<object> sets the point the camera looks at and orbits about
 * (meshcat 0.3.2 has no set_target command), in the same (three.js, y-up) coordinates as its
 * "position"; screwzmp.scenes.camera_look_at(eye, target) builds both from world points.
 */
(function () {
  "use strict";

  function socketUrl(pageId) {
    const proto = location.protocol === "https:" ? "wss:" : "ws:";
    // batch=1: the server may put several commands in one frame (see onmessage)
    return proto + "//" + location.host + "/ws/scene/" + encodeURIComponent(pageId) + "?batch=1";
  }

  function element_dispatch(el, name, detail) {
    try {
      el.dispatchEvent(new CustomEvent(name, { detail, bubbles: true }));
    } catch (err) {
      console.error("screwzmp scene: a listener failed", err);
    }
  }

  function newPageId() {
    const bytes = new Uint8Array(12);
    (window.crypto || window.msCrypto).getRandomValues(bytes);
    return Array.from(bytes, (b) => b.toString(16).padStart(2, "0")).join("");
  }

  class SceneView {
    constructor(element, pageId, options) {
      options = options || {};
      if (!window.MeshCat) {
        throw new Error("load /vendor/meshcat/main.min.js before scene.js");
      }
      if (!/^[A-Za-z0-9_-]{1,64}$/.test(pageId)) {
        throw new Error("a page id is 1 to 64 letters, digits, '_' or '-': " + pageId);
      }
      this.element = element;
      this.pageId = pageId;
      this.applied = 0;
      this.connected = false;
      this.closed = false;
      this._waiters = [];
      this._retry = 200;

      if (getComputedStyle(element).position === "static") {
        element.style.position = "relative";
      }
      // meshcat puts its control panel in the parent of the pane: that is `element`
      const pane = document.createElement("div");
      pane.className = "screwzmp-scene-pane";
      pane.style.width = "100%";
      pane.style.height = "100%";
      pane.style.overflow = "hidden";
      element.appendChild(pane);
      this.pane = pane;

      const viewer = new MeshCat.Viewer(pane);
      this.viewer = viewer;
      // meshcat's "Open Controls" bar covered the top of the view: it is hidden, and a small
      // "scene" toggle of ours shows it (unless controls: false); "reset view" goes back to
      // the camera the server framed (the last camera position/target it sent)
      if (viewer.gui) viewer.gui.domElement.style.display = "none";
      this._home = {};
      if (options.tools !== false) this._tools(options.controls !== false);
      // size the 3D view to its element (meshcat uses the window height by default)
      const setSize = viewer.set_3d_pane_size.bind(viewer);
      viewer.set_3d_pane_size = (w, h) =>
        setSize(w === undefined ? pane.clientWidth || 1 : w, h === undefined ? pane.clientHeight || 1 : h);
      if (window.ResizeObserver) {
        this._resize = new ResizeObserver(() => viewer.set_3d_pane_size());
        this._resize.observe(pane);
      }
      viewer.set_3d_pane_size();

      this._labels = new Map();
      requestAnimationFrame(() => this._placeLabels());

      // count what has been drawn: meshcat renders in its own animation loop when dirty
      this.rendered = 0;
      this._renders = []; // [applied, time] of the last renders (when a count was first drawn)
      const render = viewer.render.bind(viewer);
      viewer.render = () => {
        render();
        this._rendered();
      };

      const handle = viewer.handle_command.bind(viewer);
      viewer.handle_command = (cmd) => {
        handle(cmd);
        this._after(cmd);
      };
      this._connect();
    }

    _tools(withTree) {
      const bar = document.createElement("div");
      bar.className = "scene-tools";
      const reset = document.createElement("button");
      reset.type = "button";
      reset.className = "reset-view";
      reset.textContent = "reset view";
      reset.title = "back to the view this step was framed with";
      reset.addEventListener("click", () => this.resetView());
      bar.appendChild(reset);
      if (withTree && this.viewer.gui) {
        const tree = document.createElement("button");
        tree.type = "button";
        tree.className = "scene-tree";
        tree.textContent = "scene";
        tree.title = "meshcat's scene tree and settings";
        tree.setAttribute("aria-pressed", "false");
        tree.addEventListener("click", () => {
          const el = this.viewer.gui.domElement;
          const show = el.style.display === "none";
          el.style.display = show ? "" : "none";
          if (show) { el.style.top = "32px"; this.viewer.gui.open(); }
          tree.setAttribute("aria-pressed", String(show));
        });
        bar.appendChild(tree);
      }
      this.element.appendChild(bar);
      this.toolbar = bar;
    }

    /* Put the camera back where the server last framed it. */
    resetView() {
      const cam = "/Cameras/default/rotated/<object>";
      for (const prop of ["position", "target"]) {
        if (this._home[prop]) {
          this.viewer.handle_command({ type: "set_property", path: cam, property: prop, value: this._home[prop] });
        }
      }
      this.viewer.set_dirty();
    }

    _after(cmd) {
      const isCam = cmd.type === "set_property" && /^\/Cameras\/default\/rotated\/<object>$/.test(cmd.path);
      if (isCam && (cmd.property === "position" || cmd.property === "target")) {
        this._home[cmd.property] = cmd.value;
      }
      if (isCam && cmd.property === "target") {
        const v = cmd.value;
        this.viewer.controls.target.set(v[0], v[1], v[2]);
        this.viewer.controls.update();
      } else if (cmd.type === "set_property" && (cmd.property === "label" || cmd.property === "label_color")) {
        this._setLabel(cmd.path, cmd.property, cmd.value);
      } else if (cmd.type === "delete") {
        const p = cmd.path.replace(/\/+$/, "");
        for (const key of Array.from(this._labels.keys())) {
          if (key === p || key.startsWith(p + "/")) {
            this._labels.get(key).div.remove();
            this._labels.delete(key);
          }
        }
      }
      this.applied += 1;
      this.viewer.set_dirty();
    }

    _rendered() {
      const now = performance.now();
      if (this.applied !== this.rendered) {
        this._renders.push([this.applied, now]);
        if (this._renders.length > 64) this._renders.shift();
      }
      this.rendered = this.applied;
      if (this._waiters.length) {
        const ready = this._waiters.filter((w) => this.rendered >= w.n);
        this._waiters = this._waiters.filter((w) => this.rendered < w.n);
        ready.forEach((w) => w.resolve(now));
      }
    }

    _setLabel(path, prop, value) {
      let entry = this._labels.get(path);
      if (!entry) {
        const div = document.createElement("div");
        div.className = "screwzmp-scene-label";
        div.style.cssText = "position:absolute;left:0;top:0;pointer-events:none;white-space:nowrap;" +
          "font:600 13px/1.2 system-ui,sans-serif;color:#222;padding:1px 4px;border-radius:3px;" +
          "background:rgba(255,255,255,0.7);transform:translate(6px,-50%);display:none";
        this.element.appendChild(div);
        const parts = path.split("/").filter((x) => x.length > 0);
        entry = { div, node: this.viewer.scene_tree.find(parts) };
        this._labels.set(path, entry);
      }
      if (prop === "label") entry.div.textContent = String(value);
      else entry.div.style.color = String(value);
    }

    _placeLabels() {
      requestAnimationFrame(() => this._placeLabels());
      if (this._labels.size === 0) return;
      const THREE = MeshCat.THREE;
      const cam = this.viewer.camera;
      const w = this.pane.clientWidth, h = this.pane.clientHeight;
      const v = new THREE.Vector3();
      for (const entry of this._labels.values()) {
        let obj = entry.node.object, shown = !!entry.div.textContent;
        for (let o = obj; o && shown; o = o.parent) shown = o.visible;
        if (shown) {
          obj.updateWorldMatrix(true, false);
          v.setFromMatrixPosition(obj.matrixWorld).project(cam);
          shown = v.z < 1 && v.z > -1 && Math.abs(v.x) <= 1.05 && Math.abs(v.y) <= 1.05;
        }
        entry.div.style.display = shown ? "block" : "none";
        if (shown) {
          entry.div.style.left = ((v.x + 1) / 2 * w).toFixed(1) + "px";
          entry.div.style.top = ((1 - v.y) / 2 * h).toFixed(1) + "px";
        }
      }
    }

    _connect() {
      if (this.closed) return;
      const ws = new WebSocket(socketUrl(this.pageId));
      ws.binaryType = "arraybuffer";
      this.socket = ws;
      this.viewer.connection = ws; // meshcat answers capture_image on it
      ws.onopen = () => {
        this.connected = true;
        this._retry = 200;
        this.connections = (this.connections || 0) + 1;
        // pages may listen to redraw after a long outage (the server frees a closed page's
        // scene after its grace period): detail.reconnect is true from the second open on
        element_dispatch(this.element, "screwzmp-scene-connected",
                         { pageId: this.pageId, reconnect: this.connections > 1 });
      };
      ws.onmessage = (msg) => {
        const data = new Uint8Array(msg.data);
        // a batched frame (app/scene_hub.py, BATCH_MARK): 0xC1, then [length (4 bytes, big-
        // endian), msgpack command] for each; all applied in this task, so drawn in one frame
        const parts = [];
        if (data[0] === 0xc1) {
          const dv = new DataView(data.buffer, data.byteOffset, data.byteLength);
          for (let i = 1; i + 4 <= data.length;) {
            const n = dv.getUint32(i);
            parts.push(data.slice(i + 4, i + 4 + n));  // a copy: each command at offset 0, as unbatched
            i += 4 + n;
          }
        } else {
          parts.push(data);
        }
        for (const p of parts) {
          try {
            this.viewer.handle_command_bytearray(p);
          } catch (err) {
            console.error("screwzmp scene: a command could not be applied", err);
          }
        }
      };
      ws.onclose = () => {
        this.connected = false;
        if (this.closed) return;
        setTimeout(() => this._connect(), this._retry);
        this._retry = Math.min(this._retry * 2, 3000);
      };
    }

    whenApplied(n) {
      return new Promise((resolve) => {
        if (this.rendered >= n) {
          // already drawn: the time of the first render that included command n
          const hit = this._renders.find((r) => r[0] >= n);
          resolve(hit ? hit[1] : performance.now());
        } else {
          this._waiters.push({ n, resolve });
          this.viewer.set_dirty();
        }
      });
    }

    close() {
      this.closed = true;
      if (this._resize) this._resize.disconnect();
      if (this.socket) this.socket.close();
    }
  }

  window.ScrewzmpScene = {
    attach(element, pageId, options) {
      return new SceneView(element, pageId, options);
    },
    newPageId,
    socketUrl,
  };
})();
