import { chromium } from "playwright-core";
import { serveBundle } from "/work/main/web/tools/serve.mjs";
const { server, base } = await serveBundle("/work/main/target/web-bundle");
const browser = await chromium.launch({ executablePath: "/usr/bin/chromium", args: ["--no-sandbox","--use-angle=swiftshader","--enable-unsafe-swiftshader"] });
const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
await page.goto(`${base}/`);
await page.waitForFunction(() => (window.manipulab_query?.()?.frames ?? 0) >= 3, null, { timeout: 120000 });
for (let i = 0; i < 5; i++) { const q = await page.evaluate(() => window.manipulab_query()); console.log(q.frames, JSON.stringify([q.widgets["UI scale"], q.widgets["theme"], q.widgets["Keys"]])); await new Promise(r=>setTimeout(r,1000)); }
await page.mouse.move(600, 400); await new Promise(r=>setTimeout(r,1000));
const q = await page.evaluate(() => window.manipulab_query()); console.log(q.frames, JSON.stringify([q.widgets["UI scale"], q.widgets["theme"]]));
await page.screenshot({ path: "/tmp/probe2.png", clip: {x:0,y:0,width:1280,height:60} });
await browser.close(); server.close();
