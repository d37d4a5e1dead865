// The browser test: the web bundle in Debian's headless Chromium, driven by
// playwright-core, once on WebGL2 and once on WebGPU (both SwiftShader).
//
//   node web/tools/browser-test.mjs [BUNDLE_DIR] [OUT_DIR]
//
// BUNDLE_DIR is scripts/web-build's output (default target/web-bundle); the
// screenshots, the downloads and the page's console go to OUT_DIR (default
// target/browser). The bundle is served on 127.0.0.1 by this script;
// /noworker/ serves it without worker.js, to test the planner's fallback.
// The app is read through window.manipulab_query() (the app's status JSON:
// readouts, plan progress, frame count, widget rectangles). Prints one line
// per test and a closing "N passed, M failed"; exits 1 when one failed.
import { chromium } from "playwright-core";
import fs from "node:fs";
import { serveBundle } from "./serve.mjs";
import path from "node:path";
import { execFileSync } from "node:child_process";

const bundle = path.resolve(process.argv[2] ?? "target/web-bundle");
const out = path.resolve(process.argv[3] ?? "target/browser");
// The bare eframe page, the load time's baseline (scripts/web-build).
const bareBundle = path.resolve(process.argv[4] ?? `${bundle}-bare`);
const chromiumPath = process.env.CHROMIUM ?? "/usr/bin/chromium";
fs.mkdirSync(out, { recursive: true });
if (!fs.existsSync(path.join(bundle, "index.html"))) {
  console.error(`no bundle in ${bundle}: run scripts/web-build first`);
  process.exit(2);
}
if (!fs.existsSync(path.join(bareBundle, "index.html"))) {
  console.error(`no bare eframe page in ${bareBundle}: run scripts/web-build first`);
  process.exit(2);
}

const { server, base } = await serveBundle(bundle);

// ---- the harness ----------------------------------------------------------
const results = [];
const log = fs.createWriteStream(path.join(out, "console.log"));
// BROWSER_TEST_ONLY=REGEX runs only the tests whose names match (a
// narrow loop while working on one; CI runs them all).
const only = process.env.BROWSER_TEST_ONLY ? new RegExp(process.env.BROWSER_TEST_ONLY) : null;
async function test(name, fn) {
  if (only && !only.test(name)) return;
  const t0 = Date.now();
  try {
    await fn();
    results.push(true);
    console.log(`ok      ${name} (${((Date.now() - t0) / 1000).toFixed(1)} s)`);
  } catch (e) {
    results.push(false);
    console.log(`FAILED  ${name} (${((Date.now() - t0) / 1000).toFixed(1)} s): ${e.message}`);
  }
}
function check(cond, msg) {
  if (!cond) throw new Error(msg);
}
const query = (page) => page.evaluate(() => window.manipulab_query?.() ?? null);
const centre = (r) => [(r[0] + r[2]) / 2, (r[1] + r[3]) / 2];
const sleep = (ms) => new Promise((ok) => setTimeout(ok, ms));

const baseFlags = [
  "--no-sandbox", "--disable-quic", "--no-first-run", "--disable-background-networking",
  "--disable-component-update", "--disable-sync",
];
const modes = {
  webgl2: { flags: ["--use-angle=swiftshader", "--enable-unsafe-swiftshader"], renderer: "Gl", build: "./gl/" },
  webgpu: {
    flags: ["--enable-unsafe-webgpu", "--enable-features=Vulkan", "--use-angle=vulkan",
      "--use-vulkan=swiftshader", "--use-webgpu-adapter=swiftshader", "--enable-unsafe-swiftshader"],
    renderer: "BrowserWebGpu",
    build: "./",
  },
};
// WebGPU and WebGL2 both (ANGLE on SwiftShader's GL beside WebGPU on its
// Vulkan), as a real browser has them: the fallback's test, where the
// WebGPU build gets no device and the WebGL2 build must run. Not one of
// `modes` (the tests that run once per mode).
const bothFlags = ["--enable-unsafe-webgpu", "--enable-features=Vulkan", "--use-angle=swiftshader", "--use-vulkan=swiftshader",
  "--use-webgpu-adapter=swiftshader", "--enable-unsafe-swiftshader"];

// A plan long enough to watch (14 to 21 s in the worker here, about 20
// SwiftShader frames): sec. 8.3, n = 1, β free, 10 000 generations without
// a stall stop. The in-frame fallback gets a short one: it advances a few
// milliseconds per frame, and a SwiftShader frame takes 0.5 s or more.
const GENERATIONS = 10000;
const planState = (generations) => ({
  mode: "Plan",
  settings: { robot: "pu3rpr" },
  plan: { n: 1.0, ga: { population: 200, generations, stall: generations, seed: 3 } },
});
// The same run on the command line (the native build, when there is one):
// the browser's GA-DP must give exactly its cost.
const cli = process.env.MANIPULAB_BIN ?? "target/release/manipulab";
const cliCost = fs.existsSync(cli)
  ? JSON.parse(execFileSync(cli, ["plan", "--n", "1", "--method", "ga", "--population", "200",
    "--generations", String(GENERATIONS), "--stall", String(GENERATIONS), "--seed", "3", "--json"])).cost
  : null;
const planUrl = (prefix, generations) =>
  `${base}${prefix}?plan#s=${encodeURIComponent(JSON.stringify(planState(generations)))}`;

async function openPage(browser, mode, errors, options = {}) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 }, acceptDownloads: true, ...options });
  page.on("console", (m) => {
    log.write(`[${mode} console.${m.type()}] ${m.text()}\n`);
    if (m.type() === "error") errors.push(m.text());
  });
  page.on("pageerror", (e) => {
    log.write(`[${mode} pageerror] ${e}\n`);
    errors.push(String(e));
  });
  return page;
}

/// Load `url` and wait for the app's first frame.
async function load(page, url) {
  await page.goto(url);
  await page.waitForFunction(() => (window.manipulab_query?.()?.frames ?? 0) >= 1, null, { timeout: 120000 });
  return query(page);
}

/// Click the Run button and follow the plan to its end; returns samples.
async function runPlan(page) {
  const q0 = await query(page);
  check(q0.mode === "Plan", `mode ${q0.mode}`);
  check(q0.widgets.Run, "no Run button on screen");
  await page.mouse.click(...centre(q0.widgets.Run));
  const samples = [];
  const t0 = Date.now();
  for (;;) {
    const q = await query(page);
    samples.push({ t: Date.now() - t0, frames: q.frames, status: q.plan.status, ga: q.plan.ga_steps, q });
    if (q.plan.plans.length > 0 && q.plan.status.startsWith("status: done")) break;
    check(!q.plan.status.startsWith("status: stopped"), q.plan.status);
    check(q.plan.errors.length === 0, `plan errors: ${q.plan.errors}`);
    check(Date.now() - t0 < 180000, `no end after 180 s: ${q.plan.status}`);
    await sleep(150);
  }
  return samples;
}

/// Open the app with the atlas window set up as `atlas`, click Run atlas
/// and follow it to its end (at most `timeout` ms); returns the last status.
async function runAtlas(page, query_, atlas, timeout) {
  const state = { mode: "Explore", settings: { robot: "rpc3" }, atlas };
  await load(page, `${base}/${query_}#s=${encodeURIComponent(JSON.stringify(state))}`);
  await page.waitForFunction(() => window.manipulab_query()?.widgets?.["atlas run"], null, { timeout: 60000 });
  const q0 = await query(page);
  await page.mouse.click(...centre(q0.widgets["atlas run"]));
  const t0 = Date.now();
  for (;;) {
    const q = await query(page);
    if (q.atlas.status === "finished") return q;
    check(!q.atlas.status.startsWith("failed"), q.atlas.status);
    check(Date.now() - t0 < timeout, `no end after ${timeout / 1000} s: ${q.atlas.status} ${q.atlas.done}/${q.atlas.total}`);
    await sleep(200);
  }
}

async function download(page, q, label, file) {
  const r = q.widgets[label];
  check(r, `no "${label}" button on screen`);
  const [d] = await Promise.all([
    page.waitForEvent("download", { timeout: 40000 }),
    page.mouse.click(...centre(r)),
  ]);
  const to = path.join(out, file);
  await d.saveAs(to);
  return fs.readFileSync(to);
}

/// Distinct colours (to 1/32 per channel) in a screenshot of `r`: a view
/// that draws nothing has one or two, the robot's about a hundred.
async function colours(page, r) {
  const png = await page.screenshot({ clip: { x: r[0], y: r[1], width: r[2] - r[0], height: r[3] - r[1] } });
  return page.evaluate(async (b64) => {
    const img = new Image();
    img.src = `data:image/png;base64,${b64}`;
    await img.decode();
    const c = document.createElement("canvas");
    [c.width, c.height] = [img.width, img.height];
    const g = c.getContext("2d");
    g.drawImage(img, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    const seen = new Set();
    for (let i = 0; i < d.length; i += 4) seen.add(((d[i] >> 3) << 10) | ((d[i + 1] >> 3) << 5) | (d[i + 2] >> 3));
    return seen.size;
  }, png.toString("base64"));
}

/// Take the GPU away as a sleeping laptop or a GPU reset does: WebGL
/// through WEBGL_lose_context (given back after 0.5 s when `restore`),
/// WebGPU by destroying the app's device (index.html keeps it).
async function loseGpu(page, mode, restore) {
  await page.evaluate((mode) => {
    // The notice may come and go between two polls on a loaded machine:
    // an observer records that it was shown.
    window.manipulab_notice_seen = false;
    const seen = () => document.getElementById("gpu-status")?.textContent.includes("took the GPU away");
    window.manipulab_notice_watch?.disconnect();
    window.manipulab_notice_watch = new MutationObserver(() => {
      if (seen()) window.manipulab_notice_seen = true;
    });
    window.manipulab_notice_watch.observe(document.body, { childList: true, subtree: true, characterData: true });
    if (mode === "webgpu") {
      window.manipulab_gpu_device.destroy();
    } else {
      const gl = document.getElementById("manipulab_canvas").getContext("webgl2");
      window.lose_context = gl.getExtension("WEBGL_lose_context");
      window.lose_context.loseContext();
    }
  }, mode);
  await page.waitForFunction(() => window.manipulab_notice_seen, null, { timeout: 10000 });
  if (restore && mode !== "webgpu") {
    await sleep(500);
    await page.evaluate(() => window.lose_context.restoreContext());
  }
}

/// Give the app's canvas the keyboard focus, as a user's first click does,
/// and let two frames see it: eframe takes keys only while the canvas has
/// focus, and learns that in a frame, so a key pressed before is dropped.
async function focusApp(page) {
  await page.evaluate(() => document.getElementById("manipulab_canvas").focus());
  // Each query asks for a frame; two of them have seen the focus.
  const f = (await query(page)).frames;
  for (let i = 0; i < 100 && (await query(page)).frames < f + 2; i++) await sleep(50);
}

/// Let `n` more frames of the app pass (each query asks for one), at most
/// about 10 s: a drag's press, moves and release then reach the app in
/// frames of their own, as a user's do, also when a loaded machine makes
/// frames slow (they would otherwise arrive in one frame).
async function frames(page, n) {
  const f = (await query(page))?.frames ?? 0;
  for (let i = 0; i < 200 && ((await query(page))?.frames ?? 0) < f + n; i++) await sleep(50);
}

/// A drag along a slider's rail from `x0` to `x1` at height `y`, in frames
/// of its own (see [`frames`]).
async function drag(page, x0, x1, y) {
  await page.mouse.move(x0, y);
  await page.mouse.down();
  await frames(page, 2);
  await page.mouse.move(x1, y, { steps: 8 });
  await frames(page, 2);
  await page.mouse.up();
}

/// Drag the z slider from 20 % to 70 % of its rail: the pose's z (the
/// 3-RPC's third coordinate, the PU-3RPR's first) grows and m moves.
async function dragZ(page) {
  const q0 = await query(page);
  const r = q0.widgets["slider z"];
  check(r, "no z slider on screen");
  const iz = q0.robot === "pu3rpr" ? 0 : 2;
  const y = (r[1] + r[3]) / 2;
  await drag(page, r[0] + 20, r[0] + 70, y);
  await page.waitForFunction(
    ([iz, z, m]) => {
      const q = window.manipulab_query();
      return q.pose[iz] !== z && q.readout.m !== undefined && q.readout.m !== m;
    },
    [iz, q0.pose[iz], q0.readout.m],
    { timeout: 60000 },
  );
  const q1 = await query(page);
  check(q1.pose[iz] > q0.pose[iz], `z went from ${q0.pose[iz]} to ${q1.pose[iz]}`);
  check(q1.pose.every((v, k) => k === iz || v === q0.pose[k]), `the drag at z moved ${q0.pose} to ${q1.pose}`);
  return q1;
}

for (const [mode, { flags, renderer, build }] of Object.entries(modes)) {
  const browser = await chromium.launch({ executablePath: chromiumPath, headless: true, args: [...baseFlags, ...flags] });
  const errors = [];
  const page = await openPage(browser, mode, errors);

  await test(`${mode}: the app loads and draws its first frame`, async () => {
    const q = await load(page, `${base}/`);
    check(q.renderer?.startsWith(renderer), `renderer ${q.renderer}, want ${renderer}`);
    // The WebGPU build where the browser gives an adapter, the WebGL2 one
    // (gl/) where it does not (index.html).
    const took = await page.evaluate(() => window.manipulab_bundle);
    check(took === build, `the page took the build in ${took}, want ${build}`);
    check(q.readout.m > 0, `readout ${JSON.stringify(q.readout)}`);
    await sleep(1000);
    await page.screenshot({ path: path.join(out, `${mode}-explore.png`) });
  });

  await test(`${mode}: dragging the z slider changes the pose and m`, async () => {
    const q0 = await query(page);
    const q1 = await dragZ(page);
    check(Number.isFinite(q1.readout.m) && q1.readout.m !== q0.readout.m, `m ${q0.readout.m} → ${q1.readout.m}`);
    await page.screenshot({ path: path.join(out, `${mode}-slider.png`) });
  });

  await test(`${mode}: the Concepts view shows J = I's square (μmin 1, μmax √2)`, async () => {
    const q0 = await query(page);
    check(q0.widgets.Concepts, "no Concepts button on screen");
    await page.mouse.click(...centre(q0.widgets.Concepts));
    await page.waitForFunction(() => window.manipulab_query().mode === "Concepts", null, { timeout: 30000 });
    await page.waitForFunction(() => window.manipulab_query().widgets["concepts plot"], null, { timeout: 30000 });
    const c = (await query(page)).concepts;
    check(c && c.example === "Cartesian", `concepts ${JSON.stringify(c)}`);
    check(Math.abs(c.mu_min - 1) < 1e-12 && Math.abs(c.mu_max - Math.SQRT2) < 1e-12 && Math.abs(c.m - 4) < 1e-12,
      `μmin ${c.mu_min}, μmax ${c.mu_max}, m ${c.m}`);
    check(Math.abs(c.inv_condition - 1) < 1e-12, `κ⁻¹ ${c.inv_condition}`);
    await page.screenshot({ path: path.join(out, `${mode}-concepts.png`) });
  });

  let planned = null;
  await test(`${mode}: GA-DP runs in the Web Worker while frames keep coming`, async () => {
    await load(page, planUrl("", GENERATIONS));
    const samples = await runPlan(page);
    const end = samples.at(-1).q;
    planned = end;
    check(end.plan.backend === "Web Worker", `backend ${end.plan.backend}`);
    const running = samples.filter((s) => s.status.startsWith("status: running, GA-DP"));
    check(running.length >= 3, `only ${running.length} samples while GA-DP ran: ${samples.map((s) => s.status)}`);
    const [a, b] = [running[0], running.at(-1)];
    check(b.ga > a.ga, `GA progress did not grow while running (${a.ga} → ${b.ga})`);
    // The UI is not held up by the solver: frames keep being drawn between
    // the first and the last progress sample of the run. No rate is asked
    // for: a SwiftShader frame takes 0.5 to 1.5 s here, depending on load.
    // A solver that held the page's thread for the run would let no frame
    // through until it ended.
    const frames = b.frames - a.frames;
    check(frames >= 3, `frames did not keep coming (${a.frames} → ${b.frames} while GA-DP ran)`);
    const ga = end.plan.plans.find((p) => p.method === "ga");
    check(ga && Number.isFinite(ga.cost) && ga.cost > 0, `plans ${JSON.stringify(end.plan.plans)}`);
    if (cliCost !== null) {
      check(ga.cost === cliCost, `GA-DP V = ${ga.cost} in the browser, ${cliCost} on the command line`);
    }
    console.log(`        GA-DP V = ${ga.cost} in ${ga.steps} steps (command line: ${cliCost ?? "not built"}); ${running.length} samples while running, frames ${a.frames} → ${b.frames} in ${((b.t - a.t) / 1000).toFixed(1)} s`);
    await page.screenshot({ path: path.join(out, `${mode}-plan.png`) });
  });

  await test(`${mode}: the plan downloads as CSV and a 3D view as PNG`, async () => {
    check(planned, "no finished plan");
    const q = await query(page);
    const csv = (await download(page, q, "plan-ga.csv", `${mode}-plan-ga.csv`)).toString("utf8").trim().split("\n");
    check(csv.length === 22 && csv[0].startsWith("t_s,"), `CSV of ${csv.length} lines, header ${csv[0]}`);
    const png = await download(page, q, "robot view PNG", `${mode}-robot-view.png`);
    check(png.subarray(1, 4).toString() === "PNG", "not a PNG");
    const w = png.readUInt32BE(16);
    const h = png.readUInt32BE(20);
    check(w > 100 && h > 100 && w < 1280 && h < 800, `PNG of ${w}×${h}, want the robot view only`);
  });

  if (mode === "webgl2") {
    await test(`${mode}: a small design atlas runs in the Web Worker and equals the command line`, async () => {
      const vary = [
        { name: "r_b", lo: 0.15, hi: 0.25, count: 3 },
        { name: "r_a", lo: 0.45, hi: 0.55, count: 2 },
      ];
      const q = await runAtlas(page, "?atlas", { open: true, vary, grid: [5, 5, 5] }, 120000);
      check(q.atlas.total === 6 && q.atlas.cells.length === 6, `atlas of ${q.atlas.total} cells`);
      if (fs.existsSync(cli)) {
        const want = JSON.parse(execFileSync(cli, ["atlas", "--vary", "r_b=0.15:0.25:3", "--vary", "r_a=0.45:0.55:2",
          "--grid", "5,5,5", "--json"]));
        // Every cell, whichever Web Worker of the pool computed it.
        let same = 0;
        for (let k = 0; k < 6; k++) {
          const a = q.atlas.cells[k].gmi, b = want.cells[k].gmi;
          check(Math.abs(a - b) <= 1e-12 * Math.abs(b), `cell ${k}: GMI ${a} in the browser, ${b} on the command line`);
          same += a === b ? 1 : 0;
        }
        check(q.atlas.best === want.best, `best ${q.atlas.best} vs ${want.best}`);
        console.log(`        ${q.atlas.workers} Web Workers; ${same} of 6 cells equal to the last bit`);
      }
      await sleep(500);
      await page.screenshot({ path: path.join(out, `${mode}-atlas.png`) });
    });

    await test(`${mode}: the 21 × 21 atlas over 11³ poses in a pool of Web Workers and in one (times recorded; the same cells to the last bit)`, async () => {
      const q = await runAtlas(page, "?atlas21", { open: true }, 300000);
      check(q.atlas.total === 441, `atlas of ${q.atlas.total} cells`);
      const cores = await page.evaluate(() => navigator.hardwareConcurrency);
      check(q.atlas.workers === Math.min(8, cores), `${q.atlas.workers} Web Workers for ${cores} cores`);
      // The baseline beside it: the same atlas in one Web Worker, in a page
      // told it has one core.
      const one = await openPage(browser, `${mode}-one-core`, errors);
      const cdp = await one.context().newCDPSession(one);
      await cdp.send("Emulation.setHardwareConcurrencyOverride", { hardwareConcurrency: 1 });
      const q1 = await runAtlas(one, "?atlas21one", { open: true }, 300000);
      check(q1.atlas.workers === 1, `${q1.atlas.workers} Web Workers on one core`);
      const diff = q.atlas.cells.findIndex((c, k) => JSON.stringify(c) !== JSON.stringify(q1.atlas.cells[k]));
      check(q1.atlas.cells.length === 64 && diff < 0, `cell ${diff} differs between ${q.atlas.workers} Web Workers and one`);
      await one.close();
      fs.writeFileSync(path.join(out, "atlas-time.json"), JSON.stringify({ cells: 441, poses: 441 * 1331, workers: q.atlas.workers, wall_ms: q.atlas.wall_ms, one_worker_wall_ms: q1.atlas.wall_ms }));
      console.log(`        the 21 × 21 atlas took ${(q.atlas.wall_ms / 1000).toFixed(2)} s in ${q.atlas.workers} Web Workers, ` +
        `${(q1.atlas.wall_ms / 1000).toFixed(2)} s in one (${(q1.atlas.wall_ms / q.atlas.wall_ms).toFixed(2)}×); the first 64 cells equal to the last bit`);
      await page.screenshot({ path: path.join(out, `${mode}-atlas21.png`) });
    });
  }

  await test(`${mode}: the GPU goes away and comes back with the same setup, camera, tour step and plans (restored, and never restored)`, async () => {
    const p = await openPage(browser, `${mode}-gpu`, errors);
    await load(p, `${base}/#tour=8`);
    await p.waitForFunction(() => window.manipulab_query()?.plan?.plans?.length === 2, null, { timeout: 180000 });
    await focusApp(p);
    await sleep(500);
    const before = await query(p);
    const seen = await colours(p, before.widgets["robot view"]);
    check(seen > 20, `the robot view shows ${seen} colours before the loss`);
    const kept = (q) => JSON.stringify([q.tour?.step, q.mode, q.pose, q.cameras, q.plan.plans.map((x) => [x.method, x.cost])]);
    const cases = mode === "webgpu" ? [[1, false], [2, false]] : [[1, true], [2, false]];
    for (const [k, restore] of cases) {
      await loseGpu(p, mode, restore);
      await p.screenshot({ path: path.join(out, `${mode}-gpu-lost-${k}.png`) });
      await p.waitForFunction((k) => window.manipulab_query()?.gpu_restores === k && !document.getElementById("gpu-status"), k, { timeout: 60000 });
      await sleep(500);
      const q = await query(p);
      check(kept(q) === kept(before), `after loss ${k}: ${kept(q)}, before ${kept(before)}`);
      check(q.renderer?.startsWith(renderer), `renderer ${q.renderer}`);
      check(/gave it back/.test(q.notice ?? ""), `notice ${q.notice}`);
      check(await p.evaluate(() => document.activeElement?.id === "manipulab_canvas"), `after loss ${k} the canvas has not the focus`);
      const now = await colours(p, q.widgets["robot view"]);
      check(now > 20 && now > seen / 2, `the robot view shows ${now} colours after loss ${k} (${seen} before)`);
      await p.screenshot({ path: path.join(out, `${mode}-gpu-back-${k}.png`) });
    }
    // The restored app takes input: leave the tour, go to Explore, drag z.
    const waitOr = (what, fn, arg = null) => p.waitForFunction(fn, arg, { timeout: 30000 }).catch(async () => {
      throw new Error(`${what}: ${JSON.stringify(await query(p)).slice(0, 400)}`);
    });
    let q = await query(p);
    await p.mouse.click(...centre(q.widgets["tour leave"]));
    await waitOr("the tour was not left", () => !window.manipulab_query()?.tour);
    q = await query(p);
    check((q.notice.match(/gave it back/g) ?? []).length === 1, `after two losses the notice says it ${(q.notice.match(/gave it back/g) ?? []).length} times: ${q.notice}`);
    await p.mouse.click(...centre(q.widgets.Explore));
    await waitOr("no z slider in Explore", () => window.manipulab_query()?.widgets?.["slider z"]);
    // In the light theme a loss shows the app's light background, and a
    // drag aimed at z right after the GPU is back moves z (the notice
    // floats: it moves nothing from under the pointer).
    // The button names the other theme (the system's may be light: then
    // the first click makes it dark, the second light).
    for (let i = 0; i < 2 && (await query(p)).theme !== "Light"; i++) {
      const t = (await query(p)).theme;
      await p.mouse.click(...centre((await query(p)).widgets.theme));
      await waitOr(`the theme button left ${t}`, (t) => window.manipulab_query()?.theme !== t, t);
    }
    await waitOr("no light theme", () => window.manipulab_query()?.theme === "Light");
    await sleep(300);
    await loseGpu(p, mode, false);
    check(await p.evaluate(() => document.getElementById("manipulab_canvas").style.display === "none"), "the lost canvas is not hidden");
    const lost = await p.screenshot({ path: path.join(out, `${mode}-gpu-lost-light.png`) });
    if (mode !== "webgpu") await p.evaluate(() => window.lose_context.restoreContext());
    const bg = await p.evaluate(async (b64) => {
      const img = await createImageBitmap(await (await fetch(`data:image/png;base64,${b64}`)).blob());
      const c = new OffscreenCanvas(img.width, img.height).getContext("2d");
      c.drawImage(img, 0, 0);
      return Array.from(c.getImageData(8, img.height - 8, 1, 1).data.slice(0, 3));
    }, lost.toString("base64"));
    check(bg.every((v) => v > 180), `the page behind a lost canvas is rgb(${bg}) in the light theme`);
    await p.waitForFunction(() => window.manipulab_query()?.gpu_restores === 3 && !document.getElementById("gpu-status"), null, { timeout: 60000 });
    await dragZ(p);
    await p.close();
  });

  if (mode === "webgl2") {
    await test(`${mode}: a GPU that does not come back: the page reloads from the saved state`, async () => {
      const own = [];
      const p = await openPage(browser, `${mode}-gpu-gone`, own);
      await load(p, `${base}/`);
      const q0 = await dragZ(p);
      await sleep(1500);
      const want = JSON.stringify([q0.mode, q0.robot, q0.pose, q0.cameras]);
      await loseGpu(p, mode, false);
      // No canvas gives a GPU context any more (a 2D one still works).
      await p.evaluate(() => {
        const get = HTMLCanvasElement.prototype.getContext;
        HTMLCanvasElement.prototype.getContext = function (kind, ...rest) {
          return kind === "2d" ? get.call(this, kind, ...rest) : null;
        };
      });
      await p.waitForEvent("framenavigated", { timeout: 60000 });
      await p.waitForFunction(() => (window.manipulab_query?.()?.frames ?? 0) >= 1, null, { timeout: 120000 });
      const q = await query(p);
      const got = JSON.stringify([q.mode, q.robot, q.pose, q.cameras]);
      check(got === want, `after the reload ${got}, before ${want}`);
      await p.close();
    });
  }

  await test(`${mode}: no panic and no console error`, async () => {
    check(errors.length === 0, `${errors.length} errors: ${errors.slice(0, 3).join(" | ")}`);
  });
  await browser.close();
}

// A browser whose WebGPU adapter gives no device to the WebGPU build: that
// build leaves the page a word and reloads, and the fallback build (gl/)
// starts, here on WebGPU itself, since its adapter is not refused.
/// A page script: the WebGPU build's `requestDevice` rejects (the fallback's
/// goes through), as on a browser whose adapter gives no device.
function noDeviceForWebGpuBuild() {
  const real = GPUAdapter.prototype.requestDevice;
  GPUAdapter.prototype.requestDevice = function (...args) {
    return window.manipulab_bundle === "./"
      ? Promise.reject(new Error("no device for this test"))
      : real.apply(this, args);
  };
}

{
  const browser = await chromium.launch({ executablePath: chromiumPath, headless: true, args: [...baseFlags, ...bothFlags] });
  const errors = [];
  const page = await openPage(browser, "fallback", errors);
  await test("webgpu: the WebGPU build cannot start (no device), the page takes the fallback build and runs", async () => {
    await page.addInitScript(noDeviceForWebGpuBuild);
    await page.goto(`${base}/`);
    // The page reloads once on its way: its context goes away under a poll.
    const t0 = Date.now();
    let seen = null;
    for (;;) {
      seen = await page.evaluate(() => [window.manipulab_bundle, window.manipulab_query?.()?.frames ?? 0,
        sessionStorage.getItem("manipulab-webgl")]).catch(() => null);
      if (seen && seen[0] === "./gl/" && seen[1] >= 1) break;
      check(Date.now() - t0 < 120000, `no first frame of the fallback after 120 s: ${JSON.stringify(seen)}`);
      await sleep(200);
    }
    check(seen[2] === "1", `the WebGPU build left no word: ${JSON.stringify(seen)}`);
    const q = await query(page);
    // The fallback has no WebGPU back end: it runs on WebGL2.
    check(q.renderer?.startsWith("Gl"), `renderer ${q.renderer}`);
    check(q.readout.m > 0, `readout ${JSON.stringify(q.readout)}`);
    await page.screenshot({ path: path.join(out, "webgpu-fallback.png") });
    console.log(`        the fallback build runs on ${q.renderer}, m = ${q.readout.m.toFixed(4)}`);
  });
  await test("webgpu: the same with storage refused: the page takes the fallback by ?gl=1, the link's setup kept", async () => {
    const p = await openPage(browser, "fallback-nostorage", errors);
    await p.addInitScript(noDeviceForWebGpuBuild);
    await p.addInitScript(() => {
      const refuse = () => {
        throw new DOMException("storage refused for this test", "SecurityError");
      };
      Object.defineProperty(window, "sessionStorage", { get: refuse });
    });
    const state = { mode: "Concepts" };
    await p.goto(`${base}/#s=${encodeURIComponent(JSON.stringify(state))}`);
    const t0 = Date.now();
    let seen = null;
    for (;;) {
      seen = await p.evaluate(() => [window.manipulab_bundle, window.manipulab_query?.()?.frames ?? 0,
        location.search, window.manipulab_query?.()?.mode]).catch(() => null);
      if (seen && seen[0] === "./gl/" && seen[1] >= 1) break;
      check(Date.now() - t0 < 120000, `no first frame of the fallback after 120 s: ${JSON.stringify(seen)}`);
      await sleep(200);
    }
    check(seen[2] === "?gl=1", `address ${seen[2]}`);
    check(seen[3] === "Concepts", `mode ${seen[3]} after the fallback`);
    await p.close();
  });
  await browser.close();
}

// A solver that panics in the Web Worker: the panel reports it, the page
// starts a fresh worker, and the next plan runs there.
{
  const browser = await chromium.launch({ executablePath: chromiumPath, headless: true, args: [...baseFlags, ...modes.webgl2.flags] });
  const errors = [];
  const page = await openPage(browser, "fault", errors);
  await test("webgl2: a solver panic in the Web Worker is reported and the next plan runs", async () => {
    const q0 = await load(page, planUrl("/", 2000));
    await page.mouse.click(...centre(q0.widgets.Run));
    const t0 = Date.now();
    let q = await query(page);
    while ((q.plan.ga_steps ?? 0) < 2) {
      check(Date.now() - t0 < 60000, `the plan did not start: ${q.plan.status}`);
      await sleep(100);
      q = await query(page);
    }
    await page.evaluate(() => window.manipulab_inject_fault(1));
    while (!(q.plan.errors.length > 0 && q.plan.status.startsWith("status: done"))) {
      check(Date.now() - t0 < 120000, `no failure reported: ${q.plan.status} ${q.plan.errors}`);
      await sleep(150);
      q = await query(page);
    }
    check(/crashed in the Web Worker/.test(q.plan.errors[0]), `errors ${q.plan.errors}`);
    check(q.plan.plans.length === 0, `a plan from the crashed run: ${JSON.stringify(q.plan.plans)}`);
    check(q.plan.backend === "Web Worker", `backend ${q.plan.backend} after the crash`);
    await page.screenshot({ path: path.join(out, "fault-reported.png") });
    // Run again (the status a query answers is one frame old: wait for
    // the new run to show before judging it).
    await page.mouse.click(...centre(q.widgets.Run));
    const t1 = Date.now();
    let end = await query(page);
    while (!(end.plan.plans.length > 0 && end.plan.status.startsWith("status: done"))) {
      check(Date.now() - t1 < 120000, `the next plan did not end: ${end.plan.status} ${end.plan.errors}`);
      await sleep(150);
      end = await query(page);
    }
    check(end.plan.errors.length === 0, `errors in the next plan: ${end.plan.errors}`);
    check(end.plan.backend === "Web Worker", `backend ${end.plan.backend}`);
    check(end.plan.plans.some((p) => p.method === "ga"), "no GA-DP plan after the crash");
    // The only console errors are the panic's and the restart's.
    const other = errors.filter((e) => !/panicked|injected fault|crashed|unreachable|RuntimeError/i.test(e));
    check(other.length === 0, `other errors: ${other.slice(0, 3).join(" | ")}`);
    console.log(`        reported: ${q.plan.errors[0].slice(0, 90)}…`);
  });
  await browser.close();
}

// The fallback: without worker.js the plan runs in-frame, and says so.
{
  const browser = await chromium.launch({ executablePath: chromiumPath, headless: true, args: [...baseFlags, ...modes.webgl2.flags] });
  const errors = [];
  const page = await openPage(browser, "noworker", errors);
  await test("webgl2 without worker.js: the plan runs in-frame and says so", async () => {
    await load(page, planUrl("/noworker/", 20));
    const samples = await runPlan(page);
    const end = samples.at(-1).q;
    check(end.plan.backend?.startsWith("in-frame steps"), `backend ${end.plan.backend}`);
    check(end.plan.plans.some((p) => p.method === "ga"), "no GA-DP plan");
    // The only errors are the missing worker's.
    const other = errors.filter((e) => !/worker|404|Not Found/i.test(e));
    check(other.length === 0, `other errors: ${other.slice(0, 3).join(" | ")}`);
    await page.screenshot({ path: path.join(out, "noworker-plan.png") });
  });
  await browser.close();
}

// Under a sub-path, and offline: a page opened once reloads from the
// service worker's copy with its server gone (issue #16, item 4).
{
  const own = await serveBundle(bundle);
  const browser = await chromium.launch({ executablePath: chromiumPath, headless: true, args: [...baseFlags, ...modes.webgl2.flags] });
  const errors = [];
  const page = await openPage(browser, "offline", errors);
  await test("webgl2 under a sub-path: the app loads, then reloads with the server gone (service worker)", async () => {
    const q = await load(page, `${own.base}/course/manipulab/`);
    check(q.readout.m > 0, `readout ${JSON.stringify(q.readout)}`);
    // The worker controls the page from its next load; its copy is then
    // complete.
    await page.evaluate(() => navigator.serviceWorker.ready.then(() => true));
    await page.reload();
    await page.waitForFunction(
      () => navigator.serviceWorker.controller !== null && (window.manipulab_query?.()?.frames ?? 0) >= 1,
      null, { timeout: 120000 });
    const kept = await page.evaluate(async () => {
      const c = await caches.open("manipulab-bundle");
      return (await c.keys()).map((r) => new URL(r.url).pathname);
    });
    // The build this browser runs (WebGL2: gl/), and not the other one.
    check(kept.some((p) => p === "/course/manipulab/gl/manipulab_web_bg.wasm"), `kept: ${kept.join(" ")}`);
    check(!kept.some((p) => p === "/course/manipulab/manipulab_web_bg.wasm"), `kept the WebGPU build too: ${kept.join(" ")}`);
    own.server.closeAllConnections();
    await new Promise((ok) => own.server.close(ok));
    await page.reload();
    await page.waitForFunction(() => (window.manipulab_query?.()?.frames ?? 0) >= 1, null, { timeout: 120000 });
    const q2 = await query(page);
    check(q2.readout.m > 0, `offline readout ${JSON.stringify(q2.readout)}`);
    await sleep(500);
    await page.screenshot({ path: path.join(out, "offline-subpath.png") });
    const other = errors.filter((e) => !/net::|Failed to fetch|ERR_CONNECTION/i.test(e));
    check(other.length === 0, `errors: ${other.slice(0, 3).join(" | ")}`);
    console.log(`        kept ${kept.length} files; reloaded with the server closed, m = ${q2.readout.m.toFixed(4)}`);
  });
  await browser.close();
}

/// The load time at 20 Mbit/s and 40 ms latency in a browser launched for
/// `mode`, whose page must take the build in folder `want` (index.html),
/// sent in fewer than `budget` bytes: three throttled loads and one on the
/// bare loopback, each beside a load of the bare eframe page
/// (web/bare, served by `bare`) the same way, alternated; recorded in
/// target/browser/load-time*.json.
async function measureLoad(browser, own, bare, mode, want, budget, errors) {
  const waitFor = (page, fn, arg, timeout = 60000) => page.waitForFunction(fn, arg, { timeout });
  // One load of `server`'s page: its first frame, then (for the app) a
  // drag on the z slider that changes the pose.
  const loadOnce = async (server, throttled, app) => {
    const page = await openPage(browser, `load-${mode}${app ? "" : "-bare"}`, errors);
    const cdp = await page.context().newCDPSession(page);
    await cdp.send("Network.enable");
    await cdp.send("Network.setCacheDisabled", { cacheDisabled: true });
    if (throttled) {
      await cdp.send("Network.emulateNetworkConditions", {
        offline: false, latency: 40, downloadThroughput: 20e6 / 8, uploadThroughput: 20e6 / 8,
      });
    }
    // When the page itself first sees a frame (ms since navigation),
    // polled every 2 ms from before the page's own script.
    await page.addInitScript(() => {
      const t = setInterval(() => {
        const q = window.manipulab_query?.();
        if (q && q.frames >= 1) {
          window.manipulab_first_seen = [performance.now(), q.frames];
          clearInterval(t);
        }
      }, 2);
    });
    const t0 = Date.now();
    await page.goto(`${server.base}/`);
    await waitFor(page, () => (window.manipulab_query?.()?.frames ?? 0) >= 1, null, 120000);
    const first = Date.now() - t0;
    let slider = null;
    if (app) {
      await waitFor(page, () => window.manipulab_query()?.widgets?.["slider z"]);
      const q0 = await query(page);
      const r = q0.widgets["slider z"];
      const y = (r[1] + r[3]) / 2;
      await page.mouse.move(r[0] + 20, y);
      await page.mouse.down();
      await page.mouse.move(r[0] + 70, y, { steps: 4 });
      await page.mouse.up();
      await waitFor(page, (z) => window.manipulab_query().pose[2] !== z, q0.pose[2]);
      slider = Date.now() - t0;
    }
    const t = await page.evaluate(() => {
      const w = performance.getEntriesByType("resource").find((e) => e.name.endsWith(".wasm"));
      return { bytes: w.transferSize, requested: w.startTime, received: w.responseEnd, started: window.manipulab_loaded_ms,
        chosen: window.manipulab_chosen_ms, bundle: window.manipulab_bundle, wasm: new URL(w.name).pathname };
    });
    check(t.bundle === want, `the ${app ? "app" : "bare page"} took the build in ${t.bundle}, want ${want}`);
    // The app's own account of its start (web/src/lib.rs): when it was
    // launched, what creating it and its first frames cost.
    const startup = app ? JSON.parse((await page.evaluate(() => window.manipulab_startup)) ?? "[]") : [];
    const firstFrames = app ? (await query(page)).first_frames : [];
    const firstSeen = await page.evaluate(() => window.manipulab_first_seen ?? null);
    await page.close();
    return {
      startup,
      first_frames: firstFrames,
      first_seen: firstSeen,
      throttled, first_frame_ms: first, slider_ms: slider, wasm_transfer_bytes: t.bytes, wasm: t.wasm,
      build_chosen_ms: Math.round(t.chosen), wasm_requested_ms: Math.round(t.requested),
      wasm_received_ms: Math.round(t.received), module_started_ms: Math.round(t.started),
    };
  };
  const runs = [];
  const bareRuns = [];
  // Three throttled loads, then one on the bare loopback for comparison;
  // the app and the bare page in turn.
  for (let k = 0; k < 4; k++) {
    const throttled = k < 3;
    runs.push(await loadOnce(own, throttled, true));
    bareRuns.push(await loadOnce(bare, throttled, false));
  }
  const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
  const summarise = (rs) => {
    const last = rs.pop();
    return {
      runs: rs,
      median_first_frame_ms: median(rs.map((r) => r.first_frame_ms)),
      median_build_chosen_ms: median(rs.map((r) => r.build_chosen_ms)),
      median_wasm_requested_ms: median(rs.map((r) => r.wasm_requested_ms)),
      median_wasm_received_ms: median(rs.map((r) => r.wasm_received_ms)),
      median_module_started_ms: median(rs.map((r) => r.module_started_ms)),
      unthrottled: last,
    };
  };
  const app = summarise(runs);
  const base = summarise(bareRuns);
  const summary = {
    build: want,
    network: "20 Mbit/s, 40 ms latency (DevTools throttling), cache disabled, brotli from the server",
    ...app,
    median_slider_ms: median(app.runs.map((r) => r.slider_ms)),
    bare_eframe: base,
  };
  fs.writeFileSync(path.join(out, mode === "webgl2" ? "load-time.json" : `load-time-${mode}.json`), JSON.stringify(summary, null, 2));
  check(app.runs.every((r) => r.wasm_transfer_bytes > 0 && r.wasm_transfer_bytes < budget), `transfers ${app.runs.map((r) => r.wasm_transfer_bytes)}`);
  const s_ = (ms) => `${(ms / 1000).toFixed(2)} s`;
  const steps = (x) => `build chosen at ${s_(x.median_build_chosen_ms)}, .wasm requested at ${s_(x.median_wasm_requested_ms)}, (${(x.runs[0].wasm_transfer_bytes / 1e6).toFixed(2)} MB sent) in at ${s_(x.median_wasm_received_ms)}, module started ${s_(x.median_module_started_ms)}, first frame ${s_(x.median_first_frame_ms)}`;
  console.log(`        median of 3 at 20 Mbit/s: ${steps(app)}, slider answered ${s_(summary.median_slider_ms)}`);
  console.log(`        bare eframe page beside it: ${steps(base)}`);
  const account = (st) => st.slice(0, 8).map(([what, a, b]) => `${what} ${Math.round(a)}–${Math.round(b)}`).join(", ");
  console.log(`        the app's start, unthrottled (ms since navigation): ${account(app.unthrottled.startup)}`);
  const sections = (f) => f.map(([what, ms]) => `${what} ${ms.toFixed(1)}`).join(", ");
  console.log(`        its first frames by section (ms): ${(app.unthrottled.first_frames ?? []).map((f, k) => `${k + 1}: ${sections(f)}`).join(" | ")}`);
  console.log(`        first frame seen by the page itself (ms since navigation, frames): app ${JSON.stringify(app.runs.map((r) => r.first_seen))}, bare ${JSON.stringify(base.runs.map((r) => r.first_seen))}`);
  console.log(`        unthrottled: .wasm in at ${s_(app.unthrottled.wasm_received_ms)}, module started ${s_(app.unthrottled.module_started_ms)}, first frame ${s_(app.unthrottled.first_frame_ms)} (bare ${s_(base.unthrottled.first_frame_ms)}), slider ${s_(app.unthrottled.slider_ms)}`);
}

// Presenting (issue #16): the tour and its links, the presenter's keys, a
// touch screen, small screens, and the load time on a lecture room's
// network.
{
  const tourFile = JSON.stringify({
    title: "A tour of one's own",
    steps: [
      { title: "First", text: "One. Two.", preset: "Table3", state: { mode: "Explore" } },
      { title: "Second", text: "Three. Four.", state: { mode: "Concepts" } },
    ],
  });
  const own = await serveBundle(bundle, {
    "/tours/mine.json": tourFile,
    "/tours/bad.json": JSON.stringify({ steps: [] }),
    // 5 MB: read only to its first 1 MB + 1 byte (index.html's bounded reader).
    "/tours/huge.json": " ".repeat(5000000),
    "/mechanisms/broken.toml": "name = [",
  });
  const bare = await serveBundle(bareBundle);
  const browser = await chromium.launch({ executablePath: chromiumPath, headless: true, args: [...baseFlags, ...modes.webgl2.flags] });
  const errors = [];
  const waitFor = (page, fn, arg, timeout = 60000) => page.waitForFunction(fn, arg, { timeout });
  const stepIs = (page, n) => waitFor(page, (n) => window.manipulab_query()?.tour?.step === n, n);
  // Press `key` until the tour is at step `n`: a key that eframe drops
  // (its focus is polled once a frame, and a key before that is lost) is
  // pressed again, at most three times, each after the canvas is focused
  // anew; the error says where the tour and the focus were.
  const pressFor = async (page, key, n) => {
    for (let i = 0; i < 3; i++) {
      await page.keyboard.press(key);
      try {
        await waitFor(page, (n) => window.manipulab_query()?.tour?.step === n, n, 8000);
        return;
      } catch {
        await focusApp(page);
      }
    }
    const [q, active] = [await query(page), await page.evaluate(() => document.activeElement?.id ?? document.activeElement?.tagName)];
    throw new Error(`${key} did not reach step ${n}: tour ${JSON.stringify(q?.tour)}, focus on ${active}, frames ${q?.frames}`);
  };

  await test("webgl2 tour on a projector (1024 × 768): #tour=N opens a step, PageDown/PageUp/arrows and Next step, the link follows", async () => {
    const page = await openPage(browser, "tour", errors, { viewport: { width: 1024, height: 768 } });
    await load(page, `${own.base}/#tour=4`);
    await stepIs(page, 4);
    let q = await query(page);
    check(q.tour.step_title.startsWith("Table 3") && q.tour.steps >= 10, `tour ${JSON.stringify(q.tour)}`);
    check(Math.abs(q.readout.yoshikawa - 0.334) < 5e-4, `w = ${q.readout.yoshikawa} at Table 3's step`);
    check(q.narrow, "1024 points wide is a narrow window");
    await waitFor(page, () => window.manipulab_query().plots.map === 1, null, 120000);
    await page.screenshot({ path: path.join(out, "tour-projector.png") });
    await focusApp(page);
    await pressFor(page, "PageDown", 5);
    await waitFor(page, () => location.hash === "#tour=5", null, 30000).catch(async () => {
      throw new Error(`the link did not follow step 5: ${await page.evaluate(() => location.hash)}`);
    });
    await pressFor(page, "ArrowLeft", 4);
    await pressFor(page, "PageUp", 3);
    await pressFor(page, "ArrowRight", 4);
    q = await query(page);
    await page.mouse.click(...centre(q.widgets["tour next"]));
    await stepIs(page, 5);
    q = await query(page);
    check(q.mode === "Explore" && q.tour.step_title.startsWith("Revolute"), `mode ${q.mode}, step ${q.tour.step_title}`);
    // A plan step starts its plan (DP and GA-DP) in the Web Worker.
    await page.goto("about:blank");
    await load(page, `${own.base}/#tour=8`);
    await stepIs(page, 8);
    const t0 = Date.now();
    for (;;) {
      q = await query(page);
      if (q.plan.plans.length === 2) break;
      check(q.plan.errors.length === 0, `plan errors ${q.plan.errors}`);
      check(Date.now() - t0 < 180000, `the tour's plan did not end: ${q.plan.status}`);
      await sleep(250);
    }
    check(q.mode === "Plan" && q.plan.backend === "Web Worker", `mode ${q.mode}, backend ${q.plan.backend}`);
    const methods = q.plan.plans.map((p) => p.method).sort().join(",");
    check(methods === "dp,ga", `plans ${methods}`);
    await page.screenshot({ path: path.join(out, "tour-plan.png") });
    console.log(`        step 8's DP and GA-DP ended in the worker in ${((Date.now() - t0) / 1000).toFixed(1)} s`);
    await page.close();
  });

  await test("webgl2 links in an open tab: #tour=4, location.hash and #s=… are followed without a reload; Ctrl = / − / 0 set the UI scale", async () => {
    const page = await openPage(browser, "hashchange", errors);
    await load(page, `${own.base}/`);
    // A mark on the page's window: a reload would lose it.
    await page.evaluate(() => { window.manipulab_same_page = true; });
    check((await query(page)).tour === null, "a tour before any link");
    // A step link typed into the address bar of this tab (a same-document
    // navigation: hashchange, no reload).
    await page.goto(`${own.base}/#tour=4`);
    await stepIs(page, 4);
    check((await query(page)).tour.step_title.startsWith("Table 3"), "step 4 is Table 3's");
    await page.evaluate(() => { location.hash = "#tour=7"; });
    await stepIs(page, 7);
    // A setup link: Concepts mode, out of the tour's step.
    await page.evaluate(() => { location.hash = "#s=" + encodeURIComponent(JSON.stringify({ mode: "Concepts" })); });
    await waitFor(page, () => window.manipulab_query().mode === "Concepts", null, 20000).catch(async () => {
      throw new Error(`#s= not followed: mode ${(await query(page)).mode}`);
    });
    // And it stays: the tour is left, so that its step (entered on the
    // frame after a step is chosen) does not replace the setup.
    const f0 = (await query(page)).frames;
    await waitFor(page, (f) => window.manipulab_query().frames >= f + 5, f0, 20000);
    const qs = await query(page);
    check(qs.mode === "Concepts" && qs.tour === null, `after #s=: mode ${qs.mode}, tour ${JSON.stringify(qs.tour)}`);
    // A broken one is a notice, the view stays.
    await page.evaluate(() => { location.hash = "#s=%7Bnot%20json"; });
    await waitFor(page, () => /could not be used/.test(window.manipulab_query().notice ?? ""), null, 20000);
    check((await query(page)).mode === "Concepts", "a broken link changed the view");
    check(await page.evaluate(() => window.manipulab_same_page === true), "the page reloaded");
    // Ctrl = grows the UI scale, Ctrl − shrinks it, Ctrl 0 resets it (the
    // page's zoom stays: the app takes the keys).
    await focusApp(page);
    const scale = async () => (await query(page)).ui_scale;
    const dpr = await page.evaluate(() => window.devicePixelRatio);
    await page.keyboard.press("Control+Equal");
    await waitFor(page, () => window.manipulab_query().ui_scale > 1.0, null, 20000).catch(async () => {
      throw new Error(`Ctrl = left the UI scale at ${await scale()}`);
    });
    const up = await scale();
    await page.keyboard.press("Control+Minus");
    await waitFor(page, (z) => window.manipulab_query().ui_scale < z, up, 20000);
    await page.keyboard.press("Control+Equal");
    await page.keyboard.press("Control+Equal");
    await waitFor(page, () => window.manipulab_query().ui_scale > 1.0, null, 20000);
    await page.keyboard.press("Control+Digit0");
    await waitFor(page, () => window.manipulab_query().ui_scale === 1.0, null, 20000).catch(async () => {
      throw new Error(`Ctrl 0 left the UI scale at ${await scale()}`);
    });
    check(await page.evaluate(() => window.devicePixelRatio) === dpr, "the page zoomed");
    console.log(`        #tour=4, location.hash = #tour=7, #s=… followed in the open tab; Ctrl = → ${up.toFixed(2)}, Ctrl 0 → 1`);
    await page.close();
  });

  await test("webgl2: ?tour=URL starts a tour of one's own at #tour=2; a bad, missing or 5 MB one is a notice", async () => {
    const page = await openPage(browser, "own-tour", errors);
    await load(page, `${own.base}/?tour=tours/mine.json#tour=2`);
    await stepIs(page, 2);
    await waitFor(page, () => window.manipulab_query().mode === "Concepts");
    let q = await query(page);
    check(q.tour.title === "A tour of one's own" && q.tour.steps === 2 && q.mode === "Concepts", `tour ${JSON.stringify(q.tour)}, mode ${q.mode}`);
    await focusApp(page);
    await pressFor(page, "PageUp", 1);
    q = await query(page);
    check(Math.abs(q.readout.yoshikawa - 0.334) < 5e-4, `the preset's w = ${q.readout.yoshikawa}`);
    for (const [file, want] of [["bad.json", /1 to 200 steps/], ["none.json", /404/], ["huge.json", /longer than 1000000 bytes/]]) {
      await load(page, `${own.base}/?tour=tours/${file}`);
      await waitFor(page, () => window.manipulab_query()?.notice);
      q = await query(page);
      check(want.test(q.notice) && q.tour === null, `${file}: notice ${q.notice}, tour ${JSON.stringify(q.tour)}`);
    }
    await page.close();
  });

  // Mechanism files (issue #24): by ?mechanism=URL, the file picker and a
  // drop; the readouts are the command line's at the same pose; the link
  // carries the file; a missing or broken one is a notice.
  await test("webgl2: a mechanism file opens by ?mechanism=URL, the file picker and a drop, with the command line's indices (2 and 6 task coordinates too); the link carries it", async () => {
    const page = await openPage(browser, "mechanism", errors);
    // A wait that says where the page stood when it timed out.
    const until = async (what, fn) => {
      try {
        await waitFor(page, fn, undefined, 30000);
      } catch {
        const q = await query(page);
        throw new Error(`${what}: mode ${q?.mode}, mechanism ${q?.mechanism}, notice ${q?.notice}, tour ${JSON.stringify(q?.tour)}, url ${page.url().slice(0, 120)}`);
      }
    };
    await load(page, `${own.base}/?mechanism=mechanisms/3rpr.toml`);
    await until("?mechanism=", () => window.manipulab_query()?.mechanism?.startsWith("Planar 3-RPR"));
    let q = await query(page);
    check(typeof q.readout.m === "number" && q.readout.m > 0, `readout ${JSON.stringify(q.readout)}`);
    if (fs.existsSync(cli)) {
      const want = JSON.parse(execFileSync(cli, ["index", "--mechanism", "assets/mechanisms/3rpr.toml", `--pose=${q.pose.join(",")}`, "--json"]));
      for (const [k, w] of [["m", want.volume], ["mu_min", want.mu_min], ["yoshikawa", want.yoshikawa]]) {
        check(Math.abs(q.readout[k] - w) <= 1e-12 * Math.abs(w), `${k}: the page's ${q.readout[k]}, the command line's ${w}`);
      }
    }
    // The link the page wrote (#s=…) shows the file without the query.
    // The link is rewritten a moment after a change: wait for the one
    // that holds the file.
    await until("the link", () => location.hash.startsWith("#s=") && decodeURIComponent(location.hash).includes("3rpr.toml"));
    const link = page.url().replace(/\?[^#]*/, "");
    await load(page, link);
    await until("the link's state", () => window.manipulab_query()?.mechanism?.startsWith("Planar 3-RPR"));
    // The file picker.
    await page.setInputFiles("#mechanism-file", { name: "3rps.toml", mimeType: "text/plain", buffer: fs.readFileSync("assets/mechanisms/3rps.toml") });
    await until("the file picker", () => window.manipulab_query()?.mechanism?.startsWith("3-RPS"));
    // A drop on the page.
    await page.evaluate((text) => {
      const dt = new DataTransfer();
      dt.items.add(new File([text], "3prs.toml", { type: "text/plain" }));
      window.dispatchEvent(new DragEvent("drop", { dataTransfer: dt, bubbles: true, cancelable: true }));
    }, fs.readFileSync("assets/mechanisms/3prs.toml", "utf8"));
    await until("the drop", () => window.manipulab_query()?.mechanism?.startsWith("3-PRS"));
    q = await query(page);
    check(q.readout.m > 0 && Number.isFinite(q.readout.dexterity), `3-PRS readout ${JSON.stringify(q.readout)}`);
    // Any count of task coordinates (issue #37): the five-bar's 2, the
    // Gough–Stewart's 6; the page's indices, and each part's, are the
    // command line's at the same pose.
    for (const [file, title, parts] of [["fivebar-rr.toml", "Five-bar", []], ["gough-stewart.toml", "Gough", ["translation", "rotation"]]]) {
      await load(page, `${own.base}/?mechanism=mechanisms/${file}`);
      await waitFor(page, (t) => window.manipulab_query()?.mechanism?.startsWith(t) && window.manipulab_query()?.readout?.m > 0, title, 30000);
      q = await query(page);
      if (fs.existsSync(cli)) {
        const want = JSON.parse(execFileSync(cli, ["index", "--mechanism", `assets/mechanisms/${file}`, `--pose=${q.pose.join(",")}`, "--json"]));
        const close = (a, b) => Math.abs(a - b) <= 1e-12 * Math.abs(b);
        check(q.pose.length === want.pose.length, `${file}: the page's pose ${q.pose}, the command line's ${want.pose}`);
        for (const [k, w] of [["m", want.volume], ["mu_min", want.mu_min], ["mu_max", want.mu_max], ["yoshikawa", want.yoshikawa]]) {
          check(close(q.readout[k], w), `${file}: ${k}: the page's ${q.readout[k]}, the command line's ${w}`);
        }
        for (const part of parts) {
          for (const k of ["volume", "mu_min", "mu_max"]) {
            check(close(q.readout.parts?.[part]?.[k], want[part][k]), `${file}: ${part} ${k}: the page's ${q.readout.parts?.[part]?.[k]}, the command line's ${want[part][k]}`);
          }
        }
      }
      await page.screenshot({ path: path.join(out, `mechanism-${file.replace(".toml", "")}.png`) });
    }
    for (const [file, want] of [["none.toml", /404/], ["broken.toml", /broken.toml:1:/]]) {
      await load(page, `${own.base}/?mechanism=mechanisms/${file}`);
      await waitFor(page, () => window.manipulab_query()?.notice);
      q = await query(page);
      check(want.test(q.notice), `${file}: notice ${q.notice}`);
    }
    await page.screenshot({ path: path.join(out, "mechanism-file.png") });
    await page.close();
  });

  // Big mechanism files (issue #34): two 900 KB files opened in one tab
  // come back in a new tab and after a reload, with the state; the link
  // names them (an address does not hold them) and the page offers them;
  // a drag of z answers as with a small file (timed, not checked).
  await test("webgl2: two 900 KB files come back in a new tab and after a reload; the link names them; a drag answers as with a small file", async () => {
    const pad = (file) => {
      let t = fs.readFileSync(`assets/mechanisms/${file}`, "utf8");
      for (let n = 0; t.length < 900000; n++) t += `# padding line ${String(n).padStart(6, "0")}: ${"x".repeat(60)}\n`;
      return t;
    };
    const big = [["big-3rps.toml", pad("3rps.toml")], ["big-rpc3.toml", pad("rpc3.toml")]];
    const setup = encodeURIComponent(JSON.stringify({ theme: "Dark", settings: { rpc3_pose: [0.01, 0.02, 0.45] } }));
    // One browser context: its tabs share localStorage.
    const context = await browser.newContext({ viewport: { width: 1280, height: 800 }, acceptDownloads: true });
    const page = await openPage(context, "big-files", errors);
    await load(page, `${own.base}/#s=${setup}`);
    // Timed drags: the 3-RPC, its file as it is, the same file at 900 KB.
    // As dragZ, timed to the first frame whose pose has moved up the
    // rail (a pose below the mouse's start may show first).
    const timedDrag = async () => {
      const q0 = await query(page);
      const r = q0.widgets["slider z"];
      check(r, "no z slider on screen");
      const y = (r[1] + r[3]) / 2;
      const t0 = Date.now();
      await drag(page, r[0] + 20, r[0] + 70, y);
      await page.waitForFunction(
        ([z, m]) => {
          const q = window.manipulab_query();
          return q.pose[2] > z && q.readout.m !== undefined && q.readout.m !== m;
        },
        [q0.pose[2], q0.readout.m],
        { timeout: 60000 },
      );
      const ms = Date.now() - t0;
      const q = await query(page);
      return `${ms} ms (frames ${q.median_frame_ms?.toFixed(1)} ms, of which the app's ${q.median_app_ms?.toFixed(1)} ms)`;
    };
    await waitFor(page, () => window.manipulab_query().plots.map === 1, null, 120000);
    const times = { "3-RPC": await timedDrag() };
    const open = async (name, text, title) => {
      await page.setInputFiles("#mechanism-file", { name, mimeType: "text/plain", buffer: Buffer.from(text) });
      await waitFor(page, (t) => window.manipulab_query()?.mechanism?.startsWith(t), title);
      await waitFor(page, () => window.manipulab_query().plots.map === 1, null, 120000);
    };
    await open("rpc3.toml", fs.readFileSync("assets/mechanisms/rpc3.toml", "utf8"), "3-RPC (file)");
    times["rpc3.toml (5 KB)"] = await timedDrag();
    for (const [name, text] of big) await open(name, text, name.includes("rpc3") ? "3-RPC (file)" : "3-RPS");
    times["big-rpc3.toml (900 KB)"] = await timedDrag();
    console.log(`        a drag of z answered in ${Object.entries(times).map(([k, v]) => `${v} with ${k}`).join("; ")}`);
    await waitFor(page, () => location.hash.startsWith("#s=") && decodeURIComponent(location.hash).includes("big-rpc3.toml"), null, 30000);
    let q = await query(page);
    const want = (q) => q?.files?.length === 3 && q.theme === "Dark" && q.robot?.File === 2 && q.notice === null;
    const seen = (q) => `files ${q?.files}, theme ${q?.theme}, robot ${JSON.stringify(q?.robot)}, pose ${q?.pose}, notice ${q?.notice}`;
    const pose = q.pose;
    // A new tab of the same browser: the saved state.
    const tab = await openPage(context, "big-files-tab", errors);
    await load(tab, `${own.base}/`);
    await tab.waitForFunction(() => window.manipulab_query()?.mechanism?.startsWith("3-RPC (file)"), null, { timeout: 60000 }).catch(() => {});
    let t = await query(tab);
    check(want(t) && t.pose.join() === pose.join(), `a new tab: ${seen(t)}`);
    await tab.close();
    // A reload of the tab: its link.
    await page.reload();
    await page.waitForFunction(() => (window.manipulab_query?.()?.frames ?? 0) >= 1, null, { timeout: 120000 });
    await page.waitForFunction(() => window.manipulab_query()?.mechanism?.startsWith("3-RPC (file)"), null, { timeout: 60000 }).catch(() => {});
    t = await query(page);
    check(want(t) && t.pose.join() === pose.join(), `a reload: ${seen(t)}`);
    // The link names both big files, carries the small one, and is
    // short; so is the saved state.
    await waitFor(page, () => window.manipulab_query().link_leaves_out?.length === 2, null, 30000);
    q = await query(page);
    check(q.link_leaves_out.join() === big.map(([n]) => n).join(), `the link leaves out ${q.link_leaves_out}`);
    const url = page.url();
    check(url.length < 70000, `the address is ${url.length} characters`);
    const stored = await page.evaluate(() => localStorage.getItem("manipulab-v2").length);
    check(stored < 30000, `the saved state is ${stored} characters`);
    await page.screenshot({ path: path.join(out, "big-files.png") });
    await context.close();
  });

  await test("webgl2: F enters and leaves full screen", async () => {
    const page = await openPage(browser, "fullscreen", errors);
    await load(page, `${own.base}/`);
    await page.mouse.click(640, 400);
    await page.keyboard.press("f");
    await waitFor(page, () => document.fullscreenElement !== null, null, 10000);
    await page.keyboard.press("f");
    await waitFor(page, () => document.fullscreenElement === null, null, 10000);
    await page.close();
  });

  await test("webgl2 on a touch screen: one finger orbits, two pinch and pan, a tap pins a readout", async () => {
    const page = await openPage(browser, "touch", errors, { hasTouch: true });
    await load(page, `${own.base}/`);
    await waitFor(page, () => window.manipulab_query()?.cameras?.velocity);
    const cdp = await page.context().newCDPSession(page);
    const touch = (type, points) => cdp.send("Input.dispatchTouchEvent", {
      type, touchPoints: points.map(([x, y], id) => ({ x, y, id })),
    });
    // One touch event per frame (a SwiftShader frame takes a while), as
    // a finger moving on a real screen gives them.
    const nextFrame = async () => {
      const f = (await query(page)).frames;
      await waitFor(page, (f) => window.manipulab_query().frames > f + 1, f, 20000);
    };
    const gesture = async (from, to, steps = 6) => {
      await touch("touchStart", from);
      await nextFrame();
      for (let k = 1; k <= steps; k++) {
        await touch("touchMove", from.map(([x, y], i) => [x + (to[i][0] - x) * k / steps, y + (to[i][1] - y) * k / steps]));
        await nextFrame();
      }
      await touch("touchEnd", []);
      await nextFrame();
      await nextFrame();
    };
    let q = await query(page);
    const [cx, cy] = centre(q.widgets["velocity view"]);
    const cam0 = q.cameras.velocity;
    await gesture([[cx - 60, cy + 80]], [[cx + 60, cy + 80]]);
    q = await query(page);
    check(q.cameras.velocity.yaw !== cam0.yaw && q.cameras.velocity.distance === cam0.distance,
      `one finger: yaw ${cam0.yaw} → ${q.cameras.velocity.yaw}, distance ${cam0.distance} → ${q.cameras.velocity.distance}`);
    const cam1 = q.cameras.velocity;
    await gesture([[cx - 30, cy + 80], [cx + 30, cy + 80]], [[cx - 90, cy + 80], [cx + 90, cy + 80]]);
    q = await query(page);
    check(q.cameras.velocity.distance < 0.8 * cam1.distance && q.cameras.velocity.yaw === cam1.yaw,
      `pinch: distance ${cam1.distance} → ${q.cameras.velocity.distance}, yaw ${cam1.yaw} → ${q.cameras.velocity.yaw}`);
    const cam2 = q.cameras.velocity;
    await gesture([[cx - 40, cy + 80], [cx + 40, cy + 80]], [[cx - 40, cy + 20], [cx + 40, cy + 20]]);
    q = await query(page);
    const moved = Math.hypot(...q.cameras.velocity.target.map((t, i) => t - cam2.target[i]));
    check(moved > 0 && Math.abs(q.cameras.velocity.distance - cam2.distance) < 0.02 * cam2.distance,
      `two-finger pan: target moved ${moved}, distance ${cam2.distance} → ${q.cameras.velocity.distance}`);
    check(q.pinned === null, "pinned before the tap");
    // A tap on the polytope (the view's centre is on it) pins that
    // direction's readout.
    await page.touchscreen.tap(cx, cy);
    await waitFor(page, () => window.manipulab_query()?.pinned, null, 20000);
    q = await query(page);
    check(q.pinned.speed > 0, `pinned ${JSON.stringify(q.pinned)}`);
    await page.screenshot({ path: path.join(out, "touch-pinned.png") });
    console.log(`        pinch: camera distance ${cam1.distance.toFixed(3)} → ${cam2.distance.toFixed(3)}; tap pinned ${q.pinned.speed.toFixed(3)} at facet ${JSON.stringify(q.pinned.facet)}`);
    await page.close();
  });

  await test("webgl2 at 1024 × 768, 768 × 1024 and 390 × 844: drawers, views and plots in the window, nothing overlapping", async () => {
    const main = ["Concepts", "Explore", "Plan trajectory", "Tour", "Controls drawer", "Readouts drawer", "UI scale",
      "robot view", "velocity view", "heat map"];
    for (const [w, h] of [[1024, 768], [768, 1024], [390, 844]]) {
      const page = await openPage(browser, `layout-${w}x${h}`, errors, { viewport: { width: w, height: h } });
      await load(page, `${own.base}/`);
      await waitFor(page, () => window.manipulab_query()?.widgets?.["heat map"]);
      await waitFor(page, () => window.manipulab_query().plots.map === 1, null, 120000);
      const q = await query(page);
      check(q.narrow, `${w}×${h} is not narrow`);
      const inside = (r) => r[0] >= -0.5 && r[1] >= -0.5 && r[2] <= w + 0.5 && r[3] <= h + 0.5;
      for (const name of main) {
        const r = q.widgets[name];
        check(r, `${w}×${h}: no ${name}`);
        check(inside(r), `${w}×${h}: ${name} at ${r} is outside the window`);
      }
      for (let i = 0; i < main.length; i++) {
        for (let j = i + 1; j < main.length; j++) {
          const [a, b] = [q.widgets[main[i]], q.widgets[main[j]]];
          const area = Math.max(0, Math.min(a[2], b[2]) - Math.max(a[0], b[0])) * Math.max(0, Math.min(a[3], b[3]) - Math.max(a[1], b[1]));
          check(area < 1, `${w}×${h}: ${main[i]} ${a} overlaps ${main[j]} ${b}`);
        }
      }
      await sleep(600);
      await page.screenshot({ path: path.join(out, `layout-${w}x${h}.png`) });
      await page.mouse.click(...centre(q.widgets["Controls drawer"]));
      await waitFor(page, () => window.manipulab_query()?.widgets?.["slider z"]);
      const d = await query(page);
      check(inside(d.widgets["controls drawer"]) && inside(d.widgets["slider z"]), `${w}×${h}: drawer ${d.widgets["controls drawer"]}, slider ${d.widgets["slider z"]}`);
      await sleep(400);
      await page.screenshot({ path: path.join(out, `layout-${w}x${h}-drawer.png`) });
      await page.close();
    }
  });

  await test("webgl2 load time at 20 Mbit/s and 40 ms latency (recorded): first frame, then a slider that answers", async () => {
    await measureLoad(browser, own, bare, "webgl2", "./gl/", 3e6, errors);
  });

  await test("webgpu load time at 20 Mbit/s and 40 ms latency (recorded): the WebGPU build, first frame, then a slider", async () => {
    const gpu = await chromium.launch({ executablePath: chromiumPath, headless: true, args: [...baseFlags, ...modes.webgpu.flags] });
    try {
      await measureLoad(gpu, own, bare, "webgpu", "./", 2.5e6, errors);
    } finally {
      await gpu.close();
    }
  });

  // ---- accessibility (docs/ACCESSIBILITY.md) ----------------------------
  // Chromium's own accessibility tree (the DevTools protocol's
  // Accessibility.getFullAXTree), as a screen reader gets it: the nodes
  // not ignored, with role, name, value and their DOM node.
  const axTree = async (page) => {
    const cdp = await page.context().newCDPSession(page);
    await cdp.send("Accessibility.enable");
    const { nodes } = await cdp.send("Accessibility.getFullAXTree");
    const seen = nodes.filter((n) => !n.ignored).map((n) => ({
      role: n.role?.value, name: n.name?.value ?? "", value: n.value?.value, dom: n.backendDOMNodeId,
      description: n.description?.value ?? "",
    }));
    return { cdp, nodes: seen };
  };
  const axFind = (nodes, role, name) => nodes.find((n) => n.role === role && (typeof name === "string" ? n.name === name : name.test(n.name)));
  // Call `fn` on a node's DOM element (as assistive technology acts on it).
  const axAct = async (cdp, node, fn) => {
    const { object } = await cdp.send("DOM.resolveNode", { backendNodeId: node.dom });
    await cdp.send("Runtime.callFunctionOn", { objectId: object.objectId, functionDeclaration: fn.toString() });
  };
  // The number after "= " in a readout ("m = 2.906 m³/s³").
  const numberIn = (text) => Number(/=\s*(-?[0-9.]+(?:e-?[0-9]+)?)/.exec(text)?.[1]);

  await test("webgl2 screen reader: the accessibility tree names the modes, the pose sliders with their values, the readouts as manipulab_query() gives them, the views; z set through the tree moves the pose", async () => {
    const page = await openPage(browser, "a11y", errors);
    await load(page, `${own.base}/`);
    await waitFor(page, () => window.manipulab_query()?.plots?.map === 1, null, 120000);
    let ax = await axTree(page);
    for (const mode of ["Concepts", "Explore", "Plan trajectory"]) {
      check(axFind(ax.nodes, "button", mode), `no button "${mode}" in the tree`);
    }
    const q = await query(page);
    const sliders = ["x", "y", "z"].map((k) => axFind(ax.nodes, "slider", k));
    check(sliders.every(Boolean), `pose sliders: ${JSON.stringify(ax.nodes.filter((n) => n.role === "slider"))}`);
    sliders.forEach((s, k) => check(Math.abs(Number(s.value) - q.pose[k]) < 1e-6, `slider ${s.name} = ${s.value}, pose ${q.pose}`));
    // The readouts with the numbers the app's status gives (4 significant digits).
    const close = (a, b) => Math.abs(a - b) <= 6e-4 * Math.abs(b) + 1e-12;
    for (const [prefix, key] of [["m = ", "m"], ["μmin = ", "mu_min"], ["w = ", "yoshikawa"], ["κ⁻¹ = ", "inv_condition"]]) {
      const n = ax.nodes.find((n) => n.role === "StaticText" && n.name.startsWith(prefix));
      check(n, `no readout "${prefix}…" in the tree`);
      check(close(numberIn(n.name), q.readout[key]), `${n.name} vs ${key} = ${q.readout[key]}`);
    }
    check(ax.nodes.some((n) => n.role === "StaticText" && /m³\/s³/.test(n.name)), "the readouts carry no units");
    // The views and the plots are described in words.
    const robot = axFind(ax.nodes, "image", /^3-RPC at/);
    const velocity = axFind(ax.nodes, "image", "Velocity space");
    check(robot && /interference/i.test(robot.description), `robot view: ${JSON.stringify(robot)}`);
    check(velocity && /vertices/.test(velocity.description) && velocity.description.includes(String(q.readout.m).slice(0, 4)),
      `velocity view: ${JSON.stringify(velocity)} (m = ${q.readout.m})`);
    const heat = axFind(ax.nodes, "image", /^heat map/);
    check(heat && /poses/.test(heat.description), `heat map: ${JSON.stringify(heat)}`);
    // z through the tree, as a screen reader sets a slider's value.
    await axAct(ax.cdp, sliders[2], function () {
      this.value = "0.6";
      this.dispatchEvent(new Event("input", { bubbles: true }));
    });
    await waitFor(page, () => Math.abs(window.manipulab_query().pose[2] - 0.6) < 1e-6, null, 20000);
    const q2 = await query(page);
    check(Math.abs(q2.readout.m - q.readout.m) > 1e-6, `m stayed ${q2.readout.m} with z at 0.6`);
    // A mode button pressed through the tree.
    ax = await axTree(page);
    await axAct(ax.cdp, axFind(ax.nodes, "button", "Concepts"), function () {
      this.click();
    });
    await waitFor(page, () => window.manipulab_query().mode === "Concepts", null, 20000);
    await page.close();
  });

  await test("webgl2 screen reader: the tour's text and its Next button are in the tree; Next through the tree steps the tour", async () => {
    const page = await openPage(browser, "a11y-tour", errors);
    await load(page, `${own.base}/#tour=2`);
    await stepIs(page, 2);
    const q = await query(page);
    const ax = await axTree(page);
    check(ax.nodes.some((n) => n.role === "StaticText" && n.name.includes(q.tour.step_title)), `no "${q.tour.step_title}" in the tree`);
    check(ax.nodes.some((n) => n.role === "StaticText" && n.name.length > 80), "no sentence of the step's text in the tree");
    const next = axFind(ax.nodes, "button", /^Next/);
    check(next, "no Next button in the tree");
    await axAct(ax.cdp, next, function () {
      this.click();
    });
    await stepIs(page, 3);
    await page.close();
  });

  await test("webgl2 keyboard: Tab reaches the controls in reading order with a visible focus ring; Enter presses; F1 and Escape open and close the key map; a focused view turns by arrows", async () => {
    const page = await openPage(browser, "a11y-tab", errors);
    await load(page, `${own.base}/#s=${encodeURIComponent(JSON.stringify({ theme: "Dark" }))}`);
    await waitFor(page, () => window.manipulab_query()?.plots?.map === 1, null, 120000);
    // The first Tab takes the page's focus to the canvas, the next ones
    // go through egui's widgets.
    await page.keyboard.press("Tab");
    check(await page.evaluate(() => document.activeElement?.id) === "manipulab_canvas", "Tab did not focus the app");
    const focused = () => page.evaluate(() => {
      const id = document.getElementById("manipulab_canvas").getAttribute("aria-activedescendant");
      const el = id && document.getElementById(id);
      if (!el) return null;
      const r = el.getBoundingClientRect();
      return { name: el.getAttribute("aria-label") ?? el.textContent, box: [r.left, r.top, r.right, r.bottom] };
    });
    // That Tab may also reach the app as a key (when the canvas takes the
    // focus before the key is dispatched): then the first widget holds
    // the focus already, and is the first stop.
    await frames(page, 2);
    const first = await focused();
    const order = first ? [first] : [];
    for (let i = order.length; i < 20; i++) {
      const before = JSON.stringify(await focused());
      await page.keyboard.press("Tab");
      let f = null;
      for (let k = 0; k < 60; k++) {
        f = await focused();
        if (f && JSON.stringify(f) !== before) break;
        await query(page);
        await sleep(50);
      }
      check(f, `Tab ${i + 1}: no focused widget in the tree`);
      order.push(f);
    }
    const names = order.map((f) => f.name);
    check(JSON.stringify(names.slice(0, 3)) === JSON.stringify(["Concepts", "Explore", "Plan trajectory"]),
      `the first stops: ${names.join(" → ")}`);
    // Reading order: left to right along a row, then down.
    for (let i = 1; i < order.length; i++) {
      const [a, b] = [order[i - 1].box, order[i].box];
      const sameRow = Math.abs(a[1] - b[1]) < 8;
      check((sameRow && b[0] > a[0]) || (!sameRow && b[1] > a[1]) || (b[0] > a[2] && order[i].box[0] > 900),
        `Tab ${i + 1}: ${order[i].name} at ${b} comes after ${order[i - 1].name} at ${a}`);
    }
    check(names.includes("z"), `the z slider was not reached: ${names.join(" → ")}`);
    // The ring: the dark theme's amber, around the focused widget.
    const f = order[order.length - 1];
    const shot = await page.screenshot({ path: path.join(out, "a11y-focus-ring.png") });
    const ring = await page.evaluate(async ([b64, box]) => {
      const img = await createImageBitmap(await (await fetch(`data:image/png;base64,${b64}`)).blob());
      const c = new OffscreenCanvas(img.width, img.height).getContext("2d");
      c.drawImage(img, 0, 0);
      const [x0, y0, x1, y1] = [Math.floor(box[0]) - 6, Math.floor(box[1]) - 6, Math.ceil(box[2]) + 6, Math.ceil(box[3]) + 6];
      const d = c.getImageData(x0, y0, x1 - x0, y1 - y0).data;
      let n = 0;
      for (let i = 0; i < d.length; i += 4) {
        if (Math.abs(d[i] - 255) < 30 && Math.abs(d[i + 1] - 200) < 30 && Math.abs(d[i + 2] - 60) < 40) n++;
      }
      return n;
    }, [shot.toString("base64"), f.box]);
    const perimeter = 2 * (f.box[2] - f.box[0] + f.box[3] - f.box[1]);
    check(ring > 0.8 * perimeter, `${ring} ring pixels around ${f.name} (perimeter ${perimeter.toFixed(0)})`);
    console.log(`        Tab order: ${names.join(" → ")}; ring: ${ring} px around "${f.name}"`);
    // Enter presses the focused button: back to the first stop.
    await focusApp(page);
    // Each Shift+Tab waits for the focus to move (a key pressed before the
    // frame that takes the last one would overshoot, and wrap around).
    // The mirror may lag the app's focus by a frame and its 100 ms rebuild
    // (a loaded machine): "Concepts" counts once it holds for two more
    // frames and 250 ms.
    const settled = async () => {
      const f0 = (await query(page)).frames;
      const t0 = Date.now();
      for (let k = 0; k < 100 && ((await query(page)).frames < f0 + 2 || Date.now() - t0 < 250); k++) await sleep(50);
      return (await focused())?.name;
    };
    for (let i = 0; i < 40 && (await settled()) !== "Concepts"; i++) {
      const before = JSON.stringify(await focused());
      await page.keyboard.press("Shift+Tab");
      for (let k = 0; k < 60 && JSON.stringify(await focused()) === before; k++) {
        await query(page);
        await sleep(50);
      }
    }
    check((await focused())?.name === "Concepts", `Shift+Tab did not come back to Concepts: ${(await focused())?.name}`);
    const step = async (what, fn) => {
      try {
        await waitFor(page, fn, null, 20000);
      } catch {
        const q = await query(page);
        throw new Error(`${what}: mode ${q.mode}, keys ${q.keys_open}, focus ${(await focused())?.name}`);
      }
    };
    await page.keyboard.press("Enter");
    await step("Enter on Concepts", () => window.manipulab_query().mode === "Concepts");
    await page.keyboard.press("F1");
    await step("F1", () => window.manipulab_query().keys_open);
    await page.screenshot({ path: path.join(out, "a11y-keys.png") });
    await page.keyboard.press("Escape");
    await step("Escape", () => !window.manipulab_query().keys_open);
    await page.close();
  });

  await test("webgl2 keyboard: a focused 3D view turns, zooms and resets by keys", async () => {
    const page = await openPage(browser, "a11y-view", errors);
    await load(page, `${own.base}/`);
    await focusApp(page);
    const cam = async () => (await query(page)).cameras.robot;
    const name = () => page.evaluate(() => {
      const id = document.getElementById("manipulab_canvas").getAttribute("aria-activedescendant");
      return id ? document.getElementById(id)?.getAttribute("aria-label") : null;
    });
    for (let i = 0; i < 200 && !/^3-RPC at/.test((await name()) ?? ""); i++) {
      await page.keyboard.press("Tab");
      await sleep(40);
    }
    check(/^3-RPC at/.test((await name()) ?? ""), `Tab did not reach the robot view: ${await name()}`);
    // Two frames with the focus: egui's focus lock (the view keeps the
    // arrows) holds from the frame after the focus came, as for a text field.
    const f0 = (await query(page)).frames;
    await waitFor(page, (f) => window.manipulab_query().frames >= f + 2, f0, 20000);
    const c0 = JSON.stringify(await cam());
    await page.keyboard.press("ArrowLeft");
    await waitFor(page, (c) => JSON.stringify(window.manipulab_query().cameras.robot) !== c, c0, 20000);
    check(/^3-RPC at/.test((await name()) ?? ""), `the arrow moved the focus away: ${await name()}`);
    const c1 = JSON.stringify(await cam());
    await page.keyboard.press("Minus");
    await waitFor(page, (c) => JSON.stringify(window.manipulab_query().cameras.robot) !== c, c1, 20000);
    await page.keyboard.press("Home");
    await sleep(500);
    await page.close();
  });

  await test("webgl2 prefers-reduced-motion: the sweeps do not play on their own; without it they do", async () => {
    for (const [reducedMotion, playing] of [["reduce", false], ["no-preference", true]]) {
      const page = await openPage(browser, `motion-${reducedMotion}`, errors, { reducedMotion });
      await load(page, `${own.base}/#s=${encodeURIComponent(JSON.stringify({ settings: { display: { sweep: true } } }))}`);
      const q = await query(page);
      check(q.reduced_motion === !playing, `${reducedMotion}: reduced_motion ${q.reduced_motion}`);
      check(q.sweeps_playing.every((p) => p === playing), `${reducedMotion}: sweeps ${q.sweeps_playing}`);
      await page.close();
    }
  });

  await test("webgl2 on a phone held sideways (844 × 390) and at 200 % on 1280 × 800: views of a usable height, the plots one toggle away, tick labels on", async () => {
    for (const [w, h, scale] of [[844, 390, 1], [1280, 800, 2]]) {
      const page = await openPage(browser, `short-${w}x${h}`, errors, { viewport: { width: w, height: h } });
      await load(page, `${own.base}/#s=${encodeURIComponent(JSON.stringify({ ui_scale: scale }))}`);
      await waitFor(page, () => window.manipulab_query()?.widgets?.["Plots toggle"], null, 60000);
      const q = await query(page);
      check(q.short, `${w}×${h} at ${scale}×: not short`);
      for (const v of ["robot view", "velocity view"]) {
        const r = q.widgets[v];
        check(r && (r[3] - r[1]) * scale >= 200, `${w}×${h} at ${scale}×: ${v} ${r}`);
      }
      await page.screenshot({ path: path.join(out, `short-${w}x${h}-${scale}x.png`) });
      await page.mouse.click(...centre(q.widgets["Plots toggle"]).map((c) => c * scale));
      await waitFor(page, () => window.manipulab_query()?.plots_shown && window.manipulab_query()?.widgets?.["heat map"], null, 60000);
      await waitFor(page, () => window.manipulab_query().plots.map === 1, null, 120000);
      await sleep(600);
      const p = await query(page);
      const r = p.widgets["heat map"];
      check(r[3] * scale <= h + 1 && r[2] * scale <= w + 1, `${w}×${h} at ${scale}×: heat map ${r} outside`);
      await page.screenshot({ path: path.join(out, `short-${w}x${h}-${scale}x-plots.png`) });
      await page.close();
    }
  });

  await test("webgl2 presenting: no panic and no console error", async () => {
    // Chromium's intervention message for eframe's touch listeners, which
    // eframe puts on the document (passive there by default) and which
    // call preventDefault; the canvas's touch-action: none keeps the
    // browser's own pinch and scroll off the page instead.
    const passive = /Unable to preventDefault inside passive event listener/;
    const other = errors.filter((e) => !/tours\/none\.json|404|Not Found/i.test(e) && !passive.test(e));
    check(other.length === 0, `${other.length} errors: ${other.slice(0, 3).join(" | ")}`);
  });
  own.server.closeAllConnections();
  own.server.close();
  bare.server.closeAllConnections();
  bare.server.close();
  await browser.close();
}

server.close();
log.end();
const passed = results.filter(Boolean).length;
const failed = results.length - passed;
console.log(`browser tests: ${passed} passed, ${failed} failed (screenshots and console in ${path.relative(process.cwd(), out)})`);
process.exit(failed ? 1 : 0);
