//! The planning mode: the PU-3RPR's optimal trajectory (paper sec. 6–8.3)
//! planned by DP and GA-DP in a background worker, with live plots, the
//! robot playing the best path back, and export.
//!
//! The worker speaks [`crate::worker`]'s protocol. Natively it is
//! a named thread; in the browser the web crate plugs in a Web Worker
//! through [`PlannerBackend`]. [`InlineBackend`] (time-sliced steps inside
//! the frame) is the fallback where neither exists.

use egui_plot::{HLine, Legend, Line, Plot, PlotImage, PlotPoint, PlotPoints, Points, VLine};
use web_time::Duration;

use crate::limits::Limit;
use crate::planning::{
    COORDS, Formulation, Method, Plan, PlanSpec, Solvers, Trajectory, Variant, Xi,
};
use crate::polytope::P3;
use crate::robots::pu3rpr::{Pu3rpr, TaskPart};
use crate::worker::{Event, GridView, PlanJob, Request, WorkerCore};

use super::color::heat_image;
use super::fill;
use super::format::num;
use super::model::Settings;

/// Where plan requests go and events come from.
pub trait PlannerBackend {
    /// Send a request.
    fn send(&mut self, request: Request);
    /// Events that have arrived since the last poll, in order.
    fn poll(&mut self) -> Vec<Event>;
    /// What runs the solver, for the status line.
    fn name(&self) -> &'static str;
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

impl PlannerBackend for InlineBackend {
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
}

#[cfg(not(target_arch = "wasm32"))]
struct ThreadBackend(crate::worker::ThreadWorker);

#[cfg(not(target_arch = "wasm32"))]
impl PlannerBackend for ThreadBackend {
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

/// The platform's backend: a named thread natively (in-frame steps if the
/// thread cannot start); in-frame steps in the browser unless the web crate
/// installs its Web Worker.
pub fn default_backend(ctx: &egui::Context) -> Box<dyn PlannerBackend> {
    #[cfg(not(target_arch = "wasm32"))]
    {
        let ctx = ctx.clone();
        match crate::worker::spawn(move || ctx.request_repaint()) {
            Ok(w) => Box::new(ThreadBackend(w)),
            Err(e) => {
                log::warn!("planner thread failed to start ({e}); planning in-frame");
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
    /// Fig. 6a's meshgrid (formulation R, mesh).
    pub grid: Option<GridView>,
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
    backend: Option<Box<dyn PlannerBackend>>,
    id: u64,
    grid_texture: Option<(u64, egui::TextureHandle)>,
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

/// The PU-3RPR and its limits `(l̇_1, l̇_2, l̇_3, ḋ)` from the app's settings.
pub fn robot_of(s: &Settings) -> Result<(Pu3rpr, Vec<Limit>), String> {
    let robot = Pu3rpr::new(s.pu_geometry.clone()).map_err(|e| format!("geometry: {e}"))?;
    let limits = s.pu_cables.iter().copied().chain([s.pu_cylinder]).collect();
    Ok((robot, limits))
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
            backend: None,
            id: 0,
            grid_texture: None,
        }
    }

    /// Use this backend from now on (the web crate's Web Worker).
    pub fn set_backend(&mut self, backend: Box<dyn PlannerBackend>) {
        self.backend = Some(backend);
    }

    /// What runs the solver (once a backend exists).
    pub fn backend_name(&self) -> Option<&'static str> {
        self.backend.as_ref().map(|b| b.name())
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
        spec.validate(&robot, &limits).map_err(|e| e.to_string())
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
        self.id += 1;
        let job = PlanJob {
            id: self.id,
            spec: spec.clone(),
            robot,
            limits,
        };
        self.run = Run {
            status: Status::Running,
            job: Some(job.clone()),
            ..Run::default()
        };
        self.playback = Playback::default();
        self.grid_texture = None;
        self.backend
            .get_or_insert_with(|| default_backend(ctx))
            .send(Request::start(job));
        Ok(())
    }

    fn send(&mut self, r: Request) {
        if let Some(b) = self.backend.as_mut() {
            b.send(r);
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
            self.id += 1;
        }
    }

    /// Stop and forget the run (the setup stays).
    pub fn reset_run(&mut self) {
        self.stop();
        self.run = Run::default();
        self.playback = Playback::default();
        self.grid_texture = None;
    }

    /// Take the worker's events; whether anything arrived.
    pub fn poll(&mut self) -> bool {
        let Some(b) = self.backend.as_mut() else {
            return false;
        };
        let events = b.poll();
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
            Event::Started { grid, .. } => {
                // A (re)start of this job: anything from an earlier start
                // (the browser's fallback replays a job) is dropped.
                *run = Run {
                    status: run.status,
                    job: run.job.take(),
                    grid,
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

const RED: egui::Color32 = egui::Color32::from_rgb(220, 50, 40);

/// The left panel in planning mode.
pub(super) fn controls(app: &mut super::ManipulabApp, ui: &mut egui::Ui) {
    let active = app.planning.is_active();
    ui.heading("Trajectory planning");
    ui.label(
        "PU-3RPR along z = 0.5 + 0.1t, α = πt/18, β = 0 (sec. 8.3); cost V = ∫(½|l̇|² + n/m) dt.",
    );
    ui.horizontal(|ui| {
        for (label, n) in [("Sec. 8.3, n = 0", 0.0), ("Sec. 8.3, n = 1", 1.0)] {
            if ui
                .add_enabled(!active, egui::Button::new(label))
                .on_hover_text("The paper's scenario: β free on 41 levels, 20 stages")
                .clicked()
            {
                app.state.plan = PlanSpec::paper(n);
            }
        }
    });
    let check = Planning::validate(&app.state.plan, &app.state.settings);
    if let Err(msg) = &check {
        ui.colored_label(RED, format!("⚠ {msg}"));
    }
    ui.horizontal_wrapped(|ui| {
        let status = app.planning.run.status;
        let run = ui.add_enabled(check.is_ok() && !active, egui::Button::new("Run"));
        app.runtime.landmarks.insert("Run".into(), run.rect);
        if run.clicked() {
            let ctx = ui.ctx().clone();
            app.planning.message = app
                .planning
                .start(&ctx, &app.state.plan, &app.state.settings)
                .err();
        }
        if status == Status::Paused {
            if ui.button("Resume").clicked() {
                app.planning.resume();
            }
        } else if ui
            .add_enabled(status == Status::Running, egui::Button::new("Pause"))
            .clicked()
        {
            app.planning.pause();
        }
        if ui.add_enabled(active, egui::Button::new("Stop")).clicked() {
            app.planning.stop();
        }
        if ui.button("Reset plan").clicked() {
            app.planning.reset_run();
        }
    });
    if let Some(m) = &app.planning.message {
        ui.colored_label(RED, format!("⚠ {m}"));
    }
    ui.separator();
    ui.add_enabled_ui(!active, |ui| spec_controls(&mut app.state.plan, ui));
    ui.separator();
    ui.weak("Robot and joint speed limits: the PU-3RPR settings of the Explore mode.");
}

fn spec_controls(s: &mut PlanSpec, ui: &mut egui::Ui) {
    ui.horizontal(|ui| {
        ui.label("Formulation");
        ui.selectable_value(&mut s.formulation, Formulation::R, "R (pose)")
            .on_hover_text("Redundancy in the pose: free coordinates on a meshgrid (Fig. 6a)");
        ui.selectable_value(&mut s.formulation, Formulation::P, "P (printed)")
            .on_hover_text("As printed: null-space term k_d (I − J_f⁺J_f) ξ (eq. 6.2, 8.13)");
    });
    match s.formulation {
        Formulation::R => {
            ui.horizontal(|ui| {
                ui.label("Variant");
                ui.selectable_value(&mut s.variant, Variant::Meshgrid, "meshgrid");
                ui.selectable_value(&mut s.variant, Variant::Gain, "one gain")
                    .on_hover_text("ṙ = k_d ∂m/∂r with one scalar k_d");
            });
            ui.horizontal(|ui| {
                ui.label("Free");
                for (c, name) in COORDS.iter().enumerate() {
                    ui.checkbox(&mut s.free[c], *name).on_hover_text(
                        "Free coordinates are chosen by the planner; the others follow the path",
                    );
                }
            });
            let prescribed: Vec<&str> = (0..3).filter(|&c| !s.free[c]).map(|c| COORDS[c]).collect();
            ui.weak(format!(
                "prescribed: {}",
                if prescribed.is_empty() {
                    "none".into()
                } else {
                    prescribed.join(", ")
                }
            ));
            if s.variant == Variant::Meshgrid {
                for (c, name) in COORDS.iter().enumerate() {
                    if s.free[c] {
                        let unit = if c == 0 { "m" } else { "rad" };
                        ui.horizontal(|ui| {
                            ui.label(format!("{name} range"));
                            ui.add(
                                egui::DragValue::new(&mut s.ranges[c][0])
                                    .speed(0.01)
                                    .max_decimals(4)
                                    .prefix("from "),
                            );
                            ui.add(
                                egui::DragValue::new(&mut s.ranges[c][1])
                                    .speed(0.01)
                                    .max_decimals(4)
                                    .prefix("to ")
                                    .suffix(format!(" {unit}")),
                            );
                        });
                    }
                }
                ui.checkbox(&mut s.fixed_end, "end fixed at the start level");
            }
        }
        Formulation::P => {
            ui.weak("z, α and β all prescribed");
            ui.horizontal(|ui| {
                ui.label("ξ");
                ui.selectable_value(&mut s.xi, Xi::Ones, "(1,1,1,1)");
                ui.selectable_value(&mut s.xi, Xi::Gradient, "∇_l m");
            });
            ui.checkbox(&mut s.per_stage, "one k_d per stage");
        }
    }
    if !s.is_meshgrid() {
        ui.horizontal(|ui| {
            ui.label("k_d range");
            ui.add(
                egui::DragValue::new(&mut s.kd_range[0])
                    .speed(0.01)
                    .max_decimals(4)
                    .prefix("from "),
            );
            ui.add(
                egui::DragValue::new(&mut s.kd_range[1])
                    .speed(0.01)
                    .max_decimals(4)
                    .prefix("to "),
            );
        });
    }
    egui::Grid::new("plan-numbers")
        .num_columns(2)
        .show(ui, |ui| {
            let n = egui::DragValue::new(&mut s.n)
                .speed(0.05)
                .range(0.0..=1e6)
                .max_decimals(4);
            row(ui, "n (weight of n/m)", n);
            row(
                ui,
                "stages N",
                egui::DragValue::new(&mut s.stages).range(0..=500),
            );
            let levels = if s.is_meshgrid() {
                "levels S"
            } else {
                "k_d levels"
            };
            row(
                ui,
                levels,
                egui::DragValue::new(&mut s.levels).range(0..=10_000),
            );
            let l = ui.label("index m");
            egui::ComboBox::from_id_salt("plan-index")
                .selected_text(part_name(s.part))
                .show_ui(ui, |ui| {
                    for p in [TaskPart::Volume, TaskPart::Axial, TaskPart::Angular] {
                        ui.selectable_value(&mut s.part, p, part_name(p));
                    }
                })
                .response
                .labelled_by(l.id);
            ui.end_row();
            let l = ui.label("method");
            egui::ComboBox::from_id_salt("plan-method")
                .selected_text(solvers_name(s.solvers))
                .show_ui(ui, |ui| {
                    for m in [Solvers::Ga, Solvers::Dp, Solvers::Both, Solvers::Brute] {
                        ui.selectable_value(&mut s.solvers, m, solvers_name(m));
                    }
                })
                .response
                .labelled_by(l.id);
            ui.end_row();
        });
    egui::CollapsingHeader::new("GA parameters")
        .default_open(true)
        .show(ui, |ui| {
            let g = &mut s.ga;
            egui::Grid::new("ga-numbers").num_columns(2).show(ui, |ui| {
                row(
                    ui,
                    "population",
                    egui::DragValue::new(&mut g.population).range(0..=100_000),
                );
                row(
                    ui,
                    "generations",
                    egui::DragValue::new(&mut g.generations).range(0..=1_000_000),
                );
                row(
                    ui,
                    "crossover rate",
                    egui::DragValue::new(&mut g.crossover)
                        .speed(0.01)
                        .range(0.0..=1.0),
                );
                row(
                    ui,
                    "mutation rate",
                    egui::DragValue::new(&mut g.mutation)
                        .speed(0.005)
                        .range(0.0..=1.0),
                );
                row(
                    ui,
                    "elitism",
                    egui::DragValue::new(&mut g.elitism).range(0..=100_000),
                );
                row(
                    ui,
                    "stall generations",
                    egui::DragValue::new(&mut g.stall).range(0..=1_000_000),
                );
                row(ui, "seed", egui::DragValue::new(&mut g.seed));
            });
        });
}

/// A grid row: a label and the widget it names (for screen readers too).
fn row(ui: &mut egui::Ui, name: &str, widget: impl egui::Widget) {
    let l = ui.label(name);
    ui.add(widget).labelled_by(l.id);
    ui.end_row();
}

fn part_name(p: TaskPart) -> &'static str {
    match p {
        TaskPart::Volume => "volume (m·rad²/s³)",
        TaskPart::Axial => "axial part (m/s)",
        TaskPart::Angular => "angular part (rad²/s²)",
    }
}

fn solvers_name(s: Solvers) -> &'static str {
    match s {
        Solvers::Ga => "GA-DP",
        Solvers::Dp => "DP (exact)",
        Solvers::Both => "both: DP, then GA-DP",
        Solvers::Brute => "brute force (tiny grids)",
    }
}

/// The status line of the run.
pub fn status_text(p: &Planning) -> String {
    let run = &p.run;
    let running = run
        .job
        .as_ref()
        .map(|j| j.spec.solvers.methods())
        .unwrap_or_default()
        .into_iter()
        .rev()
        .find(|&m| run.curve(m).steps_received() > 0);
    let step = |m: Method| {
        let c = run.curve(m);
        format!("{} step {}/{}", method_name(m), c.steps_received(), c.steps)
    };
    match run.status {
        Status::Idle => "status: idle".into(),
        Status::Running => match running {
            Some(m) => format!("status: running, {}", step(m)),
            None => "status: running, building the meshgrid".into(),
        },
        Status::Paused => match running {
            Some(m) => format!("status: paused, {}", step(m)),
            None => "status: paused".into(),
        },
        Status::Stopped => {
            let confirmed = p.stop_trace.is_some_and(|t| t.confirmed);
            format!(
                "status: stopped after {} steps{}",
                run.events,
                if confirmed { " (worker confirmed)" } else { "" }
            )
        }
        Status::Done => format!("status: done, {} steps", run.events),
    }
}

/// The right panel in planning mode: status, results, playback, export.
pub(super) fn readouts(app: &mut super::ManipulabApp, ui: &mut egui::Ui) {
    let stable_text = app.runtime.stable_text;
    let p = &mut app.planning;
    ui.heading("Plan");
    ui.label(status_text(p));
    if let Some(name) = p.backend_name() {
        ui.weak(format!("solver runs in: {name}"));
    }
    if let Some(m) = [Method::Ga, Method::Dp, Method::Brute]
        .into_iter()
        .find(|&m| p.run.curve(m).steps_received() > 0 && p.run.plan(m).is_none())
        && p.is_active()
    {
        let c = p.run.curve(m);
        #[allow(clippy::cast_precision_loss)]
        let f = c.steps_received() as f32 / c.steps.max(1) as f32;
        ui.add(egui::ProgressBar::new(f.min(1.0)).text(method_name(m)));
    }
    for e in &p.run.errors {
        ui.colored_label(RED, format!("⚠ {e}"));
    }
    for plan in &p.run.plans {
        ui.add_space(4.0);
        ui.strong(format!(
            "{}: V = {}",
            method_name(plan.method),
            num(plan.cost)
        ));
        ui.label(format!("∫ ½|l̇|² dt = {} m²/s", num(plan.kinetic_energy)));
        ui.label(format!("∫ n/m dt = {}", num(plan.manipulability_term)));
        if !plan.kd.is_empty() && plan.kd.len() <= 4 {
            let kd: Vec<String> = plan.kd.iter().map(|&k| num(k)).collect();
            ui.label(format!("k_d = {}", kd.join(", ")));
        }
        let wall = if stable_text {
            "– ms".to_owned()
        } else {
            format!("{:.1} ms", plan.wall_ms)
        };
        ui.label(format!(
            "{} evaluations, {} steps, {wall}",
            plan.evaluations, plan.steps
        ));
        let e = plan.trajectory.tracking_error;
        ui.weak(format!(
            "tracking error: z {:.1e} m, α {:.1e} rad, β {:.1e} rad",
            e[0], e[1], e[2]
        ));
    }
    if let (Some(ga), Some(dp)) = (p.run.plan(Method::Ga), p.run.plan(Method::Dp)) {
        ui.add_space(4.0);
        let gap = ga.cost - dp.cost;
        ui.label(format!(
            "GA-DP − DP = {} ({:.2} %), {} vs {} evaluations",
            num(gap),
            100.0 * gap / dp.cost.abs().max(f64::MIN_POSITIVE),
            ga.evaluations,
            dp.evaluations
        ));
    }
    if p.run.best_path().is_some() {
        ui.separator();
        ui.strong("Playback");
        ui.horizontal(|ui| {
            let label = if p.playback.playing {
                "Pause playback"
            } else {
                "Play path"
            };
            if ui.button(label).clicked() {
                p.playback.playing = !p.playback.playing;
            }
            ui.add(
                egui::Slider::new(&mut p.playback.t, 0.0..=1.0)
                    .text("t")
                    .suffix(" s"),
            );
        });
    }
    ui.separator();
    super::panels::export_buttons(app, ui);
}

/// At most about 2000 points of a long curve (every k-th and the last),
/// finite values only: plotting 50 000 generations would cost frames.
fn thin(points: &[[f64; 3]], i: usize) -> Vec<[f64; 2]> {
    let k = points.len().div_ceil(2000).max(1);
    let last = points.len().saturating_sub(1);
    points
        .iter()
        .enumerate()
        .filter(|&(j, q)| (j % k == 0 || j == last) && q[i].is_finite())
        .map(|(_, q)| [q[0], q[i]])
        .collect()
}

fn line(name: &str, pts: Vec<[f64; 2]>, color: egui::Color32) -> Line<'static> {
    Line::new(name.to_owned(), PlotPoints::from(pts))
        .color(color)
        .width(1.5)
}

fn grid_image(g: &GridView) -> egui::ColorImage {
    // x: stage, y: level.
    let (w, h) = (g.times.len(), g.values.len());
    let vals: Vec<Option<f64>> = (0..w * h)
        .map(|c| {
            g.m.get(c % w)
                .and_then(|stage| stage.get(c / w))
                .copied()
                .flatten()
        })
        .collect();
    heat_image(w, h, &vals).0
}

/// The bottom panel in planning mode: progress and the best path (paper
/// Fig. 6a, 8, 9).
pub(super) fn plots(app: &mut super::ManipulabApp, ui: &mut egui::Ui) {
    let p = &mut app.planning;
    let fills = app.runtime.gpu.as_ref().map(|g| &g.fills);
    let w = (ui.available_width() - 16.0) / 5.0;
    let h = ui.available_height();
    let cell = |ui: &mut egui::Ui, title: &str, add: &mut dyn FnMut(&mut egui::Ui)| {
        ui.allocate_ui_with_layout(
            egui::vec2(w, h),
            egui::Layout::top_down(egui::Align::LEFT),
            |ui| {
                ui.label(title);
                add(ui);
            },
        );
    };
    let path = p.run.best_path().cloned();
    let t_now = p.playback.t;
    let palette = [
        egui::Color32::from_rgb(230, 140, 30),
        egui::Color32::from_rgb(60, 140, 220),
        egui::Color32::from_rgb(90, 180, 90),
        egui::Color32::from_rgb(200, 70, 160),
    ];
    if let Some(g) = &p.run.grid
        && p.grid_texture.as_ref().is_none_or(|(id, _)| *id != p.id)
    {
        let t = ui
            .ctx()
            .load_texture("meshgrid", grid_image(g), egui::TextureOptions::NEAREST);
        p.grid_texture = Some((p.id, t));
    }
    ui.horizontal(|ui| {
        cell(ui, "cost V per generation", &mut |ui| {
            let run = &p.run;
            fill::show_plot(
                ui,
                fills,
                Plot::new("plan-cost")
                    .legend(Legend::default())
                    .x_axis_label("generation")
                    .y_axis_label("V")
                    .allow_scroll(false),
                |pl| {
                    let ga: Vec<[f64; 3]> = run.ga.all_points().copied().collect();
                    pl.line(line("GA-DP best", thin(&ga, 1), palette[0]).width(2.0));
                    pl.line(line("GA-DP mean", thin(&ga, 2), palette[1]));
                    if let Some(dp) = run.plan(Method::Dp) {
                        pl.hline(
                            HLine::new("DP optimum", dp.cost)
                                .color(palette[2])
                                .width(1.5),
                        );
                    }
                    if let Some(b) = run.plan(Method::Brute) {
                        pl.hline(HLine::new("brute force", b.cost).color(palette[3]));
                    }
                },
            );
        });
        let times = path.as_ref().map(|t| t.t.clone()).unwrap_or_default();
        cell(ui, "joints along the best path", &mut |ui| {
            fill::show_plot(
                ui,
                fills,
                Plot::new("plan-joints")
                    .legend(Legend::default())
                    .x_axis_label("t / s")
                    .y_axis_label("m")
                    .allow_scroll(false),
                |pl| {
                    if let Some(tr) = &path {
                        for (j, name) in ["l1", "l2", "l3", "d"].iter().enumerate() {
                            let pts = times
                                .iter()
                                .zip(&tr.joints)
                                .map(|(&t, l)| [t, l[j]])
                                .collect();
                            pl.line(line(name, pts, palette[j]));
                        }
                        pl.vline(VLine::new("", t_now).color(egui::Color32::GRAY));
                    }
                },
            );
        });
        cell(ui, "V and ½|l̇|² along the path", &mut |ui| {
            fill::show_plot(
                ui,
                fills,
                Plot::new("plan-energy")
                    .legend(Legend::default())
                    .x_axis_label("t / s")
                    .allow_scroll(false),
                |pl| {
                    if let Some(tr) = &path {
                        let v = times
                            .iter()
                            .zip(&tr.cumulative_cost)
                            .map(|(&t, &c)| [t, c])
                            .collect();
                        pl.line(line("V (cumulative)", v, palette[0]).width(2.0));
                        let ke = times
                            .iter()
                            .zip(&tr.rates)
                            .map(|(&t, r)| [t, 0.5 * r.iter().map(|x| x * x).sum::<f64>()])
                            .collect();
                        pl.line(line("½|l̇|² (pseudo kinetic energy)", ke, palette[1]));
                        pl.vline(VLine::new("", t_now).color(egui::Color32::GRAY));
                    }
                },
            );
        });
        cell(ui, "m along the path", &mut |ui| {
            fill::show_plot(
                ui,
                fills,
                Plot::new("plan-m")
                    .x_axis_label("t / s")
                    .y_axis_label("m")
                    .allow_scroll(false),
                |pl| {
                    if let Some(tr) = &path {
                        let m = times
                            .iter()
                            .zip(&tr.manipulability)
                            .map(|(&t, &m)| [t, m])
                            .collect();
                        pl.line(line("m", m, palette[2]).width(2.0));
                        pl.vline(VLine::new("", t_now).color(egui::Color32::GRAY));
                    }
                },
            );
        });
        let title = match &p.run.grid {
            Some(g) => format!("meshgrid: m over t and {} (Fig. 6a)", COORDS[g.coord]),
            None => "meshgrid (R, meshgrid only)".into(),
        };
        cell(ui, &title, &mut |ui| {
            let grid = p.run.grid.as_ref();
            fill::show_plot(
                ui,
                fills,
                Plot::new("plan-grid")
                    .x_axis_label("t / s")
                    .y_axis_label(grid.map_or("", |g| COORDS[g.coord]))
                    .allow_scroll(false),
                |pl| {
                    let Some(g) = grid else { return };
                    if let (Some((_, tex)), Some(&t1), Some(&v0), Some(&v1)) = (
                        &p.grid_texture,
                        g.times.last(),
                        g.values.first(),
                        g.values.last(),
                    ) {
                        let (nt, nv) = (g.times.len().max(2) as f64, g.values.len().max(2) as f64);
                        // Cells centred on the nodes.
                        let (dt, dv) = (t1 / (nt - 1.0), (v1 - v0) / (nv - 1.0));
                        #[allow(clippy::cast_possible_truncation)]
                        let size = egui::vec2((t1 + dt) as f32, (v1 - v0 + dv) as f32);
                        pl.image(PlotImage::new(
                            "m",
                            tex.id(),
                            PlotPoint::new(0.5 * t1, 0.5 * (v0 + v1)),
                            size,
                        ));
                    }
                    if let Some(tr) = &path {
                        let pts: Vec<[f64; 2]> = times
                            .iter()
                            .zip(&tr.poses)
                            .map(|(&t, x)| [t, x[g.coord]])
                            .collect();
                        pl.line(line("best path", pts.clone(), egui::Color32::WHITE).width(2.0));
                        pl.points(
                            Points::new("nodes", pts)
                                .radius(2.5)
                                .color(egui::Color32::WHITE),
                        );
                    }
                },
            );
        });
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_curves_are_thinned_to_about_2000_points() {
        let pts: Vec<[f64; 3]> = (0..50_000).map(|j| [j as f64, 1.0, f64::NAN]).collect();
        let t = thin(&pts, 1);
        assert!((2000..=2001).contains(&t.len()), "{}", t.len());
        assert_eq!(t.last(), Some(&[49_999.0, 1.0]));
        assert!(thin(&pts, 2).is_empty(), "NaN is left out");
        assert_eq!(thin(&pts[..10], 1).len(), 10);
    }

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

    #[test]
    fn inline_backend_plans_and_ignores_old_jobs() {
        let ctx = egui::Context::default();
        let mut p = Planning::new();
        let mut spec = PlanSpec {
            stages: 6,
            levels: 9,
            solvers: Solvers::Both,
            ..PlanSpec::default()
        };
        spec.ga.generations = 10;
        p.set_backend(Box::new(InlineBackend::new(Duration::from_millis(50))));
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
                .grid
                .as_ref()
                .is_some_and(|g| g.values.len() == 9 && g.times.len() == 7)
        );
        assert!(status_text(&p).starts_with("status: done"));
        // Bad settings start nothing.
        spec.stages = 0;
        assert!(p.start(&ctx, &spec, &s).unwrap_err().contains("stages"));
        assert_eq!(p.run.status, Status::Done);
    }
}
