/* force_plate widget (lesson 5): let the learner upload a recording and plot its CoP.
 * The file goes to POST /api/recordings/cop (multipart); the answer is plotted with plotly, or
 * the server's message (a RecordingFormatError: which line/column is wrong) is shown. */
(function () {
  "use strict";
  const Course = (window.ScrewzmpCourse = window.ScrewzmpCourse || {});
  Course.widgetHooks = Course.widgetHooks || {};

  function build(el) {
    const box = document.createElement("div");
    box.className = "upload-box";
    box.innerHTML =
      '<h4>Your own recording</h4>' +
      '<p>A tab-separated or CSV text file with columns <code>Fx, Fy, Fz, Mx, My, Mz</code> ' +
      '(optional <code>Time</code>, <code>COPx</code>, <code>COPy</code>; units in brackets, e.g. ' +
      '<code>My[N.mm]</code>, <code>COPx[cm]</code>; SI without). Moments about the plate origin, ' +
      'which lies <code>dz</code> below the surface along the plate\'s z axis.</p>' +
      '<label>dz [m] <input type="number" step="0.001" value="0" class="upload-dz" style="width:6em"></label> ' +
      '<label>file <input type="file" class="upload-file" accept=".txt,.csv,.tsv,text/plain,text/csv"></label>' +
      '<p class="upload-status widget-status" role="status"></p>' +
      '<div class="plot upload-plot" data-upload-plot="1"></div>';
    el.appendChild(box);
    const input = box.querySelector(".upload-file");
    const status = box.querySelector(".upload-status");
    const plot = box.querySelector(".upload-plot");
    input.addEventListener("change", async () => {
      const file = input.files && input.files[0];
      if (!file) return;
      const dz = parseFloat(box.querySelector(".upload-dz").value || "0");
      const fd = new FormData();
      fd.append("file", file, file.name);
      status.classList.remove("error");
      status.textContent = "reading " + file.name + " …";
      let r, data = null;
      try {
        r = await fetch(`/api/recordings/cop?dz=${encodeURIComponent(isFinite(dz) ? dz : 0)}&step=1`, { method: "POST", body: fd });
        try { data = await r.json(); } catch (e) { data = null; }
      } catch (e) {
        status.classList.add("error");
        status.textContent = "The server could not be reached: " + e;
        return;
      }
      if (!r.ok || !data) {
        status.classList.add("error");
        status.textContent = "This file cannot be used: " + ((data && data.detail) || `the server answered ${r.status}`);
        box.dataset.state = "error";
        if (window.Plotly) Plotly.purge(plot);
        return;
      }
      const x = data.time || data.cop.map((_, i) => i);
      const traces = [
        { x, y: data.cop.map((c) => (c[0] === null ? null : c[0] * 100)), type: "scatter", mode: "lines", name: "COPx, library", line: { color: "#1f77b4" } },
        { x, y: data.cop.map((c) => (c[1] === null ? null : c[1] * 100)), type: "scatter", mode: "lines", name: "COPy, library", line: { color: "#ff7f0e" } },
      ];
      if (data.cop_lab) {
        traces.push({ x, y: data.cop_lab.map((c) => c[0] * 100), type: "scatter", mode: "markers", name: "COPx, file", marker: { color: "#1f77b4", size: 3, symbol: "circle-open" } });
        traces.push({ x, y: data.cop_lab.map((c) => c[1] * 100), type: "scatter", mode: "markers", name: "COPy, file", marker: { color: "#ff7f0e", size: 3, symbol: "circle-open" } });
      }
      if (window.Plotly) {
        Plotly.react(plot, traces, {
          title: { text: "Your recording: CoP in plate axes" }, height: 360,
          xaxis: { title: { text: data.time ? "time [s]" : "sample" } }, yaxis: { title: { text: "CoP [cm]" } },
          legend: { orientation: "h", y: -0.3 }, margin: { l: 60, r: 20, t: 40, b: 60 },
        }, { displayModeBar: false, responsive: true });
      }
      let msg = `${file.name}: ${data.n} samples` + (data.rate_hz ? `, ${data.rate_hz.toFixed(1)} Hz` : "") + ".";
      if (data.max_difference !== undefined && data.max_difference !== null) {
        msg += ` Largest difference from the file's own CoP: ${(data.max_difference * 1e3).toPrecision(3)} mm.`;
      }
      status.textContent = msg;
      box.dataset.state = "ok";
    });
  }

  Course.widgetHooks["force_plate"] = {
    afterUpdate(el) {
      if (!el.querySelector(".upload-box")) build(el);
    },
  };
})();
