// The app's repaint interval in headless Chromium on SwiftShader, the
// software rasteriser of lecture-room PCs and blocklisted GPUs: on WebGL2
// (Chromium without WebGPU, so the page takes the gl/ build) or on WebGPU
// (SwiftShader's Vulkan; the WebGPU build).
//
//   node web/tools/repaint.mjs BUNDLE_DIR [SECONDS] [webgl2|webgpu]
//
// Loads the bundle once per scene, each a state that repaints every frame
// (a sweep playing), lets it run SECONDS (default 20) and prints the app's
// own median interval between frames (the status JSON's
// median_interval_ms, over its last 120 frames) and the frames drawn.
// Scenes: Explore with the velocity view's sweep, Concepts with eq. 3.4's
// sweep. Beside them, measured the same way, two bare pages of the same size
// that repaint every frame with nothing of the project's (bare-page.mjs):
// the rasteriser's own floor. Headless Chromium paces frames at 60 Hz, so
// the floor shows as 16.7 ms when it is lower. ROUNDS=N (default 1)
// repeats the four, interleaved, and prints per scene the median over the
// rounds and its ratio to the bare page that clears.
import { chromium } from "playwright-core";
import { bareHtml } from "./bare-page.mjs";
import fs from "node:fs";
import { serveBundle } from "./serve.mjs";
import path from "node:path";

const bundle = path.resolve(process.argv[2] ?? "target/web-bundle");
const seconds = Number(process.argv[3] ?? 20);
if (!(seconds > 0 && seconds <= 600)) {
  console.error(`SECONDS ${process.argv[3]}: a number of seconds from 0 to 600`);
  process.exit(2);
}
const mode = process.argv[4] ?? "webgl2";
const flags = {
  webgl2: ["--use-angle=swiftshader", "--enable-unsafe-swiftshader"],
  webgpu: ["--enable-unsafe-webgpu", "--enable-features=Vulkan", "--use-angle=vulkan",
    "--use-vulkan=swiftshader", "--use-webgpu-adapter=swiftshader", "--enable-unsafe-swiftshader"],
}[mode];
if (!flags) {
  console.error(`mode ${mode}: webgl2 or webgpu`);
  process.exit(2);
}
const chromiumPath = process.env.CHROMIUM ?? "/usr/bin/chromium";
if (!fs.existsSync(path.join(bundle, "index.html"))) {
  console.error(`no bundle in ${bundle}: run scripts/web-build first`);
  process.exit(2);
}
const { server, base } = await serveBundle(bundle);

const api = mode === "webgpu" ? "webgpu" : "webgl2";
const scenes = {
  "bare page, clear": { bare: false },
  "bare page, textured blended quad": { bare: true },
  "Explore, sweep playing": { mode: "Explore", settings: { display: { sweep: true } } },
  "Concepts, eq. 3.4 sweep": { mode: "Concepts", concepts: { example: "Mixed", sweep: true } },
};
const rounds = Number(process.env.ROUNDS ?? 1);
if (!Number.isInteger(rounds) || rounds < 1 || rounds > 100) {
  console.error(`ROUNDS=${process.env.ROUNDS}: a whole number from 1 to 100`);
  process.exit(2);
}
const results = Object.fromEntries(Object.keys(scenes).map((k) => [k, []]));
const browser = await chromium.launch({
  executablePath: chromiumPath,
  args: ["--no-sandbox", "--disable-quic", "--no-first-run", "--disable-background-networking",
    "--disable-component-update", "--disable-sync", ...flags],
});
try {
  for (let r = 0; r < rounds; r++) {
    for (const [name, state] of Object.entries(scenes)) {
      const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
      let q;
      let build = "bare";
      if ("bare" in state) {
        await page.route(`${base}/__bare.html`, (route) =>
          route.fulfill({ contentType: "text/html", body: bareHtml(api, state.bare) }));
        await page.goto(`${base}/__bare.html`);
        await page.waitForFunction(() => (window.bare_median?.()?.frames ?? 0) >= 1, null,
          { timeout: 120000 });
        await new Promise((ok) => setTimeout(ok, seconds * 1000));
        q = await page.evaluate(() => window.bare_median());
        q.renderer = api;
      } else {
        await page.goto(`${base}/#s=${encodeURIComponent(JSON.stringify(state))}`);
        await page.waitForFunction(() => (window.manipulab_query?.()?.frames ?? 0) >= 1, null,
          { timeout: 120000 });
        await new Promise((ok) => setTimeout(ok, seconds * 1000));
        // Ask twice: the status is built by the frame after a query.
        await page.evaluate(() => window.manipulab_query());
        await page.waitForTimeout(3000);
        q = await page.evaluate(() => window.manipulab_query());
        build = await page.evaluate(() => window.manipulab_bundle);
      }
      results[name].push(q.median_interval_ms);
      console.log(`${name}: median ${q.median_interval_ms?.toFixed(1)} ms between frames, ` +
        `${q.frames} frames, renderer ${q.renderer}, build ${build}`);
      await page.close();
    }
  }
  const median = (a) => [...a].sort((x, y) => x - y)[Math.floor((a.length - 1) / 2)];
  const base0 = median(results["bare page, clear"]);
  if (rounds > 1) {
    for (const [name, runs] of Object.entries(results)) {
      console.log(`${name}: runs ${runs.map((x) => x.toFixed(1)).join(" ")} ms, median ` +
        `${median(runs).toFixed(1)} ms, ${(median(runs) / base0).toFixed(1)}x the bare page`);
    }
  }
} finally {
  await browser.close();
  server.close();
}
