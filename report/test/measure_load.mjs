// How long a report takes to open in headless Chromium: node measure_load.mjs REPORT.html [N]
// Per load and as the median of N, on the page's clock from navigation start: the page usable
// (data parsed, header, plots and replay controls mounted: window.prpsReport.readyAtMs), the
// first 3D frame drawn (shaders compiled), and a slider move answered by a drawn frame; and the
// wall time from the test's goto to the first frame. A measurement to report, not a timed test.
import { statSync } from "node:fs";
import { openReport } from "./browser.mjs";

const [file, n = "5"] = process.argv.slice(2);
const rows = [];
for (let i = 0; i < Number(n); i++) {
  const r = await openReport(file);
  const m = await r.page.evaluate(async () => {
    const api = window.prpsReport;
    const t = api.frameTimes();
    const t0 = performance.now();
    api.setTime(t[Math.floor(t.length / 3)]);
    await new Promise((res) => requestAnimationFrame(() => requestAnimationFrame(res)));
    return { ready: api.readyAtMs, drawn: api.drawnAtMs(), slider: performance.now() - t0 };
  });
  rows.push({ ...m, wall: r.drawnMs, errors: r.errors.length });
  console.log(`load ${i + 1}: usable ${m.ready.toFixed(0)} ms, first 3D frame ${m.drawn.toFixed(0)} ms, slider move ${m.slider.toFixed(0)} ms; wall to first frame ${r.drawnMs} ms; ${r.errors.length} console errors`);
  await r.close();
}
const median = (k) => rows.map((x) => x[k]).sort((a, b) => a - b)[Math.floor(rows.length / 2)];
console.log(`${file} (${(statSync(file).size / 1e6).toFixed(2)} MB), median of ${rows.length}: usable ${median("ready").toFixed(0)} ms, first 3D frame ${median("drawn").toFixed(0)} ms, slider move ${median("slider").toFixed(0)} ms, wall to first frame ${median("wall")} ms`);
