// Where the CPU goes while the 21 × 21 design atlas runs in the browser's
// pool of Web Workers: each Chromium process's and each thread's CPU time
// (from /proc, Linux) over the run, and the machine's busy, idle and stolen
// time, in a page with one Web Worker per core and in one told it has one
// core (docs/PERFORMANCE.md, *The browser's pool*). Usage (after
// scripts/web-build):
//   node web/tools/pool-cpu.mjs [BUNDLE] [webgl2|webgpu] [ROUNDS]
// POLL_MS=N reads the app's status every N ms during a run (200, as the
// browser test does; each read asks for a frame); WARM=1 runs the atlas
// once before the measured run (the workers started and compiled);
// STATES=1 samples the Web Workers' threads' states (running, or asleep
// and where) every 5 ms, which costs CPU of its own.
import fs from "node:fs";
import path from "node:path";
import { chromium } from "playwright-core";
import { serveBundle } from "./serve.mjs";

const bundle = path.resolve(process.argv[2] ?? "target/web-bundle");
const mode = process.argv[3] ?? "webgl2";
const rounds = Number(process.argv[4] ?? 1);
if (!["webgl2", "webgpu"].includes(mode) || !(Number.isInteger(rounds) && rounds >= 1 && rounds <= 20)) {
  console.error("usage: node web/tools/pool-cpu.mjs [BUNDLE] [webgl2|webgpu] [ROUNDS 1..20]");
  process.exit(2);
}
const flags = mode === "webgl2"
  ? ["--use-angle=swiftshader", "--enable-unsafe-swiftshader"]
  : ["--enable-unsafe-webgpu", "--enable-features=Vulkan", "--use-angle=vulkan", "--use-vulkan=swiftshader",
    "--use-webgpu-adapter=swiftshader", "--enable-unsafe-swiftshader"];
// How often the status is read during a run (each read is a frame).
const poll = Number(process.env.POLL_MS ?? 200);
if (!(Number.isFinite(poll) && poll >= 20 && poll <= 10000)) {
  console.error(`POLL_MS must be 20..10000 ms, not ${process.env.POLL_MS}`);
  process.exit(2);
}
const hz = 100; // USER_HZ: /proc's clock ticks per second on Linux.
const sleep = (ms) => new Promise((ok) => setTimeout(ok, ms));

/// CPU seconds of every thread of every Chromium process, keyed
/// "process type / thread name".
function cpu() {
  const out = new Map();
  for (const pid of fs.readdirSync("/proc").filter((p) => /^\d+$/.test(p))) {
    let cmd;
    try {
      cmd = fs.readFileSync(`/proc/${pid}/cmdline`, "utf8");
    } catch {
      continue;
    }
    // Chromium's children rewrite their command line into one string.
    if (!/chrom/.test(path.basename(cmd.split(/[\0 ]/)[0] ?? ""))) continue;
    const type = cmd.match(/--type=([a-z-]+)/)?.[1] ?? "browser";
    const sub = cmd.match(/--utility-sub-type=([\w.]+)/)?.[1];
    let tids = [];
    try {
      tids = fs.readdirSync(`/proc/${pid}/task`);
    } catch {
      continue;
    }
    for (const tid of tids) {
      try {
        const stat = fs.readFileSync(`/proc/${pid}/task/${tid}/stat`, "utf8");
        const name = fs.readFileSync(`/proc/${pid}/task/${tid}/comm`, "utf8").trim().replace(/\d+$/, "N");
        const f = stat.slice(stat.lastIndexOf(")") + 2).split(" ");
        const s = (Number(f[11]) + Number(f[12])) / hz;
        const key = `${sub ? `${type} (${sub})` : type} / ${name}`;
        out.set(key, (out.get(key) ?? 0) + s);
      } catch {
        // The thread ended.
      }
    }
  }
  return out;
}

/// The machine's CPU seconds by kind (/proc/stat's first line): busy,
/// idle and stolen (time the host gave to others while we wanted it).
function machine() {
  const f = fs.readFileSync("/proc/stat", "utf8").split("\n")[0].trim().split(/\s+/).slice(1).map(Number);
  const [user, nice, system, idle, iowait, irq, softirq, steal] = f;
  return { busy: (user + nice + system + irq + softirq) / hz, idle: (idle + iowait) / hz, steal: steal / hz };
}

const { server, base } = await serveBundle(bundle);
const browser = await chromium.launch({ executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium", headless: true,
  args: ["--no-sandbox", "--disable-quic", "--no-first-run", "--disable-background-networking", ...flags] });
const state = { mode: "Explore", settings: { robot: "rpc3" }, atlas: { open: true } };
for (let r = 0; r < rounds; r++) {
  for (const cores of [0, 1]) {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    if (cores) {
      const cdp = await page.context().newCDPSession(page);
      await cdp.send("Emulation.setHardwareConcurrencyOverride", { hardwareConcurrency: cores });
    }
    await page.goto(`${base}/?pool${r}${cores}#s=${encodeURIComponent(JSON.stringify(state))}`);
    await page.waitForFunction(() => window.manipulab_query?.()?.widgets?.["atlas run"], null, { timeout: 120000 });
    await sleep(1000);
    const w = (await page.evaluate(() => window.manipulab_query())).widgets["atlas run"];
    // The page left alone for a second first: what it costs when idle.
    const idle0 = cpu();
    const f0 = (await page.evaluate(() => window.manipulab_query())).frames;
    await sleep(1000);
    const idle = [...cpu()].reduce((a, [k, v]) => a + v - (idle0.get(k) ?? 0), 0);
    if (process.env.WARM) {
      // Once before, so that the workers have started and compiled.
      await page.mouse.click((w[0] + w[2]) / 2, (w[1] + w[3]) / 2);
      await page.waitForFunction(() => window.manipulab_query().atlas.status === "finished", null, { timeout: 300000 });
      await sleep(1000);
    }
    const q0 = await page.evaluate(() => window.manipulab_query());
    const idleFrames = q0.frames - f0;
    const before = cpu();
    const m0 = machine();
    // The workers' threads' states, sampled (R running or runnable, S
    // sleeping, D waiting on the disk), with where a sleeping one waits.
    const states = new Map();
    const sampler = process.env.STATES && setInterval(() => {
      for (const pid of fs.readdirSync("/proc").filter((p) => /^\d+$/.test(p))) {
        let tids;
        try { tids = fs.readdirSync(`/proc/${pid}/task`); } catch { continue; }
        for (const tid of tids) {
          try {
            if (!fs.readFileSync(`/proc/${pid}/task/${tid}/comm`, "utf8").startsWith("DedicatedWorker")) continue;
            const st = fs.readFileSync(`/proc/${pid}/task/${tid}/stat`, "utf8");
            const state = st.slice(st.lastIndexOf(")") + 2, st.lastIndexOf(")") + 3);
            let wchan = "";
            try { wchan = fs.readFileSync(`/proc/${pid}/task/${tid}/wchan`, "utf8"); } catch {}
            const k = `${tid} ${state} ${state === "R" ? "" : wchan}`;
            states.set(k, (states.get(k) ?? 0) + 1);
          } catch {}
        }
      }
    }, 5);
    const t0 = Date.now();
    await page.mouse.click((w[0] + w[2]) / 2, (w[1] + w[3]) / 2);
    let q;
    // A warm run's page says "finished" (the first run) until the frame
    // after the click has started the second.
    let started = !process.env.WARM;
    for (;;) {
      q = await page.evaluate(() => window.manipulab_query());
      started ||= q.atlas.status !== "finished";
      if (started && (q.atlas.status === "finished" || q.atlas.status.startsWith("failed"))) break;
      if (Date.now() - t0 > 300000) throw new Error(`no end after 300 s: ${q.atlas.status}`);
      // Each query asks the app for a frame.
      await sleep(started ? poll : 20);
    }
    const wall = (Date.now() - t0) / 1000;
    const after = cpu();
    const m1 = machine();
    if (sampler) {
      clearInterval(sampler);
      console.log("  worker thread states (samples):", [...states].sort((a, b) => b[1] - a[1]).slice(0, 12).map(([k, n]) => `${k}: ${n}`).join(", "));
    }
    const rows = [...after].map(([k, v]) => [k, v - (before.get(k) ?? 0)]).filter(([, d]) => d >= 0.02).sort((a, b) => b[1] - a[1]);
    const total = rows.reduce((s, [, d]) => s + d, 0);
    const frames = q.frames - q0.frames;
    console.log(`${mode}, ${q.atlas.workers} worker(s): atlas ${q.atlas.wall_ms.toFixed(0)} ms (${wall.toFixed(2)} s to the test), ${frames} frames, CPU ${total.toFixed(2)} s over the run, ${(total / wall).toFixed(2)} cores (idle page: ${idle.toFixed(2)} cores, ${idleFrames} frames in 1 s)`);
    console.log(`  machine: busy ${(m1.busy - m0.busy).toFixed(2)} s, idle ${(m1.idle - m0.idle).toFixed(2)} s, stolen by the host ${(m1.steal - m0.steal).toFixed(2)} s`);
    for (const [k, d] of rows) console.log(`  ${d.toFixed(2).padStart(6)} s  ${k}`);
    await page.close();
  }
}
await browser.close();
server.close();
