//! The planner worker's protocol and its driver, shared by the desktop
//! app's thread, the browser's Web Worker and the tests.
//!
//! The UI sends [`Request`]s and receives [`Event`]s; both are plain serde
//! values, so they cross a channel natively and `postMessage` (as JSON) in
//! the browser. [`WorkerCore`] is the state machine behind either: it owns
//! the problem and the step-wise [`Planner`]s and does one bounded piece of
//! work per [`step`](WorkerCore::step), so a Stop or Pause takes effect
//! within one solver step. [`spawn`] runs it on a named thread.

use std::collections::VecDeque;
use std::sync::Arc;

use serde::{Deserialize, Serialize};
use web_time::{Duration, Instant};

use super::problem::Trajectory;
use super::solver::{Method, Plan, Planner, Problem, Progress};
use super::spec::PlanSpec;
use crate::limits::Limit;
use crate::robots::pu3rpr::Pu3rpr;

/// A plan to make: the setup, the robot and its joint speed limits.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Job {
    /// Chosen by the caller; every event of the run carries it, so events
    /// of an earlier run are told apart.
    pub id: u64,
    /// What to plan and how.
    pub spec: PlanSpec,
    /// The PU-3RPR.
    pub robot: Pu3rpr,
    /// Its limits `(l̇_1, l̇_2, l̇_3, ḋ)`, m/s.
    pub limits: Vec<Limit>,
}

/// From the UI to the worker.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Request {
    /// Start a run (a running one is stopped first).
    Start(Box<Job>),
    /// Hold between steps.
    Pause,
    /// Go on after a pause.
    Resume,
    /// End the run; no further step is taken.
    Stop,
}

/// The meshgrid as the app draws it (paper Fig. 6a): `m` over stage and the
/// levels of the first free coordinate (the others at their start level).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GridView {
    /// The coordinate on the vertical axis (0 = z, 1 = α, 2 = β).
    pub coord: usize,
    /// Node times, s.
    pub times: Vec<f64>,
    /// Level values of `coord`.
    pub values: Vec<f64>,
    /// `m[k][i]` at stage k and level i; `None` out of reach.
    pub m: Vec<Vec<Option<f64>>>,
}

/// From the worker to the UI.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Event {
    /// The problem is built and the solvers are about to run.
    Started {
        /// The job.
        id: u64,
        /// Solvers, in order.
        methods: Vec<Method>,
        /// Genome length.
        genes: usize,
        /// Alleles per gene.
        alleles: usize,
        /// The meshgrid, for formulation R's mesh variant.
        grid: Option<GridView>,
    },
    /// One solver step.
    Progress {
        /// The job.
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
        /// The job.
        id: u64,
        /// The plan.
        plan: Box<Plan>,
    },
    /// A solver, or building the problem, failed.
    Failed {
        /// The job.
        id: u64,
        /// Which solver (`None`: building the problem).
        method: Option<Method>,
        /// Why, in words.
        error: String,
    },
    /// Holding after a Pause.
    Paused {
        /// The job.
        id: u64,
    },
    /// Going on after a Resume.
    Resumed {
        /// The job.
        id: u64,
    },
    /// Stopped on request.
    Stopped {
        /// The job.
        id: u64,
    },
    /// Every solver of the job has finished or failed.
    Done {
        /// The job.
        id: u64,
    },
}

impl Event {
    /// The job the event belongs to.
    pub fn id(&self) -> u64 {
        match self {
            Self::Started { id, .. }
            | Self::Progress { id, .. }
            | Self::Finished { id, .. }
            | Self::Failed { id, .. }
            | Self::Paused { id }
            | Self::Resumed { id }
            | Self::Stopped { id }
            | Self::Done { id } => *id,
        }
    }
}

struct Running {
    id: u64,
    problem: Arc<Problem>,
    spec: PlanSpec,
    queue: VecDeque<Method>,
    planner: Option<Planner>,
    best: f64,
}

/// The worker's state machine: no threads, no clocks of its own beyond
/// the planners' wall time.
#[derive(Default)]
pub struct WorkerCore {
    run: Option<Running>,
    paused: bool,
}

impl WorkerCore {
    /// A worker with nothing to do.
    pub fn new() -> Self {
        Self::default()
    }

    /// Whether a step would do work (a run is active and not paused).
    pub fn busy(&self) -> bool {
        self.run.is_some() && !self.paused
    }

    /// Whether a run is active (paused or not).
    pub fn active(&self) -> bool {
        self.run.is_some()
    }

    /// Act on a request. Start builds the problem here (the meshgrid costs
    /// `(N + 1)·S^k` index evaluations).
    pub fn handle(&mut self, request: Request) -> Vec<Event> {
        match request {
            Request::Start(job) => {
                let mut out = self.stop();
                out.extend(self.start(*job));
                out
            }
            Request::Pause => match &self.run {
                Some(r) if !self.paused => {
                    self.paused = true;
                    vec![Event::Paused { id: r.id }]
                }
                _ => Vec::new(),
            },
            Request::Resume => match &self.run {
                Some(r) if self.paused => {
                    self.paused = false;
                    vec![Event::Resumed { id: r.id }]
                }
                _ => Vec::new(),
            },
            Request::Stop => self.stop(),
        }
    }

    fn stop(&mut self) -> Vec<Event> {
        self.paused = false;
        match self.run.take() {
            Some(r) => vec![Event::Stopped { id: r.id }],
            None => Vec::new(),
        }
    }

    fn start(&mut self, job: Job) -> Vec<Event> {
        let id = job.id;
        let problem = match job.spec.problem(job.robot, job.limits) {
            Ok(p) => Arc::new(p),
            Err(e) => {
                return vec![
                    Event::Failed {
                        id,
                        method: None,
                        error: e.to_string(),
                    },
                    Event::Done { id },
                ];
            }
        };
        let methods = job.spec.solvers.methods();
        let started = Event::Started {
            id,
            methods: methods.clone(),
            genes: problem.genes(),
            alleles: problem.alleles(),
            grid: grid_view(&problem),
        };
        self.paused = false;
        self.run = Some(Running {
            id,
            problem,
            spec: job.spec,
            queue: methods.into(),
            planner: None,
            best: f64::INFINITY,
        });
        vec![started]
    }

    /// One solver step (or the start of the next solver), and its events.
    /// Nothing while paused or idle.
    pub fn step(&mut self) -> Vec<Event> {
        if !self.busy() {
            return Vec::new();
        }
        let Some(run) = self.run.as_mut() else {
            return Vec::new();
        };
        let id = run.id;
        let mut out = Vec::new();
        if run.planner.is_none() {
            let Some(method) = run.queue.pop_front() else {
                self.run = None;
                return vec![Event::Done { id }];
            };
            match Planner::new(Arc::clone(&run.problem), method, &run.spec.ga) {
                Ok(p) => {
                    run.planner = Some(p);
                    run.best = f64::INFINITY;
                }
                Err(e) => {
                    out.push(Event::Failed {
                        id,
                        method: Some(method),
                        error: e.to_string(),
                    });
                    return out;
                }
            }
        }
        let Some(planner) = run.planner.as_mut() else {
            return out;
        };
        let method = planner.method();
        if let Some(progress) = planner.step() {
            let best_path = if progress.best < run.best && method != Method::Dp {
                run.best = progress.best;
                run.problem.trajectory(&progress.best_genome).map(Box::new)
            } else {
                None
            };
            out.push(Event::Progress {
                id,
                method,
                progress,
                best_path,
            });
        }
        if planner.is_done() {
            out.push(match planner.result() {
                Ok(plan) => Event::Finished {
                    id,
                    plan: Box::new(plan),
                },
                Err(e) => Event::Failed {
                    id,
                    method: Some(method),
                    error: e.to_string(),
                },
            });
            run.planner = None;
            if run.queue.is_empty() {
                self.run = None;
                out.push(Event::Done { id });
            }
        }
        out
    }

    /// Steps until `budget` has passed or the run ends or pauses.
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

/// Fig. 6a's meshgrid for the first free coordinate, the others at their
/// start level.
fn grid_view(problem: &Problem) -> Option<GridView> {
    let Problem::Mesh(g) = problem else {
        return None;
    };
    let mesh = &g.mesh;
    let levels = mesh.levels;
    // The start state with its first-coordinate digit cleared.
    let base = g.start - g.start % levels;
    Some(GridView {
        coord: mesh.free[0].0,
        times: (0..=mesh.scenario.stages)
            .map(|k| mesh.scenario.time(k))
            .collect(),
        values: (0..levels).map(|i| mesh.value(0, i)).collect(),
        m: g.nodes
            .iter()
            .map(|stage| (0..levels).map(|i| stage[base + i].map(|n| n.m)).collect())
            .collect(),
    })
}

/// The worker on a named thread: requests in, events out.
#[cfg(not(target_arch = "wasm32"))]
pub struct ThreadWorker {
    requests: std::sync::mpsc::Sender<Request>,
    events: std::sync::mpsc::Receiver<Event>,
    stop: Arc<std::sync::atomic::AtomicBool>,
    thread: Option<std::thread::JoinHandle<()>>,
}

/// Start the worker thread. `notify` is called after every batch of events
/// (the app passes `request_repaint`).
///
/// # Errors
/// The thread could not be spawned.
#[cfg(not(target_arch = "wasm32"))]
pub fn spawn(notify: impl Fn() + Send + 'static) -> std::io::Result<ThreadWorker> {
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::sync::mpsc;
    let (req_tx, req_rx) = mpsc::channel::<Request>();
    let (ev_tx, ev_rx) = mpsc::channel::<Event>();
    let stop = Arc::new(AtomicBool::new(false));
    let flag = Arc::clone(&stop);
    let thread = std::thread::Builder::new()
        .name("manipulab-planner".into())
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
mod tests {
    use super::*;
    use crate::planning::spec::Solvers;

    fn job(id: u64, spec: PlanSpec) -> Request {
        let robot = Pu3rpr::default();
        let limits = robot.default_limits();
        Request::Start(Box::new(Job {
            id,
            spec,
            robot,
            limits,
        }))
    }

    fn small() -> PlanSpec {
        let mut s = PlanSpec {
            stages: 8,
            levels: 11,
            solvers: Solvers::Both,
            ..PlanSpec::default()
        };
        s.ga.population = 20;
        s.ga.generations = 15;
        s
    }

    fn drain(core: &mut WorkerCore) -> Vec<Event> {
        let mut out = Vec::new();
        for _ in 0..10_000 {
            if !core.busy() {
                break;
            }
            out.extend(core.step());
        }
        out
    }

    #[test]
    fn messages_round_trip_through_json() {
        let mut core = WorkerCore::new();
        let mut events = core.handle(job(3, small()));
        events.extend(drain(&mut core));
        assert!(
            events
                .iter()
                .any(|e| matches!(e, Event::Started { grid: Some(_), .. }))
        );
        // GA's first generations may hold an infeasible best (+∞): it
        // must survive JSON (as null) too.
        for e in &events {
            let text = serde_json::to_string(e).unwrap();
            let back: Event = serde_json::from_str(&text).unwrap();
            assert_eq!(&back, e, "{text}");
        }
        for r in [
            job(1, small()),
            Request::Pause,
            Request::Resume,
            Request::Stop,
        ] {
            let text = serde_json::to_string(&r).unwrap();
            assert_eq!(serde_json::from_str::<Request>(&text).unwrap(), r);
        }
    }

    #[test]
    fn a_run_reports_dp_then_ga_and_ends() {
        let mut core = WorkerCore::new();
        let mut events = core.handle(job(1, small()));
        events.extend(drain(&mut core));
        let plans: Vec<&Plan> = events
            .iter()
            .filter_map(|e| match e {
                Event::Finished { plan, .. } => Some(plan.as_ref()),
                _ => None,
            })
            .collect();
        assert_eq!(plans.len(), 2);
        assert_eq!((plans[0].method, plans[1].method), (Method::Dp, Method::Ga));
        // DP is exact: GA-DP cannot beat it on the same grid.
        assert!(plans[1].cost >= plans[0].cost - 1e-12);
        assert!(matches!(events.last(), Some(Event::Done { id: 1 })));
        assert!(!core.active());
        // The same setup outside the worker gives the same plan.
        let spec = small();
        let robot = Pu3rpr::default();
        let problem = Arc::new(spec.problem(robot.clone(), robot.default_limits()).unwrap());
        let never = std::sync::atomic::AtomicBool::new(false);
        let direct = Planner::new(problem, Method::Ga, &spec.ga)
            .unwrap()
            .run(&never, |_| {})
            .unwrap();
        assert_eq!(direct.genome, plans[1].genome);
        assert_eq!(direct.cost, plans[1].cost);
        // GA progress carries the improving best path.
        assert!(events.iter().any(|e| matches!(
            e,
            Event::Progress {
                method: Method::Ga,
                best_path: Some(_),
                ..
            }
        )));
    }

    #[test]
    fn stop_pause_and_restart() {
        let mut core = WorkerCore::new();
        core.handle(job(1, small()));
        core.step();
        assert_eq!(core.handle(Request::Pause), vec![Event::Paused { id: 1 }]);
        assert!(core.step().is_empty(), "a paused worker does no work");
        assert_eq!(core.handle(Request::Resume), vec![Event::Resumed { id: 1 }]);
        assert!(!core.step().is_empty());
        assert_eq!(core.handle(Request::Stop), vec![Event::Stopped { id: 1 }]);
        assert!(core.step().is_empty() && !core.active());
        // A new start while running stops the old job first.
        core.handle(job(2, small()));
        let ev = core.handle(job(3, small()));
        assert!(matches!(ev[0], Event::Stopped { id: 2 }));
        assert!(matches!(ev[1], Event::Started { id: 3, .. }));
        let rest = drain(&mut core);
        assert!(rest.iter().all(|e| e.id() == 3));
        assert!(matches!(rest.last(), Some(Event::Done { id: 3 })));
    }

    #[test]
    fn an_infinite_cost_survives_json_as_null() {
        let p = Progress {
            step: 1,
            steps: 2,
            best: f64::INFINITY,
            mean: f64::INFINITY,
            worst: f64::INFINITY,
            best_genome: vec![3, 4],
            evaluations: 5,
            elapsed_ms: 0.5,
        };
        let text = serde_json::to_string(&p).unwrap();
        assert!(text.contains(r#""best":null"#), "{text}");
        assert_eq!(serde_json::from_str::<Progress>(&text).unwrap(), p);
    }

    #[test]
    fn bad_settings_fail_without_running() {
        let mut core = WorkerCore::new();
        let ev = core.handle(job(
            5,
            PlanSpec {
                stages: 0,
                ..PlanSpec::default()
            },
        ));
        assert!(
            matches!(&ev[0], Event::Failed { method: None, error, .. } if error.contains("stages"))
        );
        assert!(!core.active());
    }

    #[test]
    fn thread_worker_runs_and_stops_within_a_step() {
        let w = spawn(|| {}).unwrap();
        // DP over α and β on 41 levels: every stage is 41⁴ ≈ 2.8 M
        // transitions, a step slow enough that no events queue up unseen.
        let spec = PlanSpec {
            free: [false, true, true],
            solvers: Solvers::Dp,
            ..PlanSpec::default()
        };
        w.send(job(9, spec));
        let timeout = Duration::from_secs(60);
        loop {
            match w.wait(timeout) {
                Some(Event::Progress { .. }) => break,
                Some(_) => {}
                None => panic!("no progress from the worker thread"),
            }
        }
        w.send(Request::Stop);
        // The step under way when the flag went up may still report; no
        // other step may.
        let mut after = 0;
        loop {
            match w.wait(timeout) {
                Some(Event::Stopped { id: 9 }) => break,
                Some(Event::Progress { progress, .. }) => {
                    after += 1;
                    assert!(progress.step < 20, "DP ran to its end");
                }
                Some(e) => panic!("unexpected {e:?}"),
                None => panic!("the worker did not stop"),
            }
        }
        assert!(after <= 1, "{after} steps after Stop");
        assert!(w.poll().is_empty());
        // Restart on the same thread.
        w.send(job(10, small()));
        loop {
            match w.wait(timeout) {
                Some(Event::Done { id: 10 }) => break,
                Some(_) => {}
                None => panic!("restart did not finish"),
            }
        }
    }
}
