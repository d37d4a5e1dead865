//! The runtime of planning: the current run (status, progress curves,
//! finished plans, the meshgrid), the playback of the best path and the
//! proof that a Stop is honoured. The setup itself ([`PlanSpec`]) is part of
//! the app's persisted state.

use crate::limits::Limit;
use crate::planning::{Method, Plan, PlanSpec, Trajectory};
use crate::polytope::P3;
use crate::robots::pu3rpr::Pu3rpr;
use crate::worker::{Event, GridView, PlanJob, Request};

use crate::app::model::Settings;
use crate::app::worker_client::{SharedClient, TaskHandle};

/// The state of the current run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Status {
    /// Nothing started.
    #[default]
    Idle,
    /// Building the problem or stepping.
    Running,
    /// Held.
    Paused,
    /// Stopped by the user.
    Stopped,
    /// Every solver finished (some may have failed).
    Done,
}

/// Points a progress curve keeps at most: beyond, it keeps every second
/// one (and then every fourth, …), so a run of 10⁷ generations holds
/// between 2 048 and 4 096 points and the plot stays cheap.
pub const CURVE_POINTS: usize = 4096;

/// One solver's progress curve.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Curve {
    /// `[step, best, mean]` of every `stride`-th step received (the first
    /// included); non-finite costs (no feasible member yet) as NaN, which
    /// the plot leaves out. At most [`CURVE_POINTS`].
    pub points: Vec<[f64; 3]>,
    /// The latest step, when `points` skipped it.
    pub latest: Option<[f64; 3]>,
    /// Steps expected.
    pub steps: usize,
    /// Evaluations so far.
    pub evaluations: u64,
    received: usize,
    stride: usize,
}

impl Curve {
    /// Add the next step's point.
    pub fn push(&mut self, point: [f64; 3]) {
        let stride = self.stride.max(1);
        if self.received.is_multiple_of(stride) {
            self.points.push(point);
            self.latest = None;
            if self.points.len() > CURVE_POINTS {
                let mut k = 0;
                self.points.retain(|_| {
                    k += 1;
                    k % 2 == 1
                });
                self.stride = 2 * stride;
            }
        } else {
            self.latest = Some(point);
        }
        self.received += 1;
    }

    /// Steps received so far (whether kept in `points` or not).
    pub fn steps_received(&self) -> usize {
        self.received
    }

    /// The kept points and the latest one, in order.
    pub fn all_points(&self) -> impl Iterator<Item = &[f64; 3]> {
        self.points.iter().chain(&self.latest)
    }
}

/// What a run has produced so far.
#[derive(Clone, Debug, Default)]
pub struct Run {
    /// Status.
    pub status: Status,
    /// The job as sent (its robot and limits are what the plan used).
    pub job: Option<PlanJob>,
    /// GA-DP's curve.
    pub ga: Curve,
    /// DP's curve (best partial cost per stage).
    pub dp: Curve,
    /// Brute force's curve.
    pub brute: Curve,
    /// Progress events received.
    pub events: u64,
    /// Fig. 6a's meshgrid (formulation R, mesh), one view per free
    /// coordinate.
    pub grids: Vec<GridView>,
    /// The best path so far (GA-DP, live), before a plan is finished.
    pub live_path: Option<Trajectory>,
    /// Finished plans, in the order they finished.
    pub plans: Vec<Plan>,
    /// Failures, in words.
    pub errors: Vec<String>,
}

impl Run {
    /// The progress curve of a method.
    pub fn curve(&self, m: Method) -> &Curve {
        match m {
            Method::Ga => &self.ga,
            Method::Dp => &self.dp,
            Method::Brute => &self.brute,
        }
    }

    fn curve_mut(&mut self, m: Method) -> &mut Curve {
        match m {
            Method::Ga => &mut self.ga,
            Method::Dp => &mut self.dp,
            Method::Brute => &mut self.brute,
        }
    }

    /// A finished plan of a method.
    pub fn plan(&self, m: Method) -> Option<&Plan> {
        self.plans.iter().find(|p| p.method == m)
    }

    /// The path to show: GA-DP's plan, else any finished plan, else the
    /// live best.
    pub fn best_path(&self) -> Option<&Trajectory> {
        self.plan(Method::Ga)
            .or_else(|| self.plans.first())
            .map(|p| &p.trajectory)
            .or(self.live_path.as_ref())
    }
}

/// Playback of the best path in the robot view.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Playback {
    /// Path time, s (the path spans [0, 1] s).
    pub t: f64,
    /// Advancing on its own.
    pub playing: bool,
    /// Real seconds per path second.
    pub slowdown: f64,
}

impl Default for Playback {
    fn default() -> Self {
        Self {
            t: 0.0,
            playing: false,
            slowdown: 4.0,
        }
    }
}

/// What the worker did after a Stop: the proof that it stops within one
/// step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StopTrace {
    /// The stopped job.
    pub id: u64,
    /// Progress events of that job that arrived after the Stop.
    pub late_steps: usize,
    /// Whether the worker confirmed the stop.
    pub confirmed: bool,
}

/// The planning mode's state.
pub struct Planning {
    /// The last Stop and what followed it.
    pub stop_trace: Option<StopTrace>,
    /// The current (or last) run.
    pub run: Run,
    /// Playback.
    pub playback: Playback,
    /// The last export's outcome, in words.
    pub message: Option<String>,
    client: SharedClient,
    task: Option<TaskHandle>,
    /// The id of the task whose events apply (0: none, after a Stop).
    pub(super) id: u64,
    /// Which free coordinate's meshgrid view the plot shows.
    pub grid_shown: usize,
}

impl Default for Planning {
    fn default() -> Self {
        Self::new()
    }
}

/// Name of a method as the panel shows it.
pub fn method_name(m: Method) -> &'static str {
    match m {
        Method::Ga => "GA-DP",
        Method::Dp => "DP",
        Method::Brute => "brute force",
    }
}

/// The setup with the app's body sizes: a plan avoids the poses where the
/// bodies the robot view shows would interfere.
fn with_bodies(spec: &PlanSpec, settings: &Settings) -> PlanSpec {
    PlanSpec {
        bodies: settings.bodies.clone(),
        ..spec.clone()
    }
}

/// The PU-3RPR and its limits `(l̇_1, l̇_2, l̇_3, ḋ)` from the app's settings.
pub fn robot_of(s: &Settings) -> Result<(Pu3rpr, Vec<Limit>), String> {
    let mut shown = s.clone();
    shown.show_builtin(super::ROBOT);
    let mut g = crate::robots::pu3rpr::Pu3rprGeometry::default();
    for p in shown.kind().params() {
        if let Some(v) = shown.param(p) {
            g.set(p, v).map_err(|e| format!("geometry: {e}"))?;
        }
    }
    let robot = Pu3rpr::new(g).map_err(|e| format!("geometry: {e}"))?;
    Ok((robot, shown.limits()))
}

impl Planning {
    /// Planning with nothing run yet (the setup, a [`PlanSpec`], is part of
    /// the app's persisted state and is passed to [`Self::start`]).
    pub fn new() -> Self {
        Self {
            run: Run::default(),
            playback: Playback::default(),
            message: None,
            stop_trace: None,
            client: SharedClient::default(),
            task: None,
            id: 0,
            grid_shown: 0,
        }
    }

    /// Start the runs through `client` from now on (the app's one).
    pub fn use_client(&mut self, client: SharedClient) {
        self.client = client;
    }

    /// The worker client the runs start through.
    pub fn client(&self) -> &SharedClient {
        &self.client
    }

    /// What runs the solver (once a run has started).
    pub fn backend_name(&self) -> Option<&'static str> {
        self.task.and_then(|t| self.client.borrow().backend_name(t))
    }

    /// Whether a run is going (running or paused).
    pub fn is_active(&self) -> bool {
        matches!(self.run.status, Status::Running | Status::Paused)
    }

    /// Check the setup `spec` against the robot in `settings`.
    ///
    /// # Errors
    /// The first bad setting, in words.
    pub fn validate(spec: &PlanSpec, settings: &Settings) -> Result<(), String> {
        let (robot, limits) = robot_of(settings)?;
        with_bodies(spec, settings)
            .validate(&robot, &limits)
            .map_err(|e| e.to_string())
    }

    /// Start a run of the setup `spec` on the robot of `settings`. Bad
    /// settings start nothing.
    ///
    /// # Errors
    /// The first bad setting, in words.
    pub fn start(
        &mut self,
        ctx: &egui::Context,
        spec: &PlanSpec,
        settings: &Settings,
    ) -> Result<(), String> {
        Self::validate(spec, settings)?;
        let (robot, limits) = robot_of(settings)?;
        let job = PlanJob {
            id: 0,
            spec: with_bodies(spec, settings),
            robot,
            limits,
        };
        let task = self
            .client
            .borrow_mut()
            .start(ctx, self.task, |id| PlanJob { id, ..job.clone() }.into());
        self.id = task.id();
        self.task = Some(task);
        self.run = Run {
            status: Status::Running,
            job: Some(PlanJob {
                id: task.id(),
                ..job
            }),
            ..Run::default()
        };
        self.playback = Playback::default();
        Ok(())
    }

    /// For the fault-handling tests: the running task's step after
    /// `after_steps` more steps panics ([`Request::InjectFault`]).
    pub fn inject_fault(&mut self, after_steps: u32) {
        self.send(Request::InjectFault { after_steps });
    }

    fn send(&mut self, r: Request) {
        if let Some(t) = self.task {
            self.client.borrow_mut().send(t, r);
        }
    }

    /// Hold the run.
    pub fn pause(&mut self) {
        if self.run.status == Status::Running {
            self.send(Request::Pause);
            self.run.status = Status::Paused;
        }
    }

    /// Go on.
    pub fn resume(&mut self) {
        if self.run.status == Status::Paused {
            self.send(Request::Resume);
            self.run.status = Status::Running;
        }
    }

    /// End the run; events still in flight from it are ignored.
    pub fn stop(&mut self) {
        if self.is_active() {
            self.send(Request::Stop);
            self.run.status = Status::Stopped;
            self.stop_trace = Some(StopTrace {
                id: self.id,
                ..StopTrace::default()
            });
            // Ignore whatever the old job still sends.
            self.id = 0;
        }
    }

    /// Stop and forget the run (the setup stays).
    pub fn reset_run(&mut self) {
        self.stop();
        self.run = Run::default();
        self.playback = Playback::default();
    }

    /// Take the worker's events; whether anything arrived.
    pub fn poll(&mut self) -> bool {
        let Some(t) = self.task else {
            return false;
        };
        let events = self.client.borrow_mut().events(t);
        let any = !events.is_empty();
        for e in events {
            self.apply(e);
        }
        any
    }

    /// Apply one event of the current job (others are ignored).
    pub fn apply(&mut self, e: Event) {
        if e.id() != self.id {
            if let Some(t) = self.stop_trace.as_mut().filter(|t| t.id == e.id()) {
                match e {
                    Event::Progress { .. } => t.late_steps += 1,
                    Event::Stopped { .. } => t.confirmed = true,
                    _ => {}
                }
            }
            return;
        }
        let run = &mut self.run;
        match e {
            Event::Started { grids, .. } => {
                // A (re)start of this job: anything from an earlier start
                // (the browser's fallback replays a job) is dropped.
                *run = Run {
                    status: run.status,
                    job: run.job.take(),
                    grids,
                    ..Run::default()
                };
            }
            Event::Progress {
                method,
                progress,
                best_path,
                ..
            } => {
                run.events += 1;
                let c = run.curve_mut(method);
                let fin = |v: f64| if v.is_finite() { v } else { f64::NAN };
                #[allow(clippy::cast_precision_loss)]
                c.push([progress.step as f64, fin(progress.best), fin(progress.mean)]);
                c.steps = progress.steps;
                c.evaluations = progress.evaluations;
                if let Some(p) = best_path {
                    run.live_path = Some(*p);
                }
            }
            Event::Finished { plan, .. } => run.plans.push(*plan),
            Event::Failed { method, error, .. } => run.errors.push(match method {
                Some(m) => format!("{}: {error}", method_name(m)),
                None => error,
            }),
            Event::Paused { .. } => run.status = Status::Paused,
            Event::Resumed { .. } => run.status = Status::Running,
            Event::Stopped { .. } => run.status = Status::Stopped,
            Event::Done { .. } => run.status = Status::Done,
            // The planning panel runs no atlas.
            Event::AtlasProgress { .. } | Event::AtlasFinished { .. } => {}
        }
    }

    /// The pose of the best path at time `t` (linear between nodes).
    pub fn pose_at(&self, t: f64) -> Option<P3> {
        pose_at(self.run.best_path()?, t)
    }

    /// Advance playback by `dt` real seconds; the pose to show.
    pub fn advance(&mut self, dt: f64) -> Option<P3> {
        let path = self.run.best_path()?;
        let end = path.t.last().copied().unwrap_or(1.0);
        if self.playback.playing {
            self.playback.t += dt / self.playback.slowdown.max(0.1);
            if self.playback.t > end {
                self.playback.t = 0.0;
            }
        }
        self.playback.t = self.playback.t.clamp(0.0, end);
        pose_at(path, self.playback.t)
    }
}

/// Linear interpolation of a path's poses at `t`.
pub fn pose_at(path: &Trajectory, t: f64) -> Option<P3> {
    let n = path.t.len().min(path.poses.len());
    if n == 0 {
        return None;
    }
    if n == 1 || t <= path.t[0] {
        return Some(path.poses[0]);
    }
    let k = path.t[..n].partition_point(|&x| x <= t).clamp(1, n - 1);
    let (t0, t1) = (path.t[k - 1], path.t[k]);
    let s = if t1 > t0 {
        ((t - t0) / (t1 - t0)).clamp(0.0, 1.0)
    } else {
        1.0
    };
    let (a, b) = (path.poses[k - 1], path.poses[k]);
    Some([0, 1, 2].map(|c| a[c] + s * (b[c] - a[c])))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_long_run_keeps_a_bounded_curve() {
        let mut c = Curve::default();
        let n = 1_000_000;
        for j in 0..n {
            c.push([j as f64, 1.0 / (1.0 + j as f64), 0.0]);
        }
        assert_eq!(c.steps_received(), n);
        assert!(
            (CURVE_POINTS / 2..=CURVE_POINTS).contains(&c.points.len()),
            "{}",
            c.points.len()
        );
        // The first step stays, the kept steps are evenly spaced, and the
        // latest step is there to draw.
        assert_eq!(c.points[0][0], 0.0);
        let gap = c.points[1][0] - c.points[0][0];
        assert!(c.points.windows(2).all(|w| w[1][0] - w[0][0] == gap));
        let last = c.all_points().last().copied().unwrap();
        assert_eq!(last[0], (n - 1) as f64);
        // A short run keeps every step.
        let mut short = Curve::default();
        for j in 0..10 {
            short.push([f64::from(j), 1.0, 1.0]);
        }
        assert_eq!(short.points.len(), 10);
        assert!(short.latest.is_none());
    }

    #[test]
    fn pose_interpolates_between_nodes() {
        let tr = Trajectory {
            t: vec![0.0, 0.5, 1.0],
            poses: vec![[0.5, 0.0, 0.0], [0.6, 0.1, -0.2], [0.7, 0.2, 0.0]],
            ..Trajectory::default()
        };
        assert_eq!(pose_at(&tr, -1.0), Some([0.5, 0.0, 0.0]));
        let p = pose_at(&tr, 0.25).unwrap();
        assert!((p[0] - 0.55).abs() < 1e-12 && (p[2] + 0.1).abs() < 1e-12);
        assert_eq!(pose_at(&tr, 2.0), Some([0.7, 0.2, 0.0]));
        assert_eq!(pose_at(&Trajectory::default(), 0.5), None);
    }
}
