// The app's repaint interval in headless Chromium on SwiftShader (WebGL2),
// the software rasteriser of lecture-room PCs and blocklisted GPUs.
//
//   node web/tools/repaint.mjs BUNDLE_DIR [SECONDS]
//
// Loads the bundle once per scene, each a state that repaints every frame
// (a sweep playing), lets it run SECONDS (default 20) and prints the app's
// own median interval between frames (the status JSON's
// median_interval_ms, over its last 120 frames) and the frames drawn.
// Scenes: Explore with the velocity view's sweep, Concepts with eq. 3.4's
// sweep. Prints one line per scene.
import { chromium } from "playwright-core";
import fs from "node:fs";
import { serveBundle } from "./serve.mjs";
import path from "node:path";

const bundle = path.resolve(process.argv[2] ?? "target/web-bundle");
const seconds = Number(process.argv[3] ?? 20);
const chromiumPath = process.env.CHROMIUM ?? "/usr/bin/chromium";
if (!fs.existsSync(path.join(bundle, "index.html"))) {
  console.error(`no bundle in ${bundle}: run scripts/web-build first`);
  process.exit(2);
}
const { server, base } = await serveBundle(bundle);

const scenes = {
  "Explore, sweep playing": { mode: "Explore", settings: { display: { sweep: true } } },
  "Concepts, eq. 3.4 sweep": { mode: "Concepts", concepts: { example: "Mixed", sweep: true } },
};
const browser = await chromium.launch({
  executablePath: chromiumPath,
  args: ["--no-sandbox", "--disable-quic", "--no-first-run", "--disable-background-networking",
    "--disable-component-update", "--disable-sync", "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader"],
});
try {
  for (const [name, state] of Object.entries(scenes)) {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    await page.goto(`${base}/#s=${encodeURIComponent(JSON.stringify(state))}`);
    await page.waitForFunction(() => (window.manipulab_query?.()?.frames ?? 0) >= 1, null,
      { timeout: 120000 });
    await new Promise((ok) => setTimeout(ok, seconds * 1000));
    // Ask twice: the status is built by the frame after a query.
    await page.evaluate(() => window.manipulab_query());
    await page.waitForTimeout(3000);
    const q = await page.evaluate(() => window.manipulab_query());
    console.log(`${name}: median ${q.median_interval_ms?.toFixed(0)} ms between frames, ` +
      `${q.frames} frames, renderer ${q.renderer}`);
    await page.close();
  }
} finally {
  await browser.close();
  server.close();
}
