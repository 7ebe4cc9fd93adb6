/* screwzmp course pages: widgets, exercises and the learner's progress (localStorage).
 *
 * Widgets: every <section class="widget"> gets its own scene id; control moves are sent to
 * POST /api/widgets/{name} (at most one request in flight, the latest values win); the server
 * pushes the scene commands to that scene over the websocket (scene.js) and answers numbers,
 * plots (plotly.js), legend and a status line, rendered here.
 * Exercises: answers are checked by POST /api/lessons/{slug}/exercises/{id}/check; the page
 * never knows the answers. Done exercises are remembered in localStorage.
 */
(function () {
  "use strict";

  const STORE = "screwzmp.progress.v1";

  function loadProgress() {
    try { return JSON.parse(localStorage.getItem(STORE) || "{}") || {}; }
    catch (e) { return {}; }
  }
  function saveDone(lesson, exercise) {
    const p = loadProgress();
    p[lesson] = p[lesson] || {};
    if (!p[lesson][exercise]) p[lesson][exercise] = new Date().toISOString();
    localStorage.setItem(STORE, JSON.stringify(p));
  }
  function doneCount(lesson) { return Object.keys(loadProgress()[lesson] || {}).length; }

  function uid() {
    if (window.crypto && crypto.randomUUID) return crypto.randomUUID().replace(/-/g, "");
    return Math.random().toString(36).slice(2) + Date.now().toString(36);
  }

  function fmt(v, digits) {
    if (v === null || v === undefined) return "—";
    if (Array.isArray(v)) {
      // rounding noise (1e-17 next to 0.1, or a point at the origin computed as 7e-17) reads
      // as zero in a vector
      const big = Math.max(0, ...v.map((x) => (typeof x === "number" && isFinite(x) ? Math.abs(x) : 0)));
      const noise = (x) => typeof x === "number" && (Math.abs(x) < 1e-12 * big || Math.abs(x) < 1e-15);
      return "(" + v.map((x) => fmt(noise(x) ? 0 : x, digits)).join(", ") + ")";
    }
    if (typeof v !== "number") return String(v);
    if (!isFinite(v)) return "—";
    const a = Math.abs(v);
    if (a !== 0 && (a >= 1e5 || a < Math.pow(10, -digits))) return v.toExponential(Math.max(1, digits - 1));
    let s = v.toFixed(digits);
    if (/^-0\.?0*$/.test(s)) s = s.slice(1); // no "-0.000"
    return s;
  }

  // A busy server answers 503 with Retry-After (its queue of heavy work is full): say so through
  // onBusy(seconds) and send the same request again after that many seconds (plus a random
  // second, so that a class does not come back all at once), up to 30 times.
  async function postJSON(url, body, onBusy) {
    let r;
    for (let attempt = 0; ; attempt++) {
      r = await fetch(url, {
        method: "POST",
        headers: { "content-type": "application/json" },
        body: JSON.stringify(body),
      });
      if (r.status !== 503 || attempt >= 30) break;
      const wait = Math.min(30, Math.max(1, Number(r.headers.get("retry-after")) || 2));
      if (onBusy) onBusy(wait);
      await new Promise((resolve) => setTimeout(resolve, (wait + Math.random()) * 1000));
    }
    let data = null;
    try { data = await r.json(); } catch (e) { data = null; }
    return { ok: r.ok, status: r.status, data };
  }

  const Course = (window.ScrewzmpCourse = window.ScrewzmpCourse || {});
  Course.widgetHooks = Course.widgetHooks || {};
  Course.stats = { updates: [] };

  /* ------------------------------------------------------------------ widgets */

  function sliderText(inp) {
    const step = Number(inp.step) || 0.01;
    const dec = Math.max(0, Math.min(4, Math.ceil(-Math.log10(step) - 1e-9) + (step < 1 && Math.abs(Math.log10(step) % 1) > 1e-6 ? 1 : 0)));
    return Number(Number(inp.value).toFixed(dec)).toString();
  }

  function controlValues(form) {
    const values = {};
    form.querySelectorAll("[data-control]").forEach((c) => {
      const id = c.dataset.control;
      if (c.classList.contains("slider")) {
        const inp = c.querySelector("input[type=range]");
        values[id] = Number(inp.value);
      } else if (c.classList.contains("select")) {
        values[id] = c.querySelector("select").value;
      } else if (c.classList.contains("steps")) {
        const r = c.querySelector("input[type=radio]:checked");
        if (r) values[id] = r.value;
      } else if (c.classList.contains("checkbox")) {
        values[id] = c.querySelector("input[type=checkbox]").checked;
      }
    });
    return values;
  }

  // The rows follow the order of `numbers` on every answer: a number that appears later (a
  // force plate becoming loaded) takes its place among the others instead of going to the end.
  function renderNumbers(dl, numbers) {
    const seen = new Set(numbers.map((n) => n.id));
    dl.querySelectorAll("[data-number]").forEach((row) => {
      if (!seen.has(row.dataset.number)) row.remove();
    });
    numbers.forEach((n, idx) => {
      let row = dl.querySelector(`[data-number="${CSS.escape(n.id)}"]`);
      if (!row) {
        row = document.createElement("div");
        row.className = "number";
        row.dataset.number = n.id;
        row.innerHTML = "<dt></dt><dd><span class=\"value\"></span> <span class=\"unit\"></span></dd>";
      }
      const at = dl.querySelectorAll(":scope > [data-number]")[idx];
      if (at !== row) dl.insertBefore(row, at || null);
      const dt = row.querySelector("dt");
      if (dt.dataset.label !== n.label) { dt.innerHTML = n.label; dt.dataset.label = n.label; }
      row.querySelector(".value").textContent = fmt(n.value, n.digits);
      row.querySelector(".unit").textContent = n.unit || "";
    });
  }

  const PLOT_LAYOUT = {
    margin: { l: 60, r: 20, t: 40, b: 50 },
    font: { family: "system-ui, sans-serif", size: 13 },
    paper_bgcolor: "rgba(0,0,0,0)",
    plot_bgcolor: "#fbfbfd",
    height: 320,
  };

  // A plot title wider than the plot is cut off by plotly: break it into lines that fit
  // (about 7.5 px per character at plotly's title size) and make room above the plot.
  function fitTitle(layout, width) {
    const t = layout.title;
    const text = typeof t === "string" ? t : t && t.text;
    if (!text || text.includes("<br>")) return;
    const size = (t && t.font && t.font.size) || 17;
    const perLine = Math.max(20, Math.floor((width - 60) / (0.5 * size)));
    if (text.length <= perLine) return;
    const words = text.split(" ");
    const lines = [""];
    for (const w of words) {
      const cur = lines[lines.length - 1];
      if (cur && (cur + " " + w).length > perLine) lines.push(w);
      else lines[lines.length - 1] = cur ? cur + " " + w : w;
    }
    layout.title = Object.assign({}, typeof t === "string" ? {} : t, { text: lines.join("<br>") });
    const m = Object.assign({ t: 50 }, layout.margin || {});
    m.t = Math.max(m.t || 0, 24 + lines.length * size * 1.25);
    layout.margin = m;
  }

  /* Resolves once the 3D view has drawn `n` commands (view.whenApplied), or after 300 ms
     (a hidden tab draws no frames; a reconnect may have replayed instead). */
  function sceneDrawn(view, n) {
    return Promise.race([view.whenApplied(n), new Promise((resolve) => setTimeout(resolve, 300))]);
  }

  function renderPlots(box, plots) {
    if (!window.Plotly) return;
    const seen = new Set();
    plots.forEach((p) => {
      seen.add(p.id);
      let div = box.querySelector(`[data-plot="${CSS.escape(p.id)}"]`);
      if (!div) {
        div = document.createElement("div");
        div.className = "plot";
        div.dataset.plot = p.id;
        box.appendChild(div);
      }
      // a figure the move did not change is not redrawn (Plotly's redraw costs tens of ms)
      const key = JSON.stringify([p.data, p.layout, box.clientWidth]);
      if (div._figure === key) return;
      div._figure = key;
      const layout = Object.assign({}, PLOT_LAYOUT, p.layout || {});
      fitTitle(layout, box.clientWidth || 700);
      Plotly.react(div, p.data, layout, { displayModeBar: false, responsive: true });
    });
    box.querySelectorAll("[data-plot]").forEach((d) => {
      if (!seen.has(d.dataset.plot)) { Plotly.purge(d); d.remove(); }
    });
  }

  function renderLegend(ul, legend) {
    ul.innerHTML = legend
      .map((li) => `<li><span class="swatch" style="background:${li.color}"></span><span>${li.label}</span></li>`)
      .join("");
  }

  function followJob(el, jobId) {
    const box = el.querySelector(".widget-progress");
    const bar = box.querySelector("progress");
    const text = box.querySelector("span");
    box.hidden = false;
    bar.value = 0;
    text.textContent = "starting…";
    const es = new EventSource(`/api/jobs/${jobId}/events`);
    es.onmessage = (ev) => {
      const s = JSON.parse(ev.data);
      bar.value = s.fraction;
      text.textContent = s.message;
      if (["done", "failed", "cancelled"].includes(s.state)) { es.close(); box.hidden = true; }
    };
    es.onerror = () => { es.close(); };
    return es;
  }

  function initWidget(el) {
    const name = el.dataset.widget;
    const inst = el.dataset.instance;
    const params = JSON.parse(el.dataset.params || "{}");
    const form = el.querySelector(".widget-controls");
    // (no inline onsubmit: the Content-Security-Policy allows no inline script)
    form.addEventListener("submit", (ev) => ev.preventDefault());
    const sceneEl = el.querySelector(".scene");
    const status = el.querySelector(".widget-status");
    const pageId = uid().slice(0, 24) + "-" + inst;
    el.dataset.page = pageId;
    if (window.ScrewzmpScene && sceneEl) {
      try { el._view = window.ScrewzmpScene.attach(sceneEl, pageId); }
      catch (e) { status.textContent = "The 3D view could not start: " + e; }
    } else if (sceneEl) {
      sceneEl.classList.add("no-scene");
    }
    // After a long outage (laptop asleep) the server has freed this page's scene and replays
    // nothing: redraw by sending the controls again (quick widgets only; a long computation
    // waits for the learner's next move).
    if (sceneEl) {
      sceneEl.addEventListener("screwzmp-scene-connected", (ev) => {
        if (ev.detail && ev.detail.reconnect && el.dataset.long !== "true") schedule();
      });
    }

    let seq = 0;
    let inflight = false;
    let pending = false;
    let lastInput = performance.now();

    async function send() {
      inflight = true;
      pending = false;
      const mySeq = ++seq;
      const t0 = performance.now();
      const lessonSlug = (document.querySelector("article.lesson") || {}).dataset;
      const body = { values: controlValues(form), page: pageId, seq: mySeq };
      if (lessonSlug && lessonSlug.lesson) { body.lesson = lessonSlug.lesson; body.instance = inst; }
      else body.params = params;
      let url = `/api/widgets/${encodeURIComponent(name)}`;
      let es = null;
      if (el.dataset.long === "true") {
        const job = uid().slice(0, 32);
        url += `?job=${job}`;
        es = followJob(el, job);
      }
      el.classList.add("busy");
      const applied0 = el._view ? el._view.applied : 0;
      try {
        const r = await postJSON(url, body, (s) => {
          status.classList.remove("error");
          status.textContent = `The server is busy with other learners' computations: trying again in ${s} s…`;
        });
        if (r.ok && r.data) {
          renderNumbers(el.querySelector(".widget-numbers"), r.data.numbers);
          renderLegend(el.querySelector(".legend"), r.data.legend);
          // the 3D view first: the server pushed this move's commands on the websocket before
          // answering, but the browser hands them to the page one task at a time, and Plotly's
          // redraw and paint (tens to hundreds of ms) would hold the rest of them back
          if (el._view && r.data.scene_forwarded) await sceneDrawn(el._view, applied0 + r.data.scene_forwarded);
          renderPlots(el.querySelector(".widget-plots"), r.data.plots);
          status.classList.toggle("error", !!r.data.error);
          status.innerHTML = r.data.error || r.data.message || "";
          const hook = Course.widgetHooks[name];
          if (hook && hook.afterUpdate) hook.afterUpdate(el, r.data);
          const t1 = performance.now();
          Course.stats.updates.push({ widget: inst, seq: mySeq, sent: t0, input: lastInput, answered: t1, server_ms: r.data.server_ms });
          el.dataset.updated = String(mySeq);
          el.dispatchEvent(new CustomEvent("widget-updated", { detail: r.data }));
        } else {
          status.classList.add("error");
          status.textContent = (r.data && r.data.detail) || `the server answered ${r.status}`;
        }
      } catch (e) {
        status.classList.add("error");
        status.textContent = "The server could not be reached: " + e;
      } finally {
        if (es) { es.close(); el.querySelector(".widget-progress").hidden = true; }
        el.classList.remove("busy");
        inflight = false;
        if (pending) send();
      }
    }

    function schedule() {
      lastInput = performance.now();
      if (inflight) { pending = true; return; }
      send();
    }

    function setControl(id, v) {
      const c = form.querySelector(`[data-control="${CSS.escape(id)}"]`);
      if (!c) return;
      if (c.classList.contains("slider")) {
        const inp = c.querySelector("input[type=range]");
        inp.value = v;
        c.querySelector("output").textContent = sliderText(inp);
      } else if (c.classList.contains("select")) {
        c.querySelector("select").value = v;
      } else if (c.classList.contains("steps")) {
        c.querySelectorAll("input[type=radio]").forEach((r) => { r.checked = r.value === String(v); });
      } else if (c.classList.contains("checkbox")) {
        c.querySelector("input[type=checkbox]").checked = !!v;
      }
    }
    const presetSel = form.querySelector(".preset-select");
    if (presetSel) {
      presetSel.addEventListener("change", (ev) => {
        ev.stopPropagation();
        const opt = presetSel.selectedOptions[0];
        if (!opt || !opt.dataset.values) return;
        const vals = JSON.parse(opt.dataset.values);
        Object.keys(vals).forEach((k) => setControl(k, vals[k]));
        schedule();
      });
      presetSel.addEventListener("input", (ev) => ev.stopPropagation());
    }
    el._setControl = setControl;

    form.addEventListener("input", (ev) => {
      if (ev.target.classList.contains("preset-select")) return;
      const c = ev.target.closest("[data-control]");
      if (c && c.classList.contains("slider")) {
        const inp = c.querySelector("input[type=range]");
        c.querySelector("output").textContent = sliderText(inp);
      }
      schedule();
    });
    form.addEventListener("change", (ev) => {
      if (ev.target.classList.contains("preset-select")) return;
      if (ev.target.type === "radio" || ev.target.type === "checkbox" || ev.target.tagName === "SELECT") schedule();
    });
    el._send = schedule;
    form.querySelectorAll(".control.slider[data-play]").forEach((c) => initPlayer(el, c, schedule));
    send();
  }

  /* A time slider's player (app.widgets.Control.play): play / pause; while playing, the next
   * value is set when the previous update has been answered (a slow widget shows fewer frames,
   * never a backlog); moving the slider by hand pauses it. Everything drawn (3D scene, plot
   * cursors) comes from the slider's value, so the view and the plots stay in step. */
  function initPlayer(el, c, schedule) {
    const inp = c.querySelector("input[type=range]");
    const out = c.querySelector("output");
    const lo = Number(inp.min), hi = Number(inp.max), step = Number(inp.step) || (hi - lo) / 100;
    const duration = Math.max(0.1, Number(c.dataset.play)) * 1000;  // ms for min -> max
    const btn = document.createElement("button");
    btn.type = "button";
    btn.className = "play";
    btn.setAttribute("aria-label", "play the time axis");
    c.appendChild(btn);
    let playing = false, t0 = 0, v0 = lo;
    const show = () => { btn.textContent = playing ? "❚❚ pause" : "▶ play"; btn.setAttribute("aria-pressed", String(playing)); };
    const stop = () => { playing = false; el.dataset.playing = "false"; show(); };
    function tick() {
      if (!playing) return;
      const v = Math.min(hi, v0 + (performance.now() - t0) / duration * (hi - lo));
      const snapped = Math.min(hi, lo + Math.round((v - lo) / step) * step);
      if (Number(inp.value) !== snapped) {
        inp.value = snapped;
        out.textContent = sliderText(inp);
        el.dataset.playTime = String(snapped);
        schedule();
      }
      if (snapped >= hi) { stop(); return; }
      if (el.classList.contains("busy")) setTimeout(tick, 20);  // wait for the answer
      else requestAnimationFrame(tick);
    }
    btn.addEventListener("click", () => {
      if (playing) { stop(); return; }
      if (Number(inp.value) >= hi - step / 2) { inp.value = lo; out.textContent = sliderText(inp); }
      playing = true; el.dataset.playing = "true"; show();
      v0 = Number(inp.value); t0 = performance.now();
      tick();
    });
    inp.addEventListener("input", (ev) => { if (ev.isTrusted && playing) stop(); });
    el._player = { play: () => { if (!playing) btn.click(); }, pause: stop, get playing() { return playing; } };
    show();
  }

  /* ---------------------------------------------------------------- exercises */

  function parseNumber(s) {
    if (typeof s !== "string") return NaN;
    const t = s.trim().replace(",", ".").replace("−", "-");
    if (t === "" || !/^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$/.test(t)) return NaN;
    return Number(t);
  }

  function markDone(ex, done) {
    ex.classList.toggle("done", done);
  }

  function updateLessonProgress() {
    const art = document.querySelector("article.lesson");
    if (!art) return;
    const total = Number(art.dataset.exercises || 0);
    const ids = new Set(Array.from(document.querySelectorAll(".exercise")).map((e) => e.dataset.exercise));
    const done = Object.keys(loadProgress()[art.dataset.lesson] || {}).filter((k) => ids.has(k)).length;
    const p = document.querySelector(".lesson-progress");
    if (p && total) p.textContent = `${done} of ${total} exercise${total === 1 ? "" : "s"} done`;
    if (p) p.classList.toggle("complete", total > 0 && done === total);
  }

  function initPick(ex, pad) {
    // a clickable square of the ground plane seen from above (x right, y up), range ±R metres
    const R = Number(pad.dataset.range || 0.3);
    const size = 220;
    const svgNS = "http://www.w3.org/2000/svg";
    const svg = document.createElementNS(svgNS, "svg");
    svg.setAttribute("viewBox", `0 0 ${size} ${size}`);
    svg.setAttribute("width", size);
    svg.setAttribute("height", size);
    let grid = "";
    for (let i = 0; i <= 6; i++) {
      const p = (i * size) / 6;
      grid += `<line x1="${p}" y1="0" x2="${p}" y2="${size}" class="g"/><line x1="0" y1="${p}" x2="${size}" y2="${p}" class="g"/>`;
    }
    svg.innerHTML = grid +
      `<line x1="${size / 2}" y1="0" x2="${size / 2}" y2="${size}" class="axis"/>` +
      `<line x1="0" y1="${size / 2}" x2="${size}" y2="${size / 2}" class="axis"/>` +
      `<text x="${size - 4}" y="${size / 2 - 4}" text-anchor="end">x</text>` +
      `<text x="${size / 2 + 4}" y="12">y</text>` +
      `<text x="4" y="${size - 4}">±${R} m</text>` +
      `<circle r="5" class="mark" visibility="hidden"/>`;
    pad.appendChild(svg);
    svg.addEventListener("click", (ev) => {
      const box = svg.getBoundingClientRect();
      const u = (ev.clientX - box.left) / box.width;
      const v = (ev.clientY - box.top) / box.height;
      // seen from above (z towards the viewer): x to the right, y up
      const x = (u - 0.5) * 2 * R;
      const y = (0.5 - v) * 2 * R;
      const mark = svg.querySelector(".mark");
      mark.setAttribute("cx", u * size);
      mark.setAttribute("cy", v * size);
      mark.setAttribute("visibility", "visible");
      const c0 = ex.querySelector("input[name=c0]");
      const c1 = ex.querySelector("input[name=c1]");
      const c2 = ex.querySelector("input[name=c2]");
      if (c0) c0.value = x.toFixed(3);
      if (c1) c1.value = y.toFixed(3);
      if (c2 && c2.value === "") c2.value = "0";
    });
  }

  /* Escalating hints: the page counts the learner's wrong attempts per exercise (in
   * localStorage, beside the progress: per browser, surviving a reload) and sends the number
   * of this attempt with every check; the server picks the hint's rung from it and says when
   * the solution may be shown. Nothing about the answer is stored here. */
  const ATTEMPTS = "screwzmp.attempts.v1";
  function loadAttempts() {
    try { return JSON.parse(localStorage.getItem(ATTEMPTS) || "{}") || {}; }
    catch (e) { return {}; }
  }
  function attemptsOf(lesson, id) { return ((loadAttempts()[lesson] || {})[id]) || 0; }
  function setAttempts(lesson, id, n) {
    const a = loadAttempts();
    a[lesson] = a[lesson] || {};
    a[lesson][id] = n;
    localStorage.setItem(ATTEMPTS, JSON.stringify(a));
  }

  function widgetValue(w, id) {
    // the current value of a widget control (by the widget's form names)
    const form = w && w.querySelector(".widget-controls");
    if (!form) return undefined;
    const vals = controlValues(form);
    return vals[id];
  }

  function designAnswer(ex) {
    const out = {};
    let bad = null;
    ex.querySelectorAll(".design-field").forEach((lab) => {
      const id = lab.dataset.field;
      const inp = lab.querySelector("input, select");
      if (inp.type === "checkbox") out[id] = inp.checked;
      else if (inp.tagName === "SELECT") out[id] = inp.value;
      else {
        const v = parseNumber(inp.value);
        if (isNaN(v)) bad = id;
        out[id] = v;
      }
    });
    return bad ? null : out;
  }

  function initDesign(ex) {
    const box = ex.querySelector(".design-fields");
    if (!box) return;
    const widget = document.getElementById("widget-" + box.dataset.widget);
    const fixed = JSON.parse(box.dataset.fixed || "{}");
    const take = ex.querySelector(".design-take");
    if (take) take.addEventListener("click", () => {
      box.querySelectorAll(".design-field").forEach((lab) => {
        const v = widgetValue(widget, lab.dataset.field);
        if (v === undefined) return;
        const inp = lab.querySelector("input, select");
        if (inp.type === "checkbox") inp.checked = !!v;
        else inp.value = String(v);
      });
    });
    const setup = ex.querySelector(".design-setup");
    if (setup) setup.addEventListener("click", () => {
      if (!widget || !widget._setControl) return;
      Object.keys(fixed).forEach((k) => widget._setControl(k, fixed[k]));
      box.querySelectorAll(".design-field").forEach((lab) => {
        const inp = lab.querySelector("input, select");
        widget._setControl(lab.dataset.field, inp.type === "checkbox" ? inp.checked : inp.value);
      });
      widget._send();
      widget.scrollIntoView({ behavior: "smooth", block: "start" });
    });
  }

  function initExercise(ex) {
    const lesson = ex.dataset.lesson;
    const id = ex.dataset.exercise;
    const kind = ex.dataset.kind;
    const form = ex.querySelector("form.answer");
    const fb = ex.querySelector(".feedback");
    const showBtn = ex.querySelector(".show-solution");
    const solBox = ex.querySelector(".solution");
    const after = Number(ex.dataset.solutionAfter || 3);
    markDone(ex, !!(loadProgress()[lesson] || {})[id]);
    const pad = ex.querySelector(".point-pick");
    if (pad) initPick(ex, pad);
    initDesign(ex);
    if (showBtn) {
      showBtn.hidden = attemptsOf(lesson, id) < after;
      showBtn.addEventListener("click", async () => {
        showBtn.disabled = true;
        const r = await postJSON(`/api/lessons/${encodeURIComponent(lesson)}/exercises/${encodeURIComponent(id)}/solution`,
          { attempts: attemptsOf(lesson, id) });
        showBtn.disabled = false;
        if (r.ok && r.data) {
          solBox.innerHTML = "<h4>Solution</h4>" + r.data.solution;
          solBox.hidden = false;
          showBtn.hidden = true;
        } else {
          solBox.hidden = false;
          solBox.textContent = (r.data && r.data.detail) || `the server answered ${r.status}`;
        }
      });
    }

    form.addEventListener("submit", async (ev) => {
      ev.preventDefault();
      let answer;
      if (kind === "numeric") {
        answer = parseNumber(form.querySelector("input[name=answer]").value);
        if (isNaN(answer)) { fb.className = "feedback wrong"; fb.textContent = "Please enter a number (e.g. 0.25 or -1.5e-2)."; return; }
      } else if (kind === "vector" || kind === "point") {
        answer = Array.from(form.querySelectorAll(".component input")).map((i) => parseNumber(i.value));
        if (answer.some(isNaN)) { fb.className = "feedback wrong"; fb.textContent = "Please fill in every component with a number."; return; }
      } else if (kind === "formula") {
        answer = form.querySelector("input[name=answer]").value;
        if (!answer.trim()) { fb.className = "feedback wrong"; fb.textContent = "Please type a formula."; return; }
      } else if (kind === "choice") {
        const r = form.querySelector("input[name=answer]:checked");
        if (!r) { fb.className = "feedback wrong"; fb.textContent = "Please pick one of the choices."; return; }
        answer = Number(r.value);
      } else if (kind === "design") {
        answer = designAnswer(ex);
        if (!answer) { fb.className = "feedback wrong"; fb.textContent = "Please give every value as a number."; return; }
      }
      const attempt = attemptsOf(lesson, id) + 1;
      fb.className = "feedback checking";
      fb.textContent = kind === "design" ? "computing your design…" : "checking…";
      const r = await postJSON(`/api/lessons/${encodeURIComponent(lesson)}/exercises/${encodeURIComponent(id)}/check`,
        { answer, attempt }, (s) => { fb.textContent = `The server is busy: checking again in ${s} s…`; });
      if (!r.ok || !r.data) {
        fb.className = "feedback wrong";
        fb.textContent = (r.data && r.data.detail) || `the server answered ${r.status}`;
        return;
      }
      const d = r.data;
      if (!d.correct && d.counts) setAttempts(lesson, id, attempt);
      fb.className = "feedback " + (d.correct ? "right" : "wrong");
      fb.dataset.level = String(d.level || 0);
      let html = `<span class="message">${d.message}</span>`;
      if (d.echo) html += ` <span class="echo">You wrote ${d.echo}.</span>`;
      if (d.criteria) {
        html += "<ul class=\"criteria\">" + d.criteria.map((c) =>
          `<li class="${c.met ? "met" : "unmet"}"><span class="mark">${c.met ? "✓" : "✗"}</span> ${c.text}</li>`).join("") + "</ul>";
      }
      if (d.hint) html += `<p class="hint" data-level="${d.level || 0}">${d.hint}</p>`;
      fb.innerHTML = html;
      if (showBtn && solBox.hidden) showBtn.hidden = !d.solution_available;
      if (d.correct) {
        saveDone(lesson, id);
        markDone(ex, true);
        updateLessonProgress();
      }
    });
  }

  /* -------------------------------------------------------------------- index */

  function initIndex() {
    const progress = loadProgress();
    const reset = document.getElementById("reset-progress");
    if (reset) {
      reset.hidden = Object.keys(progress).length === 0;
      reset.addEventListener("click", () => {
        if (!confirm("Forget which exercises you have done?")) return;
        localStorage.removeItem(STORE);
        localStorage.removeItem(ATTEMPTS);
        location.reload();
      });
    }
    document.querySelectorAll(".lesson-card").forEach((card) => {
      const total = Number(card.dataset.exercises || 0);
      const done = Object.keys(progress[card.dataset.lesson] || {}).length;
      const p = card.querySelector(".progress");
      if (!p || !total) return;
      p.textContent = `${Math.min(done, total)} of ${total} exercise${total === 1 ? "" : "s"} done`;
      card.classList.toggle("complete", done >= total);
      card.classList.toggle("started", done > 0);
    });
  }

  // The lessons' curl snippets are written for http://127.0.0.1:8000: show the address this
  // page was really served from, so that they can be pasted as they are.
  function localiseSnippets() {
    const base = "http://127.0.0.1:8000";
    if (location.origin === base || !/^https?:/.test(location.origin)) return;
    document.querySelectorAll("code.language-shell").forEach((c) => {
      if (c.textContent.includes(base)) c.textContent = c.textContent.split(base).join(location.origin);
    });
  }

  function init() {
    localiseSnippets();
    initIndex();
    document.querySelectorAll("section.exercise").forEach(initExercise);
    updateLessonProgress();
    const widgets = document.querySelectorAll("section.widget");
    const clients = new Set();
    widgets.forEach((w) => { if (w.dataset.client) clients.add(w.dataset.client); });
    const loads = Array.from(clients).map((src) => new Promise((res) => {
      const s = document.createElement("script");
      s.src = src;
      s.onload = res;
      s.onerror = res;
      document.head.appendChild(s);
    }));
    Promise.all(loads).then(() => widgets.forEach(initWidget));
  }

  Course.progress = { load: loadProgress, done: doneCount };
  Course.fmt = fmt;
  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", init);
  else init();
})();
