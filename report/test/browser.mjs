// Opens a report from disk (file://) in headless Chromium (Debian's /usr/bin/chromium driven by
// playwright-core) with a fresh profile, recording every console error and page error.
import { mkdtempSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, resolve } from "node:path";
import { pathToFileURL } from "node:url";
import { chromium } from "playwright-core";

export const CHROMIUM = process.env.PRPS_CHROMIUM || "/usr/bin/chromium";
const ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
  "--disable-background-networking", "--disable-component-update", "--disable-sync",
  // WebGL without a GPU: Chromium's software rasterizer, which it no longer picks by itself.
  "--use-angle=swiftshader", "--enable-unsafe-swiftshader"];

export async function openReport(file, { width = 1280, height = 900 } = {}) {
  const profile = mkdtempSync(join(tmpdir(), "prps-report-chromium-"));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM, headless: true, args: ARGS, viewport: { width, height },
  });
  const errors = [];
  const page = context.pages()[0] || (await context.newPage());
  page.on("console", (m) => { if (m.type() === "error") errors.push(`console: ${m.text()}`); });
  page.on("pageerror", (e) => errors.push(`page error: ${e.message}`));
  page.on("requestfailed", (r) => errors.push(`request failed: ${r.url()}`));
  const url = pathToFileURL(resolve(file)).href;
  // Self-contained: the page itself is the only thing loaded (data: URLs are inline).
  page.on("request", (r) => {
    if (r.url() !== url && !/^(data|blob):/.test(r.url())) errors.push(`loaded ${r.url()}`);
  });
  const t0 = Date.now();
  await page.goto(url, { waitUntil: "load" });
  await page.waitForFunction(() => window.prpsReport && window.prpsReport.ready, null, { timeout: 20000 });
  const openMs = Date.now() - t0;
  // The 3D view draws once its shaders are compiled, shortly after the page is usable.
  await page.waitForFunction(() => window.prpsReport.kind === "mc" || window.prpsReport.drawn(), null, { timeout: 20000 });
  const drawnMs = Date.now() - t0;
  return {
    page, errors, openMs, drawnMs,
    async close() { await context.close(); rmSync(profile, { recursive: true, force: true }); },
  };
}

/** Pixel standard deviation (0-255, grey levels) of a PNG screenshot, decoded by the page. */
export async function screenshotDeviation(page, png) {
  return page.evaluate(async (b64) => {
    const img = new Image();
    img.src = `data:image/png;base64,${b64}`;
    await img.decode();
    const c = document.createElement("canvas");
    c.width = img.width; c.height = img.height;
    const ctx = c.getContext("2d");
    ctx.drawImage(img, 0, 0);
    const d = ctx.getImageData(0, 0, c.width, c.height).data;
    let s = 0, s2 = 0;
    const n = d.length / 4;
    for (let i = 0; i < d.length; i += 4) {
      const g = (d[i] + d[i + 1] + d[i + 2]) / 3;
      s += g; s2 += g * g;
    }
    return Math.sqrt(Math.max(0, s2 / n - (s / n) ** 2));
  }, png.toString("base64"));
}

/** history.csv as columns by name (numbers; empty or nan cells are NaN). */
export function parseHistory(text) {
  const lines = text.trim().split("\n");
  const header = lines[0].split(",");
  const cols = Object.fromEntries(header.map((h) => [h, []]));
  for (const line of lines.slice(1)) {
    line.split(",").forEach((v, j) => cols[header[j]].push(v === "" ? NaN : Number(v)));
  }
  return { header, cols };
}

/** A failed check: prints and exits non-zero at the end (all checks run). */
export function checker(name) {
  let failures = 0;
  return {
    check(ok, what) {
      console.log(`${ok ? "ok  " : "FAIL"} ${name}: ${what}`);
      if (!ok) failures++;
    },
    done() {
      if (failures) { console.log(`${name}: ${failures} check(s) failed`); process.exitCode = 1; }
    },
  };
}
