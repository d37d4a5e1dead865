import { chromium } from "playwright-core";
import { serveBundle } from "/work/main/web/tools/serve.mjs";
const { server, base } = await serveBundle("/work/main/target/web-bundle");
const sets = {
  a: ["--enable-unsafe-webgpu", "--enable-features=Vulkan", "--use-angle=swiftshader", "--use-vulkan=swiftshader", "--use-webgpu-adapter=swiftshader", "--enable-unsafe-swiftshader"],
  b: ["--enable-unsafe-webgpu", "--enable-features=Vulkan", "--use-angle=vulkan", "--use-vulkan=swiftshader", "--use-webgpu-adapter=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist"],
  c: ["--enable-unsafe-webgpu", "--use-angle=swiftshader-webgl", "--use-webgpu-adapter=swiftshader", "--enable-unsafe-swiftshader"],
};
for (const [k, flags] of Object.entries(sets)) {
  const b = await chromium.launch({ executablePath: "/usr/bin/chromium", args: ["--no-sandbox", ...flags] });
  const p = await b.newPage();
  await p.goto(base + "/manifest.json");
  const r = await p.evaluate(async () => {
    const gl = !!document.createElement("canvas").getContext("webgl2");
    let gpu = false; try { const a = await navigator.gpu?.requestAdapter(); gpu = !!a && !!(await a.requestDevice()); } catch (e) { gpu = String(e); }
    return { gl, gpu };
  });
  console.log(k, JSON.stringify(r));
  await b.close();
}
server.close();
