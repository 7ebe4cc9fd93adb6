/* Play / pause for the gait replay (lesson 10): steps the time slider "t" and lets the course's
 * own update loop (one request in flight, the latest values win) redraw the scene. The time
 * advances with the wall clock, so the replay runs in real time however fast the server answers;
 * "speed" slows it down. */
(function () {
  const Course = (window.ScrewzmpCourse = window.ScrewzmpCourse || {});
  Course.widgetHooks = Course.widgetHooks || {};

  function attach(el) {
    if (el._play) return;
    const ctl = el.querySelector('[data-control="t"]');
    if (!ctl) return;
    const inp = ctl.querySelector("input[type=range]");
    const bar = document.createElement("div");
    bar.className = "replay-bar";
    const btn = document.createElement("button");
    btn.type = "button";
    btn.className = "replay-play";
    btn.textContent = "▶ play";
    btn.setAttribute("aria-label", "play the trial");
    const speed = document.createElement("select");
    speed.className = "replay-speed";
    [["1", "real time"], ["0.5", "½ speed"], ["0.25", "¼ speed"], ["0.1", "1/10 speed"]].forEach(([v, l]) => {
      const o = document.createElement("option");
      o.value = v; o.textContent = l;
      if (v === "0.25") o.selected = true;
      speed.appendChild(o);
    });
    speed.addEventListener("input", (ev) => ev.stopPropagation());
    speed.addEventListener("change", (ev) => ev.stopPropagation());
    bar.append(btn, speed);
    ctl.appendChild(bar);
    // the time is kept unrounded in `pos`: rounding each frame's small advance to the slider's
    // step would lose it at a high frame rate (60 fps x 1/4 speed = 4 ms per frame < 10 ms step)
    let timer = null, last = 0, pos = 0;
    function stop() {
      if (timer) cancelAnimationFrame(timer);
      timer = null;
      btn.textContent = "▶ play";
      el.dataset.playing = "false";
    }
    function tick(now) {
      const dt = (now - last) / 1000;
      last = now;
      const max = Number(inp.max), min = Number(inp.min), step = Number(inp.step) || 0.01;
      pos += dt * Number(speed.value);
      if (pos > max) pos = min;
      const shown = String(Math.round(pos / step) * step);
      if (inp.value !== shown) {
        inp.value = shown;
        inp.dispatchEvent(new Event("input", { bubbles: true }));
      }
      timer = requestAnimationFrame(tick);
    }
    btn.addEventListener("click", () => {
      if (timer) { stop(); return; }
      btn.textContent = "❚❚ pause";
      el.dataset.playing = "true";
      last = performance.now();
      pos = Number(inp.value);
      timer = requestAnimationFrame(tick);
    });
    inp.addEventListener("pointerdown", stop);
    el._play = { start: () => { if (!timer) btn.click(); }, stop };
  }

  Course.widgetHooks["gait_replay"] = {
    afterUpdate(el) { attach(el); },
  };
})();
