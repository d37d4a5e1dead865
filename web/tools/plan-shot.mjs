// Load the web bundle in Debian's headless Chromium, start a plan in the
// Web Worker, and take screenshots while it runs; report the page's frame
// intervals (requestAnimationFrame) during the run.
//
//   node web/tools/plan-shot.mjs URL OUT_PREFIX [webgl|webgpu]
//
// URL is the served bundle with a setup in its hash (#s=…, mode "Plan").
import { chromium } from "playwright-core";

const [url, out, backend = "webgl"] = process.argv.slice(2);
const flags = [
  "--no-sandbox", "--disable-quic", "--no-first-run", "--disable-background-networking",
  "--disable-component-update", "--disable-sync",
];
if (backend === "webgpu") {
  flags.push("--enable-unsafe-webgpu", "--enable-features=Vulkan", "--use-angle=swiftshader",
    "--use-vulkan=swiftshader", "--enable-unsafe-swiftshader");
} else {
  flags.push("--use-angle=swiftshader", "--enable-unsafe-swiftshader");
}
const browser = await chromium.launch({ executablePath: "/usr/bin/chromium", headless: true, args: flags });
const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
const errors = [];
page.on("console", (m) => {
  if (m.type() === "error") errors.push(m.text());
  console.log(`[console.${m.type()}] ${m.text()}`);
});
page.on("pageerror", (e) => errors.push(String(e)));
await page.goto(url);
await page.waitForFunction(() => !document.getElementById("status"), null, { timeout: 60000 });
await page.waitForTimeout(2000);
await page.screenshot({ path: `${out}-0-ready.png` });
// Count frames: first idle, then while the plan runs.
await page.evaluate(() => {
  window.__frames = [];
  const tick = (t) => { window.__frames.push(t); requestAnimationFrame(tick); };
  requestAnimationFrame(tick);
});
const stats = (frames) => {
  const dt = frames.slice(1).map((t, i) => t - frames[i]).sort((a, b) => a - b);
  const q = (f) => dt[Math.min(dt.length - 1, Math.floor(dt.length * f))]?.toFixed(1);
  return `${frames.length} frames in ${(frames.at(-1) - frames[0]).toFixed(0)} ms; interval median ${q(0.5)} ms, p95 ${q(0.95)} ms, max ${dt.at(-1)?.toFixed(1)} ms`;
};
await page.waitForTimeout(3000);
console.log(`idle: ${stats(await page.evaluate(() => window.__frames.splice(0)))}`);
await page.mouse.click(27, 118); // "Run"
await page.waitForTimeout(1500);
await page.screenshot({ path: `${out}-1-running.png` });
console.log(`running: ${JSON.stringify(await page.evaluate(() => window.manipulab_query()))}`);
await page.waitForTimeout(2500);
await page.screenshot({ path: `${out}-2-running.png` });
console.log(`planning: ${stats(await page.evaluate(() => window.__frames.splice(0)))}`);
await page.waitForTimeout(8000);
await page.screenshot({ path: `${out}-3-later.png` });
console.log(`status: ${JSON.stringify(await page.evaluate(() => window.manipulab_query()))}`);
// Downloads: the plan as CSV, the robot view as PNG (buttons of the Export
// box once the plan is done, at their places in a 1280×800 page).
const download = async (x, y) => {
  const [d] = await Promise.all([page.waitForEvent("download", { timeout: 30000 }), page.mouse.click(x, y)]);
  const file = `${out}-${d.suggestedFilename()}`;
  await d.saveAs(file);
  return file;
};
try {
  const csv = await download(1056, 289);
  const { readFileSync } = await import("node:fs");
  const lines = readFileSync(csv, "utf8").trim().split("\n");
  console.log(`download ${csv}: ${lines.length} lines; header ${lines[0].slice(0, 40)}…`);
  const png = await download(1070, 312);
  const bytes = readFileSync(png);
  console.log(`download ${png}: ${bytes.length} bytes, PNG signature ${bytes.subarray(1, 4).toString()}`);
} catch (e) {
  errors.push(`download: ${e}`);
  console.log(`download failed: ${e}`);
  await page.screenshot({ path: `${out}-4-download-failed.png` });
}
console.log(`errors: ${errors.length}`);
await browser.close();
