import { chromium } from "playwright-core";
import { serveBundle } from "/work/main/web/tools/serve.mjs";
const { server, base } = await serveBundle("/work/main/target/web-bundle");
const browser = await chromium.launch({ executablePath: "/usr/bin/chromium", args: ["--no-sandbox","--use-angle=swiftshader","--enable-unsafe-swiftshader"] });
const shots = JSON.parse(process.argv[2]);
for (const [name, w, h, state] of shots) {
  const page = await browser.newPage({ viewport: { width: w, height: h } });
  await page.goto(`${base}/#s=${encodeURIComponent(JSON.stringify(state))}`);
  await page.waitForFunction(() => (window.manipulab_query?.()?.frames ?? 0) >= 3, null, { timeout: 120000 });
  await new Promise(r=>setTimeout(r,6000));
  await page.screenshot({ path: `/tmp/${name}.png` });
  await page.close();
}
await browser.close(); server.close();
