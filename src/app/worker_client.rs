//! The app's one client of the worker ([`crate::worker`]): the plans and
//! the design atlas start their tasks through it and get a [`TaskHandle`]
//! each. Requests go to, and events come from, a [`WorkerBackend`]: the
//! worker on a named thread natively, a Web Worker in the browser
//! (installed by the web crate), or the worker's steps inside the frame as
//! the fallback. The client holds a pool of backends, each running one
//! task at a time: a task that replaces another (a new plan) runs where the
//! old one ran, a new one on a free backend, else on a new one, so a plan
//! and an atlas run side by side.

use web_time::Duration;

use crate::worker::{Event, Request, Task, WorkerCore};

/// Where requests go and events come from.
pub trait WorkerBackend {
    /// Send a request.
    fn send(&mut self, request: Request);
    /// Events that have arrived since the last poll, in order.
    fn poll(&mut self) -> Vec<Event>;
    /// What runs the solver, for the status line.
    fn name(&self) -> &'static str;
    /// Whether its steps run inside the app's frames (so that the app
    /// must keep drawing frames for them to go on), rather than on their
    /// own and calling for a frame when there is news.
    fn in_frame(&self) -> bool {
        false
    }
}

/// The fallback: the worker's steps inside the frame, a few milliseconds
/// per frame.
pub struct InlineBackend {
    core: WorkerCore,
    queued: Vec<Event>,
    budget: Duration,
}

impl InlineBackend {
    /// A backend that works for `budget` per poll.
    pub fn new(budget: Duration) -> Self {
        Self {
            core: WorkerCore::new(),
            queued: Vec::new(),
            budget,
        }
    }
}

impl WorkerBackend for InlineBackend {
    fn send(&mut self, request: Request) {
        let ev = self.core.handle(request);
        self.queued.extend(ev);
    }
    fn poll(&mut self) -> Vec<Event> {
        let mut out = std::mem::take(&mut self.queued);
        out.extend(self.core.pump(self.budget));
        out
    }
    fn name(&self) -> &'static str {
        "in-frame steps"
    }
    fn in_frame(&self) -> bool {
        true
    }
}

#[cfg(not(target_arch = "wasm32"))]
struct ThreadBackend(crate::worker::ThreadWorker);

#[cfg(not(target_arch = "wasm32"))]
impl WorkerBackend for ThreadBackend {
    fn send(&mut self, request: Request) {
        self.0.send(request);
    }
    fn poll(&mut self) -> Vec<Event> {
        self.0.poll()
    }
    fn name(&self) -> &'static str {
        "worker thread"
    }
}

/// A task started through the [`WorkerClient`]: its id and the backend
/// that runs it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TaskHandle {
    backend: usize,
    id: u64,
}

impl TaskHandle {
    /// The task's id (its events carry it).
    pub fn id(self) -> u64 {
        self.id
    }
}

/// The client as its users hold it: the plans and the atlas share the
/// app's one.
pub type SharedClient = std::rc::Rc<std::cell::RefCell<WorkerClient>>;

/// Makes a backend (the web crate's: a Web Worker).
type Factory = Box<dyn FnMut(&egui::Context) -> Box<dyn WorkerBackend>>;

/// One backend of the pool: the task it runs and the events polled from it.
struct Slot {
    backend: Box<dyn WorkerBackend>,
    task: Option<u64>,
    inbox: Vec<Event>,
}

/// The app's one client of the worker: one id counter, a pool of
/// backends made by one factory, and the events of each backend kept for
/// the task that reads them.
#[derive(Default)]
pub struct WorkerClient {
    factory: Option<Factory>,
    slots: Vec<Slot>,
    last_id: u64,
    parallelism: usize,
}

impl WorkerClient {
    /// A client with no backend yet (the first task makes one).
    pub fn new() -> Self {
        Self::default()
    }

    /// Make the backends with `factory` from now on (the browser's Web
    /// Workers); natively a thread each ([`default_backend`]).
    pub fn set_factory(
        &mut self,
        factory: impl FnMut(&egui::Context) -> Box<dyn WorkerBackend> + 'static,
    ) {
        self.factory = Some(Box::new(factory));
    }

    /// How many backends one divisible job (an atlas) should be shared
    /// among: 1 unless set (a native worker thread spreads its work over
    /// the cores itself; the browser's Web Workers each run on one).
    pub fn parallelism(&self) -> usize {
        self.parallelism.max(1)
    }

    /// Share divisible jobs among `n` backends from now on (the web
    /// crate: the browser's core count, bounded).
    pub fn set_parallelism(&mut self, n: usize) {
        self.parallelism = n.max(1);
    }

    /// Start the task `make` builds from its id: where `replacing` runs
    /// (it is stopped: a backend runs one task), else on a free backend,
    /// else on a new one.
    pub fn start(
        &mut self,
        ctx: &egui::Context,
        replacing: Option<TaskHandle>,
        make: impl FnOnce(u64) -> Task,
    ) -> TaskHandle {
        self.last_id += 1;
        let id = self.last_id;
        let k = match replacing.filter(|h| self.runs(*h)) {
            Some(h) => h.backend,
            None => match self.slots.iter().position(|s| s.task.is_none()) {
                Some(k) => k,
                None => {
                    let backend = match self.factory.as_mut() {
                        Some(f) => f(ctx),
                        None => default_backend(ctx),
                    };
                    self.slots.push(Slot {
                        backend,
                        task: None,
                        inbox: Vec::new(),
                    });
                    self.slots.len() - 1
                }
            },
        };
        let slot = &mut self.slots[k];
        slot.task = Some(id);
        slot.backend.send(Request::Start(Box::new(make(id))));
        TaskHandle { backend: k, id }
    }

    /// What runs the task of `h` now, for the status line (a Web Worker
    /// that failed falls back to in-frame steps).
    pub fn backend_name(&self, h: TaskHandle) -> Option<&'static str> {
        self.slots.get(h.backend).map(|s| s.backend.name())
    }

    /// Whether the task of `h` runs inside the app's frames
    /// ([`WorkerBackend::in_frame`]).
    pub fn in_frame(&self, h: TaskHandle) -> bool {
        self.slots
            .get(h.backend)
            .is_some_and(|s| s.backend.in_frame())
    }

    /// Whether the backend of `h` still runs it.
    fn runs(&self, h: TaskHandle) -> bool {
        self.slots
            .get(h.backend)
            .is_some_and(|s| s.task == Some(h.id))
    }

    /// Send `request` (pause, resume, stop, a fault) to the task of `h`, if
    /// its backend still runs it.
    pub fn send(&mut self, h: TaskHandle, request: Request) {
        if self.runs(h)
            && let Some(s) = self.slots.get_mut(h.backend)
        {
            s.backend.send(request);
        }
    }

    /// The events that arrived from the backend of `h` for its task and
    /// the tasks that backend ran before it, in order (the caller tells
    /// them apart by id); those of a later task on the same backend wait
    /// for that task's handle. A backend is free again once its task is
    /// done or stopped.
    pub fn events(&mut self, h: TaskHandle) -> Vec<Event> {
        let Some(s) = self.slots.get_mut(h.backend) else {
            return Vec::new();
        };
        let polled = s.backend.poll();
        for e in &polled {
            if let Event::Done { id } | Event::Stopped { id } = e
                && s.task == Some(*id)
            {
                s.task = None;
            }
        }
        s.inbox.extend(polled);
        let (mine, later): (Vec<Event>, Vec<Event>) = std::mem::take(&mut s.inbox)
            .into_iter()
            .partition(|e| e.id() <= h.id);
        s.inbox = later;
        mine
    }
}

/// The platform's backend: a named thread natively (in-frame steps if the
/// thread cannot start); in-frame steps in the browser unless the web crate
/// installs its Web Worker.
pub fn default_backend(ctx: &egui::Context) -> Box<dyn WorkerBackend> {
    #[cfg(not(target_arch = "wasm32"))]
    {
        let ctx = ctx.clone();
        match crate::worker::spawn(move || ctx.request_repaint()) {
            Ok(w) => Box::new(ThreadBackend(w)),
            Err(e) => {
                log::warn!("worker thread failed to start ({e}); working in-frame");
                Box::new(InlineBackend::new(Duration::from_millis(6)))
            }
        }
    }
    #[cfg(target_arch = "wasm32")]
    {
        let _ = ctx;
        Box::new(InlineBackend::new(Duration::from_millis(6)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::model::Settings;
    use crate::app::plan::{Planning, Status, status_text};

    /// Planning on a client whose backends step inside the poll for
    /// `ms` milliseconds.
    fn inline(ms: u64) -> Planning {
        let p = Planning::new();
        p.client()
            .borrow_mut()
            .set_factory(move |_| Box::new(InlineBackend::new(Duration::from_millis(ms))));
        p
    }
    use crate::planning::{PlanSpec, Solvers};

    #[test]
    fn inline_backend_plans_and_ignores_old_jobs() {
        let ctx = egui::Context::default();
        let mut p = inline(50);
        let mut spec = PlanSpec {
            stages: 6,
            levels: 9,
            solvers: Solvers::Both,
            ..PlanSpec::default()
        };
        spec.ga.generations = 10;
        let s = Settings::default();
        p.start(&ctx, &spec, &s).unwrap();
        for _ in 0..1000 {
            p.poll();
            if p.run.status == Status::Done {
                break;
            }
        }
        assert_eq!(p.run.status, Status::Done);
        assert_eq!(p.run.plans.len(), 2);
        assert!(!p.run.ga.points.is_empty() && !p.run.dp.points.is_empty());
        assert!(
            p.run
                .grids
                .first()
                .is_some_and(|g| g.values.len() == 9 && g.times.len() == 7)
        );
        assert!(status_text(&p).starts_with("status: done"));
        // Bad settings start nothing.
        spec.stages = 0;
        assert!(p.start(&ctx, &spec, &s).unwrap_err().contains("stages"));
        assert_eq!(p.run.status, Status::Done);
    }

    /// Issue #13: a solver step that panics shows in the panel as the
    /// run's error; the next run plans normally.
    #[test]
    fn a_panicking_solver_is_reported_and_the_next_run_plans() {
        let ctx = egui::Context::default();
        let mut p = inline(1);
        let mut spec = PlanSpec {
            stages: 6,
            levels: 9,
            solvers: Solvers::Ga,
            ..PlanSpec::default()
        };
        spec.ga.generations = 500;
        spec.ga.stall = 500;
        let s = Settings::default();
        p.start(&ctx, &spec, &s).unwrap();
        p.poll();
        p.inject_fault(0);
        for _ in 0..1000 {
            p.poll();
            if p.run.status == Status::Done {
                break;
            }
        }
        assert_eq!(p.run.status, Status::Done);
        assert!(p.run.plans.is_empty());
        assert_eq!(p.run.errors.len(), 1, "{:?}", p.run.errors);
        assert!(p.run.errors[0].contains("panicked"), "{}", p.run.errors[0]);
        spec.ga.generations = 10;
        p.start(&ctx, &spec, &s).unwrap();
        for _ in 0..1000 {
            p.poll();
            if p.run.status == Status::Done {
                break;
            }
        }
        assert!(p.run.errors.is_empty(), "{:?}", p.run.errors);
        assert_eq!(p.run.plans.len(), 1);
    }

    /// A small atlas task (the client does not care what a task is).
    fn atlas_task(id: u64) -> Task {
        let mut setup = crate::app::atlas::AtlasSetup::default();
        setup.vary[0].count = 2;
        setup.vary[1].count = 2;
        setup.grid = vec![2, 2, 2];
        crate::worker::AtlasTask::new(id, setup.job(&Settings::default())).into()
    }

    /// Events of `h` until its task is done (bounded).
    fn drain(c: &mut WorkerClient, h: TaskHandle) -> Vec<Event> {
        let mut all = Vec::new();
        for _ in 0..1000 {
            let e = c.events(h);
            let done = e
                .iter()
                .any(|e| matches!(e, Event::Done { id } | Event::Stopped { id } if *id == h.id()));
            all.extend(e);
            if done {
                break;
            }
        }
        all
    }

    /// The pool: two tasks at once run on two backends; a task that
    /// replaces a running one runs where it ran; a new task takes a free
    /// backend before making one; each handle gets its own task's events,
    /// none of another's.
    #[test]
    fn the_client_keeps_one_task_per_backend_and_routes_events_by_task() {
        let ctx = egui::Context::default();
        let made = std::rc::Rc::new(std::cell::Cell::new(0));
        let mut c = WorkerClient::new();
        let counter = made.clone();
        c.set_factory(move |_| {
            counter.set(counter.get() + 1);
            Box::new(InlineBackend::new(Duration::from_millis(20)))
        });
        let a = c.start(&ctx, None, atlas_task);
        let b = c.start(&ctx, None, atlas_task);
        assert_eq!(made.get(), 2, "two tasks at once take two backends");
        assert_ne!((a.backend, a.id()), (b.backend, b.id()));
        let a2 = c.start(&ctx, Some(a), atlas_task);
        assert_eq!(
            (a2.backend, made.get()),
            (a.backend, 2),
            "a replacement runs where its task ran"
        );
        let events_b = drain(&mut c, b);
        assert!(events_b.iter().all(|e| e.id() <= b.id()), "{events_b:?}");
        assert!(
            events_b
                .iter()
                .any(|e| matches!(e, Event::AtlasFinished { .. }))
        );
        let events_a2 = drain(&mut c, a2);
        assert!(
            events_a2
                .iter()
                .any(|e| matches!(e, Event::AtlasFinished { id, .. } if *id == a2.id()))
        );
        // Both backends are free again: a new task takes one, makes none.
        let d = c.start(&ctx, None, atlas_task);
        assert_eq!(made.get(), 2);
        assert!(d.backend == a.backend || d.backend == b.backend);
        assert_eq!(c.backend_name(d), Some("in-frame steps"));
        // A request for a task that no longer runs goes nowhere.
        c.send(b, Request::Stop);
        let events_d = drain(&mut c, d);
        assert!(!events_d.iter().any(|e| matches!(e, Event::Stopped { .. })));
    }
}
