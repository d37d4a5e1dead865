import { chromium } from "playwright-core";
import { serveBundle } from "/work/main/web/tools/serve.mjs";
const { server, base } = await serveBundle("/work/main/target/web-bundle");
const browser = await chromium.launch({ executablePath: "/usr/bin/chromium", args: ["--no-sandbox","--use-angle=swiftshader","--enable-unsafe-swiftshader"] });
const sleep = (ms) => new Promise(r=>setTimeout(r,ms));
async function open(state, w = 1280, h = 800) {
  const page = await browser.newPage({ viewport: { width: w, height: h } });
  await page.goto(`${base}/#s=${encodeURIComponent(JSON.stringify(state))}`);
  await page.waitForFunction(() => (window.manipulab_query?.()?.plots?.map ?? 0) === 1, null, { timeout: 120000 });
  await sleep(1500);
  return page;
}
let p = await open({ theme: "Dark", settings: { bodies: { margin: 0.0235 }, display: { consistent: true } } });
await p.screenshot({ path: "/tmp/a11y-dark.png" }); await p.close();
p = await open({ theme: "Light" });
await p.keyboard.press("Tab");
for (let i = 0; i < 20; i++) { await p.keyboard.press("Tab"); await sleep(150); await p.evaluate(() => window.manipulab_query()); }
await sleep(800);
await p.screenshot({ path: "/tmp/a11y-light-focus.png" });
await p.keyboard.press("Escape"); await sleep(500);
await p.keyboard.press("F1"); await sleep(1500);
await p.screenshot({ path: "/tmp/a11y-keys.png" }); await p.close();
await browser.close(); server.close();
