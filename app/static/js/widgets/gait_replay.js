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
    let timer = null, last = 0;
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
      let t = Number(inp.value) + dt * Number(speed.value);
      if (t > max) t = min;
      inp.value = String(Math.round(t / step) * step);
      inp.dispatchEvent(new Event("input", { bubbles: true }));
      timer = requestAnimationFrame(tick);
    }
    btn.addEventListener("click", () => {
      if (timer) { stop(); return; }
      btn.textContent = "❚❚ pause";
      el.dataset.playing = "true";
      last = performance.now();
      timer = requestAnimationFrame(tick);
    });
    inp.addEventListener("pointerdown", stop);
    el._play = { start: () => { if (!timer) btn.click(); }, stop };
  }

  Course.widgetHooks["gait_replay"] = {
    afterUpdate(el) { attach(el); },
  };
})();
