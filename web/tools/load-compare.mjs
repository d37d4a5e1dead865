// The first frame of several bundles, loaded in turn in one browser (each
// three times at 20 Mbit/s and 40 ms latency, cache off, then once
// unthrottled), to compare builds of different versions in one run, e.g.
// an older version's bundle (its own scripts/web-build), this one's and
// the bare eframe page (docs/PERFORMANCE.md, *First frame*). Any page that
// sets window.manipulab_query().frames works. Usage:
//   node web/tools/load-compare.mjs webgl2|webgpu DIR...
import path from "node:path";
import fs from "node:fs";
import { chromium } from "playwright-core";
import { serveBundle } from "./serve.mjs";

const [mode, ...dirs] = process.argv.slice(2);
const flags = {
  webgl2: ["--use-angle=swiftshader", "--enable-unsafe-swiftshader"],
  webgpu: ["--enable-unsafe-webgpu", "--enable-features=Vulkan", "--use-angle=vulkan", "--use-vulkan=swiftshader",
    "--use-webgpu-adapter=swiftshader", "--enable-unsafe-swiftshader"],
}[mode];
if (!flags || dirs.length === 0 || dirs.some((d) => !fs.existsSync(path.join(d, "index.html")))) {
  console.error("usage: node web/tools/load-compare.mjs webgl2|webgpu DIR... (each DIR a bundle with an index.html)");
  process.exit(2);
}
const servers = [];
for (const d of dirs) servers.push(await serveBundle(path.resolve(d)));
const browser = await chromium.launch({ executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium", headless: true,
  args: ["--no-sandbox", "--disable-quic", "--no-first-run", "--disable-background-networking",
    "--disable-component-update", "--disable-sync", ...flags] });
const runs = dirs.map(() => []);
for (let k = 0; k < 4; k++) {
  for (const [i, s] of servers.entries()) {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    const cdp = await page.context().newCDPSession(page);
    await cdp.send("Network.enable");
    await cdp.send("Network.setCacheDisabled", { cacheDisabled: true });
    if (k < 3) {
      await cdp.send("Network.emulateNetworkConditions", {
        offline: false, latency: 40, downloadThroughput: 20e6 / 8, uploadThroughput: 20e6 / 8,
      });
    }
    const t0 = Date.now();
    await page.goto(`${s.base}/`);
    await page.waitForFunction(() => (window.manipulab_query?.()?.frames ?? 0) >= 1, null, { timeout: 120000 });
    const first = Date.now() - t0;
    const t = await page.evaluate(() => {
      const w = performance.getEntriesByType("resource").find((e) => e.name.endsWith(".wasm"));
      return { bytes: w?.transferSize ?? 0, received: Math.round(w?.responseEnd ?? -1), wasm: w ? new URL(w.name).pathname : "?" };
    });
    runs[i].push({ first, ...t });
    await page.close();
  }
}
await browser.close();
for (const s of servers) s.server.close();
const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
for (const [i, d] of dirs.entries()) {
  const th = runs[i].slice(0, 3);
  console.log(`${d} (${mode}): ${th[0].wasm}, ${(th[0].bytes / 1e6).toFixed(2)} MB sent; at 20 Mbit/s first frame ${th.map((r) => r.first).join(", ")} ms (median ${median(th.map((r) => r.first))}, .wasm in at ${median(th.map((r) => r.received))}); unthrottled ${runs[i][3].first} ms`);
}
