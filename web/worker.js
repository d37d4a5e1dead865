// The Web Worker for long computations (today: the planner's step-wise
// solvers): the same wasm module as the page, running
// manipulab::worker::WorkerCore off the UI thread. Messages are JSON
// strings of the worker protocol: requests in, arrays of events out.
// Copied into target/web-bundle by scripts/web-build.
import init, { TaskWorker } from "./manipulab_web.js";

let worker = null;
const pending = [];
let scheduled = false;

function post(events) {
  if (events !== "[]") self.postMessage(events);
}

// A panic in the module traps (wasm has no unwinding) and leaves it
// unusable: say so to the page, which reports the task as failed and
// starts a fresh worker, and end this one.
function guarded(f) {
  try {
    post(f());
  } catch (e) {
    worker = null;
    self.postMessage(JSON.stringify({ worker_panic: String((e && e.message) || e) }));
    self.close();
  }
}

// Steps for up to 20 ms, then yields so that Stop and Pause get through.
function pump() {
  scheduled = false;
  if (!worker) return;
  guarded(() => worker.pump(20));
  schedule();
}

function schedule() {
  if (worker && !scheduled && worker.busy()) {
    scheduled = true;
    setTimeout(pump, 0);
  }
}

function handle(message) {
  if (!worker) return;
  guarded(() => worker.handle(message));
  schedule();
}

// Messages that arrive while the module loads wait here.
self.onmessage = (e) => (worker ? handle(e.data) : pending.push(e.data));

init()
  .then(() => {
    worker = new TaskWorker();
    for (const m of pending.splice(0)) handle(m);
  })
  .catch((e) => {
    self.postMessage(JSON.stringify({ worker_error: String(e) }));
  });
