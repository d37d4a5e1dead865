//! The worker that carries long computations off the UI thread, shared by
//! the desktop app's thread, the browser's Web Worker, the in-frame
//! fallback and the tests.
//!
//! The UI sends [`Request`]s and receives [`Event`]s; both are plain serde
//! values, so they cross a channel natively and `postMessage` (as JSON) in
//! the browser. A [`Request::Start`] carries a [`Task`]: a trajectory plan
//! ([`Task::Plan`], a [`PlanJob`]) or a design atlas ([`Task::Atlas`], an
//! [`AtlasTask`]). [`WorkerCore`] is the
//! state machine behind every backend: it starts the task, then does one
//! bounded piece of work per [`step`](WorkerCore::step) through the
//! task's [`TaskRun`], so a Stop or Pause takes effect within one step.
//! [`spawn`] runs it on a named thread.
//!
//! Adding a computation: a [`Task`] variant
//! with its job, a [`TaskRun`] that does one bounded piece per step, and
//! the [`Event`] variants it reports; Pause, Resume, Stop and Done and
//! every backend stay as they are.
//!
//! No UI dependency: this module imports no egui, eframe or wgpu.

mod atlas;
mod plan;

use serde::{Deserialize, Serialize};
use web_time::{Duration, Instant};

pub use atlas::AtlasTask;
pub use plan::{GridView, PlanJob};

use crate::planning::{Method, Plan, Progress, Trajectory};

/// A computation to run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Task {
    /// Plan a trajectory (DP, GA-DP or brute force; paper sec. 6–8.3).
    Plan(PlanJob),
    /// A design atlas of the 3-RPC ([`crate::atlas`]).
    Atlas(AtlasTask),
}

impl Task {
    /// The id every event of the task carries.
    pub fn id(&self) -> u64 {
        match self {
            Self::Plan(job) => job.id,
            Self::Atlas(task) => task.id,
        }
    }

    /// Start: the events of the start (a failure included), and the run
    /// unless the start failed.
    fn start(self, out: &mut Vec<Event>) -> Option<Box<dyn TaskRun>> {
        match self {
            Self::Plan(job) => plan::start(job, out),
            Self::Atlas(task) => atlas::start(task, out),
        }
    }
}

impl From<PlanJob> for Task {
    fn from(job: PlanJob) -> Self {
        Self::Plan(job)
    }
}

impl From<AtlasTask> for Task {
    fn from(task: AtlasTask) -> Self {
        Self::Atlas(task)
    }
}

/// A started task, driven one bounded piece of work at a time by
/// [`WorkerCore`] (the step driver every backend shares).
pub trait TaskRun: Send {
    /// The task's id.
    fn id(&self) -> u64;

    /// One bounded piece of work; its events go to `out`. Returns whether
    /// the task has ended (the core then reports [`Event::Done`]).
    fn step(&mut self, out: &mut Vec<Event>) -> bool;
}

/// From the UI to the worker.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Request {
    /// Start a task (a running one is stopped first).
    Start(Box<Task>),
    /// Hold between steps.
    Pause,
    /// Go on after a pause.
    Resume,
    /// End the task; no further step is taken.
    Stop,
    /// For the fault-handling tests: the running task's step after
    /// `after_steps` more steps panics, as a bug in a solver would. The
    /// native worker reports it as a failure and goes on; in the browser
    /// the Web Worker's module traps, and the page restarts the worker.
    InjectFault {
        /// Steps to take before the one that panics.
        after_steps: u32,
    },
}

impl Request {
    /// Start `task`.
    pub fn start(task: impl Into<Task>) -> Self {
        Self::Start(Box::new(task.into()))
    }
}

/// From the worker to the UI. Every event carries its task's id.
///
/// `Paused`, `Resumed`, `Stopped`, `Failed` and `Done` belong to every
/// task; `Atlas…` are an atlas's, the others a plan's.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Event {
    /// A plan's problem is built and its solvers are about to run.
    Started {
        /// The task.
        id: u64,
        /// Solvers, in order.
        methods: Vec<Method>,
        /// Genome length.
        genes: usize,
        /// Alleles per gene.
        alleles: usize,
        /// Fig. 6a's meshgrid, one view per free coordinate (formulation
        /// R's meshgrid variant; empty otherwise).
        grids: Vec<GridView>,
    },
    /// One solver step.
    Progress {
        /// The task.
        id: u64,
        /// Which solver.
        method: Method,
        /// The step's numbers.
        progress: Progress,
        /// The trajectory of the best genome, when it improved in this step
        /// (and is feasible).
        best_path: Option<Box<Trajectory>>,
    },
    /// A solver finished.
    Finished {
        /// The task.
        id: u64,
        /// The plan.
        plan: Box<Plan>,
    },
    /// A solver, or building the problem, failed.
    Failed {
        /// The task.
        id: u64,
        /// Which solver (`None`: building the problem).
        method: Option<Method>,
        /// Why, in words.
        error: String,
    },
    /// Holding after a Pause.
    Paused {
        /// The task.
        id: u64,
    },
    /// Going on after a Resume.
    Resumed {
        /// The task.
        id: u64,
    },
    /// Stopped on request.
    Stopped {
        /// The task.
        id: u64,
    },
    /// An atlas's cells done in one step (with their indices), and how
    /// far it is.
    AtlasProgress {
        /// The task.
        id: u64,
        /// Cells done so far.
        done: usize,
        /// Cells in all.
        total: usize,
        /// The cells of this step, by index.
        cells: Vec<(usize, crate::atlas::Cell)>,
    },
    /// The whole atlas.
    AtlasFinished {
        /// The task.
        id: u64,
        /// Every cell and the best.
        atlas: Box<crate::atlas::Atlas>,
    },
    /// The task has ended (every solver of a plan has finished or failed).
    Done {
        /// The task.
        id: u64,
    },
}

impl Event {
    /// The task the event belongs to.
    pub fn id(&self) -> u64 {
        match self {
            Self::Started { id, .. }
            | Self::Progress { id, .. }
            | Self::Finished { id, .. }
            | Self::Failed { id, .. }
            | Self::AtlasProgress { id, .. }
            | Self::AtlasFinished { id, .. }
            | Self::Paused { id }
            | Self::Resumed { id }
            | Self::Stopped { id }
            | Self::Done { id } => *id,
        }
    }
}

/// The worker's state machine: no threads, no clocks of its own beyond
/// the tasks' (and [`pump`](Self::pump)'s budget).
#[derive(Default)]
pub struct WorkerCore {
    run: Option<Box<dyn TaskRun>>,
    paused: bool,
    fault_in: Option<u32>,
}

/// The message of a task that panicked, as the UI shows it.
fn panic_message(task: &str, payload: &(dyn std::any::Any + Send)) -> String {
    let why = payload
        .downcast_ref::<String>()
        .map(String::as_str)
        .or_else(|| payload.downcast_ref::<&str>().copied())
        .unwrap_or("no message");
    format!("internal error: the {task} panicked ({why}); the task was stopped, the app goes on")
}

impl WorkerCore {
    /// A worker with nothing to do.
    pub fn new() -> Self {
        Self::default()
    }

    /// Whether a step would do work (a task is active and not paused).
    pub fn busy(&self) -> bool {
        self.run.is_some() && !self.paused
    }

    /// Whether a task is active (paused or not).
    pub fn active(&self) -> bool {
        self.run.is_some()
    }

    /// Act on a request. Start sets the task up here (a plan builds its
    /// problem: the meshgrid costs `(N + 1)·S^k` index evaluations).
    pub fn handle(&mut self, request: Request) -> Vec<Event> {
        match request {
            Request::Start(task) => {
                let mut out = self.stop();
                let id = task.id();
                self.paused = false;
                // Setting a task up runs solver code too (a plan builds its
                // meshgrid): a panic there is the task's failure.
                let mut started = Vec::new();
                let run = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                    task.start(&mut started)
                }));
                out.append(&mut started);
                self.run = match run {
                    Ok(run) => run,
                    Err(p) => {
                        out.push(Event::Failed {
                            id,
                            method: None,
                            error: panic_message("task's start", p.as_ref()),
                        });
                        None
                    }
                };
                if self.run.is_none() {
                    out.push(Event::Done { id });
                }
                out
            }
            Request::InjectFault { after_steps } => {
                self.fault_in = Some(after_steps);
                Vec::new()
            }
            Request::Pause => match &self.run {
                Some(r) if !self.paused => {
                    self.paused = true;
                    vec![Event::Paused { id: r.id() }]
                }
                _ => Vec::new(),
            },
            Request::Resume => match &self.run {
                Some(r) if self.paused => {
                    self.paused = false;
                    vec![Event::Resumed { id: r.id() }]
                }
                _ => Vec::new(),
            },
            Request::Stop => self.stop(),
        }
    }

    fn stop(&mut self) -> Vec<Event> {
        self.paused = false;
        match self.run.take() {
            Some(r) => vec![Event::Stopped { id: r.id() }],
            None => Vec::new(),
        }
    }

    /// One step of the task, and its events. Nothing while paused or idle.
    pub fn step(&mut self) -> Vec<Event> {
        if !self.busy() {
            return Vec::new();
        }
        let Some(run) = self.run.as_mut() else {
            return Vec::new();
        };
        let mut out = Vec::new();
        let fault = match self.fault_in {
            Some(0) => {
                self.fault_in = None;
                true
            }
            Some(n) => {
                self.fault_in = Some(n - 1);
                false
            }
            None => false,
        };
        let id = run.id();
        // A panicking step (a bug in a solver) ends its task with a failure
        // the panel shows; the worker and the app go on. (In the browser a
        // panic aborts the Web Worker's module instead: the page restarts
        // the worker, see `web/`.)
        let stepped = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            assert!(!fault, "injected fault (Request::InjectFault)");
            run.step(&mut out)
        }));
        match stepped {
            Ok(false) => {}
            Ok(true) => {
                out.push(Event::Done { id });
                self.run = None;
            }
            Err(p) => {
                out.push(Event::Failed {
                    id,
                    method: None,
                    error: panic_message("solver's step", p.as_ref()),
                });
                out.push(Event::Done { id });
                self.run = None;
            }
        }
        out
    }

    /// Steps until `budget` has passed or the task ends or pauses.
    pub fn pump(&mut self, budget: Duration) -> Vec<Event> {
        let start = Instant::now();
        let mut out = Vec::new();
        while self.busy() {
            out.extend(self.step());
            if start.elapsed() >= budget {
                break;
            }
        }
        out
    }
}

/// The worker on a named thread (`manipulab-worker`): requests in, events
/// out.
#[cfg(not(target_arch = "wasm32"))]
pub struct ThreadWorker {
    requests: std::sync::mpsc::Sender<Request>,
    events: std::sync::mpsc::Receiver<Event>,
    stop: std::sync::Arc<std::sync::atomic::AtomicBool>,
    thread: Option<std::thread::JoinHandle<()>>,
}

/// Start the worker thread, named `manipulab-worker`. `notify` is called
/// after every batch of events (the app passes `request_repaint`).
///
/// # Errors
/// The thread could not be spawned.
#[cfg(not(target_arch = "wasm32"))]
pub fn spawn(notify: impl Fn() + Send + 'static) -> std::io::Result<ThreadWorker> {
    use std::sync::Arc;
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::sync::mpsc;
    let (req_tx, req_rx) = mpsc::channel::<Request>();
    let (ev_tx, ev_rx) = mpsc::channel::<Event>();
    let stop = Arc::new(AtomicBool::new(false));
    let flag = Arc::clone(&stop);
    let thread = std::thread::Builder::new()
        .name("manipulab-worker".into())
        .spawn(move || {
            let mut core = WorkerCore::new();
            let send = |events: Vec<Event>| -> bool {
                let any = !events.is_empty();
                for e in events {
                    if ev_tx.send(e).is_err() {
                        return false;
                    }
                }
                if any {
                    notify();
                }
                true
            };
            loop {
                // Block while idle; poll between steps while busy.
                let next = if core.busy() {
                    match req_rx.try_recv() {
                        Ok(r) => Some(r),
                        Err(mpsc::TryRecvError::Empty) => None,
                        Err(mpsc::TryRecvError::Disconnected) => return,
                    }
                } else {
                    match req_rx.recv() {
                        Ok(r) => Some(r),
                        Err(_) => return,
                    }
                };
                if let Some(r) = next {
                    if matches!(r, Request::Start(_)) {
                        flag.store(false, Ordering::SeqCst);
                    }
                    if !send(core.handle(r)) {
                        return;
                    }
                    continue;
                }
                // A Stop sets the flag before it is queued: honour it
                // before taking another step.
                if flag.swap(false, Ordering::SeqCst) {
                    if !send(core.handle(Request::Stop)) {
                        return;
                    }
                    continue;
                }
                if !send(core.step()) {
                    return;
                }
            }
        })?;
    Ok(ThreadWorker {
        requests: req_tx,
        events: ev_rx,
        stop,
        thread: Some(thread),
    })
}

#[cfg(not(target_arch = "wasm32"))]
impl ThreadWorker {
    /// Send a request. Stop also raises a flag the thread checks before
    /// every step.
    pub fn send(&self, request: Request) {
        if request == Request::Stop {
            self.stop.store(true, std::sync::atomic::Ordering::SeqCst);
        }
        // The thread only ends when this handle drops.
        let _ = self.requests.send(request);
    }

    /// Events that have arrived, in order.
    pub fn poll(&self) -> Vec<Event> {
        self.events.try_iter().collect()
    }

    /// Wait up to `timeout` for the next event.
    pub fn wait(&self, timeout: Duration) -> Option<Event> {
        self.events.recv_timeout(timeout).ok()
    }
}

#[cfg(not(target_arch = "wasm32"))]
impl Drop for ThreadWorker {
    fn drop(&mut self) {
        self.stop.store(true, std::sync::atomic::Ordering::SeqCst);
        // Closing the request channel ends the thread's loop.
        let (tx, _) = std::sync::mpsc::channel();
        drop(std::mem::replace(&mut self.requests, tx));
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

#[cfg(test)]
mod tests;
