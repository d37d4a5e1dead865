// A bare baseline beside the app, measured the same way: a canvas of the
// same size that repaints every frame with nothing of the project's, so
// the software rasteriser's own floor per frame is known. "clear" clears
// the canvas; "quad" also draws one full-canvas triangle that samples a
// texture and blends (what egui's shader does for a window-sized layer).
export const bareScenes = ["bare: clear", "bare: textured, blended quad"];
export function bareHtml(api, quad) {
  return `<!doctype html><meta charset="utf-8"><style>html,body{margin:0;height:100%;overflow:hidden}
canvas{width:100%;height:100%;display:block}</style><canvas id="c"></canvas><script type="module">
const c = document.getElementById("c");
c.width = innerWidth * devicePixelRatio; c.height = innerHeight * devicePixelRatio;
const times = [];
window.bare_median = () => { const d = []; const t = times.slice(-121);
  for (let i = 1; i < t.length; i++) d.push(t[i] - t[i - 1]); d.sort((a, b) => a - b);
  return { median_interval_ms: d[Math.floor(d.length / 2)], frames: times.length }; };
const quad = ${quad};
${api === "webgpu" ? WEBGPU : WEBGL2}
</script>`;
}
const WEBGL2 = `
const gl = c.getContext("webgl2", { antialias: false, premultipliedAlpha: true });
const sh = (t, s) => { const o = gl.createShader(t); gl.shaderSource(o, s); gl.compileShader(o); return o; };
const p = gl.createProgram();
gl.attachShader(p, sh(gl.VERTEX_SHADER, \`#version 300 es
out vec2 uv; void main() { vec2 q = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
uv = q; gl_Position = vec4(q * 2.0 - 1.0, 0.0, 1.0); }\`));
gl.attachShader(p, sh(gl.FRAGMENT_SHADER, \`#version 300 es
precision mediump float; in vec2 uv; uniform sampler2D t; out vec4 o;
void main() { o = texture(t, uv) * vec4(0.2, 0.2, 0.2, 0.5); }\`));
gl.linkProgram(p);
const tex = gl.createTexture(); gl.bindTexture(gl.TEXTURE_2D, tex);
gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA, 2, 2, 0, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(16).fill(200));
gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.LINEAR);
gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
gl.enable(gl.BLEND); gl.blendFunc(gl.ONE, gl.ONE_MINUS_SRC_ALPHA);
let k = 0;
function frame(t) { times.push(t); k ^= 1;
  gl.viewport(0, 0, c.width, c.height); gl.clearColor(0.1, 0.1, 0.1 + 0.01 * k, 1); gl.clear(gl.COLOR_BUFFER_BIT);
  if (quad) { gl.useProgram(p); gl.drawArrays(gl.TRIANGLES, 0, 3); }
  requestAnimationFrame(frame); }
requestAnimationFrame(frame);`;
const WEBGPU = `
const adapter = await navigator.gpu.requestAdapter();
const device = await adapter.requestDevice();
const ctx = c.getContext("webgpu"); const format = navigator.gpu.getPreferredCanvasFormat();
ctx.configure({ device, format, alphaMode: "opaque" });
const module = device.createShaderModule({ code: \`
struct V { @builtin(position) p: vec4f, @location(0) uv: vec2f };
@vertex fn vs(@builtin(vertex_index) i: u32) -> V { let q = vec2f(f32((i << 1u) & 2u), f32(i & 2u));
  return V(vec4f(q * 2.0 - 1.0, 0.0, 1.0), q); }
@group(0) @binding(0) var t: texture_2d<f32>; @group(0) @binding(1) var s: sampler;
@fragment fn fs(v: V) -> @location(0) vec4f { return textureSample(t, s, v.uv) * vec4f(0.2, 0.2, 0.2, 0.5); }\` });
const pipeline = device.createRenderPipeline({ layout: "auto", vertex: { module, entryPoint: "vs" },
  fragment: { module, entryPoint: "fs", targets: [{ format, blend: {
    color: { srcFactor: "one", dstFactor: "one-minus-src-alpha" },
    alpha: { srcFactor: "one", dstFactor: "one-minus-src-alpha" } } }] } });
const tex = device.createTexture({ size: [2, 2], format: "rgba8unorm", usage: GPUTextureUsage.TEXTURE_BINDING | GPUTextureUsage.COPY_DST });
device.queue.writeTexture({ texture: tex }, new Uint8Array(16).fill(200), { bytesPerRow: 8 }, [2, 2]);
const bind = device.createBindGroup({ layout: pipeline.getBindGroupLayout(0), entries: [
  { binding: 0, resource: tex.createView() }, { binding: 1, resource: device.createSampler({ magFilter: "linear", minFilter: "linear" }) }] });
let k = 0;
function frame(t) { times.push(t); k ^= 1;
  const enc = device.createCommandEncoder();
  const pass = enc.beginRenderPass({ colorAttachments: [{ view: ctx.getCurrentTexture().createView(),
    clearValue: [0.1, 0.1, 0.1 + 0.01 * k, 1], loadOp: "clear", storeOp: "store" }] });
  if (quad) { pass.setPipeline(pipeline); pass.setBindGroup(0, bind); pass.draw(3); }
  pass.end(); device.queue.submit([enc.finish()]); requestAnimationFrame(frame); }
requestAnimationFrame(frame);`;
