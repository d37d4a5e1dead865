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

// Steps for up to 20 ms, then yields so that Stop and Pause get through.
function pump() {
  scheduled = false;
  post(worker.pump(20));
  schedule();
}

function schedule() {
  if (!scheduled && worker.busy()) {
    scheduled = true;
    setTimeout(pump, 0);
  }
}

function handle(message) {
  post(worker.handle(message));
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
