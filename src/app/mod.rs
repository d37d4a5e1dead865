//! The interactive app (eframe + wgpu): both mechanisms and their velocity
//! polytopes in 3D, the paper's indices beside the conventional ones, and
//! plots along z and over the workspace. Native and in the browser.
//!
//! Layout as docs/APP.md describes it: controls on the left,
//! the robot and velocity views in the centre, readouts on the right,
//! plots below the views. The
//! science stays in the core: this module only calls it and draws.
//!
//! # The app's shape
//! [`ManipulabApp`] holds four parts, as eframe_template and egui's demo
//! app do:
//! * [`State`], the persisted state (`state.rs`): one serde value that is
//!   saved, loaded from a settings file, a shared link or a tour step by
//!   one reader (strict or lenient), reset and compared as a whole;
//! * [`Animation`]: the sweeps' phases, transient, never persisted;
//! * the derived state (`derive.rs`): the evaluation, the scenes of both
//!   3D views, the Concepts figure and the plot jobs, each cached and keyed
//!   on the inputs it comes from, rebuilt only when they change, each 3D
//!   scene with its own monotonic generation;
//! * the runtime, by what each part is: the device (the GPU), the share
//!   (the host: exports, links, full screen), the layout the last frame
//!   measured, the harness (frame statistics and the hooks of the page and
//!   the tests) and the presenter's transient state (the tour, the notice);
//! * the worker client (`worker_client.rs`), through which the plans and the
//!   atlas run their tasks.

pub mod a11y;
pub mod atlas;
mod cache;
pub mod camera;
mod capture;
pub mod color;
pub mod concepts;
mod derive;
pub mod draw;
mod explore;
pub mod export;
mod export_buttons;
mod file_text;
mod fill;
mod fonts;
pub mod format;
mod help;
pub mod mechanism_file;
pub mod model;
pub mod persist;
pub mod plan;
pub mod plot_jobs;
mod presenter;
pub mod render;
pub mod scene;
mod state;
mod stats;
mod status;
mod store;
mod top_bar;
pub mod tour;
mod views;
pub mod worker_client;

use web_time::{Duration, Instant};

use crate::polytope::P3;
use camera::OrbitCamera;
use derive::Derived;
use draw::Faults;
use model::{Evaluation, Settings};
use render::{Renderer3d, ViewTarget};

pub use fonts::{MARKS, install_fonts, marked};
#[cfg(not(target_arch = "wasm32"))]
use state::LEGACY_STORAGE_KEY;
pub use state::{
    MAX_SAVED_STATE_BYTES, MAX_STATE_BYTES, Mode, Motion, STORAGE_KEY, State, Theme, UiScale,
    parse_state, parse_state_strict, saved_state, state_from_fragment,
};
pub use stats::FrameStats;
pub use views::View;

/// One sweep animation: where it is and whether it moves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sweep {
    /// Phase in `[0, 1)`.
    pub phase: f64,
    /// Advancing on its own.
    pub playing: bool,
}

/// What moves on its own: transient, never in [`State`] (so playing it
/// neither re-evaluates the model nor rewrites the page's URL).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Animation {
    /// The velocity view's sweep: one group's zonotope slid over the
    /// other's surface (one cycle in 20 s).
    pub velocity_sweep: Sweep,
    /// The Concepts view's sweep around the linear parallelogram (12 s).
    pub concepts_sweep: Sweep,
}

impl Default for Animation {
    fn default() -> Self {
        Self {
            velocity_sweep: Sweep {
                phase: 0.0,
                playing: true,
            },
            concepts_sweep: Sweep {
                phase: 0.125,
                playing: true,
            },
        }
    }
}

/// Below this width (points) the side panels fold into drawers.
pub const NARROW_WIDTH: f32 = 1100.0;

/// Below this width (points) the plots stack: a tablet in portrait, a
/// phone. Wider, two plots side by side are each wider than tall (a
/// projector's 1024 × 768 keeps them side by side: stacked, the heat map
/// was a strip a third of its width, seen in the browser test's
/// screenshot).
pub const STACK_WIDTH: f32 = 800.0;

/// Below this height (points) the window is short (a phone held sideways,
/// 844 × 390; 1280 × 800 at 200 %): the plots leave their panel under the
/// views, which left the views some 60 points tall, and take the views'
/// place when the top bar's *Plots* is on.
pub const SHORT_HEIGHT: f32 = 520.0;

/// Between two lines of the notice.
const NOTICE_SEPARATOR: &str = " · ";

/// The two side panels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Side {
    /// The controls (left).
    Controls = 0,
    /// The readouts (right).
    Readouts = 1,
}

/// Plot cells in a row, or stacked in a scrolled column (a narrow window).
pub(crate) fn plot_row<R>(
    ui: &mut egui::Ui,
    stacked: bool,
    add: impl FnOnce(&mut egui::Ui) -> R,
) -> R {
    if stacked {
        egui::ScrollArea::vertical()
            .auto_shrink(false)
            .show(ui, |ui| ui.vertical(add).inner)
            .inner
    } else {
        ui.horizontal(add).inner
    }
}

/// Called with the app at the end of every frame.
pub type FrameHook = Box<dyn FnMut(&mut ManipulabApp)>;

struct Gpu {
    /// The adapter: backend and name, e.g. `Vulkan: llvmpipe (…)`.
    adapter: String,
    renderer: Renderer3d,
    targets: [Option<ViewTarget>; 2],
    /// The plots' background fills.
    fills: fill::Fills,
}

impl Gpu {
    fn new(rs: &egui_wgpu::RenderState) -> Self {
        let i = rs.adapter.get_info();
        Self {
            adapter: format!("{:?}: {}", i.backend, i.name),
            renderer: Renderer3d::new(rs),
            targets: [None, None],
            fills: fill::Fills::new(rs),
        }
    }
}

/// The GPU the 3D views draw with, and how often a lost one was replaced.
#[derive(Default)]
struct Device {
    gpu: Option<Gpu>,
    /// Times a lost GPU was replaced ([`ManipulabApp::reattach`]).
    restores: u32,
}

/// Where the app meets its host: exports, the shared link, full screen,
/// and the store of the saved state's file texts.
struct Share {
    host: Box<dyn export::Host>,
    /// Where the saved state's file texts are kept (natively a folder
    /// beside eframe's storage, in the browser localStorage); without one
    /// the saved state carries them.
    store: Option<Box<dyn persist::TextStore>>,
    /// The texts known to be in the store (their ids; forgotten beyond
    /// [`persist::MAX_STORED`], to be asked again), and the ones it
    /// refused, which the saved state carries (said once).
    stored: Vec<String>,
    refused: Vec<String>,
    /// The last shared link (JSON) and when it was published.
    shared: String,
    shared_at: f64,
    /// The last saved state published with it (JSON; the browser's
    /// localStorage).
    saved: String,
    /// The files the link leaves out: their index and the characters
    /// their text would take.
    left_out: Vec<(usize, usize)>,
    /// The files' texts `left_out` was measured for: when they change
    /// (a file opened, edited or removed) it is measured again in that
    /// frame, not at the next publication, so that the lines saying so
    /// take their place before any input can aim at what they move.
    left_out_of: Vec<file_text::FileText>,
    /// The tour step last published for sharing (`#tour=N`).
    shared_tour: Option<usize>,
    export_message: Option<String>,
}

/// What the last frame's layout measured.
struct Layout {
    /// Where each 3D view was drawn last frame (points).
    view_rects: [Option<egui::Rect>; 2],
    screen_width: f32,
    screen_height: f32,
    /// A narrow window's drawers, open or not: controls, readouts.
    drawers: [bool; 2],
    /// A short window shows the plots in the views' place.
    plots_shown: bool,
    /// The space before the top bar's right-hand group (points).
    right_room: f32,
    /// Where the top panels end (points), for the drawers.
    below_top_bar: Option<f32>,
    /// Paint the panels' background: true unless eframe's clear colour
    /// does it (the tests' harness clears to transparent).
    paint_background: bool,
}

/// What the tests and the page hook into: frame statistics, timed exits
/// and captures, the per-frame hook, the landmarks of the widgets.
#[derive(Default)]
struct Harness {
    stats: FrameStats,
    exit: capture::ExitPlan,
    capture: capture::Captures,
    frame_hook: Option<FrameHook>,
    landmarks: std::collections::BTreeMap<String, egui::Rect>,
    stable_text: bool,
    /// What each of the first [`FIRST_FRAMES`] frames spent where (ms,
    /// by section), for the start's account (`status_json`'s
    /// `first_frames`).
    first_frames: Vec<Vec<(&'static str, f64)>>,
}

/// The frames whose sections are timed.
const FIRST_FRAMES: usize = 3;

/// The sections of a frame, timed in the first frames.
struct Sections {
    on: bool,
    at: Instant,
    spent: Vec<(&'static str, f64)>,
}

impl Sections {
    fn new(on: bool, at: Instant) -> Self {
        Self {
            on,
            at,
            spent: Vec::new(),
        }
    }
    /// The time since the last mark goes to `what`.
    fn mark(&mut self, what: &'static str) {
        if self.on {
            let now = Instant::now();
            self.spent.push((what, (now - self.at).as_secs_f64() * 1e3));
            self.at = now;
        }
    }
}

/// The presentation's transient state: the tour, the notice line, what was
/// last given to egui, the clock and the plan's playback.
#[derive(Default)]
struct Presenter {
    /// The guided tour being given, if any.
    tour: Option<presenter::TourRun>,
    /// What a loaded state had that was replaced, shown under the top bar
    /// until dismissed.
    notice: Option<String>,
    /// The zoom factor last given to egui (to tell a keyboard zoom from a
    /// new state).
    applied_zoom: Option<f32>,
    /// The theme last given to egui.
    applied_theme: Option<Theme>,
    /// Whether reduced motion was in force at the last frame.
    applied_motion: Option<bool>,
    /// The window of keys and motion (F1) is open.
    help_open: bool,
    last_time: Option<f64>,
    /// The pose the plan playback shows (Plan mode), over the settings'.
    playback_pose: Option<P3>,
}

/// The runtime: what is neither persisted nor derived, by what each part
/// is.
struct Runtime {
    editor: mechanism_file::Editor,
    device: Device,
    share: Share,
    layout: Layout,
    harness: Harness,
    presenter: Presenter,
}

impl Runtime {
    fn new() -> Self {
        Self {
            editor: mechanism_file::Editor::default(),
            device: Device::default(),
            share: Share {
                host: export::default_host(),
                store: None,
                stored: Vec::new(),
                refused: Vec::new(),
                shared: String::new(),
                shared_at: f64::NEG_INFINITY,
                saved: String::new(),
                left_out: Vec::new(),
                left_out_of: Vec::new(),
                shared_tour: None,
                export_message: None,
            },
            layout: Layout {
                view_rects: [None; 2],
                screen_width: 0.0,
                drawers: [false; 2],
                plots_shown: false,
                right_room: 0.0,
                screen_height: 0.0,
                below_top_bar: None,
                paint_background: true,
            },
            harness: Harness::default(),
            presenter: Presenter::default(),
        }
    }
}

/// The app.
pub struct ManipulabApp {
    /// The persisted state.
    pub state: State,
    /// The sweeps' phases.
    pub animation: Animation,
    derived: Derived,
    /// The one client of the worker, shared by the plans and the atlas.
    worker: worker_client::SharedClient,
    planning: plan::Planning,
    atlas: atlas::AtlasRun,
    runtime: Runtime,
}

/// Background of the 3D views (linear RGB, the clear colour), dark and
/// light theme.
pub const VIEW_BACKGROUND: [[f64; 3]; 2] = [[0.02, 0.022, 0.03], [0.93, 0.94, 0.96]];

impl ManipulabApp {
    /// Create the app, restoring the persisted state when there is one
    /// (its files' texts from `store`).
    ///
    /// A saved state that cannot be read (a corrupt file, a format from
    /// another version) starts the app from the defaults and says so once
    /// in the notice line; natively [`run_native`] has kept it aside first
    /// ([`persist::keep_unreadable_aside`]).
    pub fn new(
        cc: &eframe::CreationContext<'_>,
        store: Option<Box<dyn persist::TextStore>>,
    ) -> Self {
        let saved = cc.storage.and_then(|s| {
            let saved = s.get_string(STORAGE_KEY);
            #[cfg(not(target_arch = "wasm32"))]
            let saved = saved.or_else(|| s.get_string(LEGACY_STORAGE_KEY));
            saved
        });
        install_fonts(&cc.egui_ctx);
        Self::with_saved_in(saved.as_deref(), store, cc.wgpu_render_state.as_ref())
    }

    /// The app from the text of a saved state, as [`ManipulabApp::new`]
    /// starts it: the defaults, and a notice, when the text cannot be
    /// read. Without a store, files named by their id are left out (said
    /// in the notice).
    pub fn with_saved(saved: Option<&str>, rs: Option<&egui_wgpu::RenderState>) -> Self {
        Self::with_saved_in(saved, None, rs)
    }

    /// [`Self::with_saved`] with the store of the saved state's file texts
    /// (which the app then saves them to).
    pub fn with_saved_in(
        saved: Option<&str>,
        store: Option<Box<dyn persist::TextStore>>,
        rs: Option<&egui_wgpu::RenderState>,
    ) -> Self {
        let mut app = Self::with_render_state(State::default(), rs);
        app.runtime.share.store = store;
        match saved.map(saved_state) {
            None => {}
            Some(Ok(state)) => app.apply_state(state),
            Some(Err(e)) => app.add_notice(&format!(
                "⚠ the saved state could not be read ({e}); started from the defaults"
            )),
        }
        app
    }

    /// Add a line to the notice under the top bar (a loaded state's
    /// problems, said once until dismissed).
    /// A line already in the notice is not added again (a second lost
    /// GPU, a link followed twice).
    pub fn add_notice(&mut self, line: &str) {
        self.runtime.presenter.notice = Some(match self.runtime.presenter.notice.take() {
            Some(n) if n.split(NOTICE_SEPARATOR).any(|l| l == line) => n,
            Some(n) => format!("{n}{NOTICE_SEPARATOR}{line}"),
            None => line.to_owned(),
        });
    }

    /// The app at a state, drawing its 3D views with `rs` when there is
    /// one. Its fonts go into the context separately ([`install_fonts`]);
    /// [`ManipulabApp::new`] does both, for eframe.
    pub fn with_render_state(state: State, rs: Option<&egui_wgpu::RenderState>) -> Self {
        let mut app = Self::with_state(state);
        app.runtime.device.gpu = rs.map(Gpu::new);
        app.runtime.harness.exit = capture::ExitPlan::from_env();
        app
    }

    /// Take up a new window context and GPU after the old ones were lost
    /// (in the browser: the GPU context or device went away, and the page
    /// started a new renderer). The state, the cameras, the tour, the
    /// plans and atlases (finished or running) and the workers stay; the
    /// GPU resources and every texture are made anew on the next frame.
    /// The fonts go into the new context separately ([`install_fonts`]).
    pub fn reattach(&mut self, rs: Option<&egui_wgpu::RenderState>) {
        // The old device's resources go with it (on WebGL the browser
        // warns that they do not belong to the new context, once each).
        self.runtime.device.gpu = rs.map(Gpu::new);
        self.derived.forget_textures();
        // The new context has egui's defaults: give it the zoom and the
        // theme again.
        self.runtime.presenter.applied_zoom = None;
        self.runtime.presenter.applied_theme = None;
        self.runtime.presenter.last_time = None;
        self.runtime.device.restores += 1;
    }

    /// How many times [`ManipulabApp::reattach`] took up a new GPU.
    pub fn gpu_restores(&self) -> u32 {
        self.runtime.device.restores
    }

    /// The app without a GPU (its 3D views show a note), from a state.
    pub fn with_state(state: State) -> Self {
        let worker = worker_client::SharedClient::default();
        let mut app = Self {
            state: State::default(),
            animation: Animation::default(),
            derived: Derived::new(),
            planning: plan::Planning::default(),
            atlas: atlas::AtlasRun::default(),
            worker: worker.clone(),
            runtime: Runtime::new(),
        };
        app.planning.use_client(worker.clone());
        app.atlas.use_client(worker);
        app.apply_state(state);
        app
    }

    /// Take over a saved or shared state; the GPU, the worker, the platform
    /// and the derived caches stay (the caches are rebuilt where the state
    /// differs). A state without cameras keeps the current ones.
    pub fn apply_state(&mut self, mut state: State) {
        // A camera from a file or a link goes through the same checks as
        // one the UI makes; what is replaced is said once.
        let mut replaced = Vec::new();
        for (name, slot) in [
            ("robot", &mut state.robot_camera),
            ("velocity", &mut state.velocity_camera),
        ] {
            if let Some(camera) = slot.take() {
                let (camera, fixed) = camera.repaired();
                if !fixed.is_empty() {
                    replaced.push(format!("{name} view {}", fixed.join(", ")));
                }
                *slot = Some(camera);
            }
        }
        self.runtime.presenter.notice = (!replaced.is_empty()).then(|| {
            format!(
                "⚠ invalid in the loaded state, replaced by the default camera's: {}",
                replaced.join("; ")
            )
        });
        if state.robot_camera.is_none() {
            state.robot_camera = self.state.robot_camera;
        }
        let framed = state.velocity_camera.is_some();
        if !framed {
            state.velocity_camera = self.state.velocity_camera;
        }
        state.ui_scale = state.ui_scale.repaired();
        for e in state
            .settings
            .resolve_files(self.runtime.share.store.as_deref())
        {
            replaced.push(format!("a mechanism file {e}"));
        }
        for e in state.settings.check_files() {
            replaced.push(format!(
                "a mechanism file that does not compile was left out ({e})"
            ));
        }
        if !replaced.is_empty() && self.runtime.presenter.notice.is_none() {
            self.runtime.presenter.notice = Some(format!("⚠ {}", replaced.join("; ")));
        }
        self.state = state;
        if framed {
            self.derived.forget_framing(true);
        }
        self.refresh();
    }

    /// Whether nothing is to move on its own ([`Motion`]).
    pub fn reduced_motion(&self) -> bool {
        match self.state.motion {
            Motion::Reduced => true,
            Motion::Full => false,
            Motion::System => self.runtime.share.host.prefers_reduced_motion(),
        }
    }

    /// The animations from their start: playing unless motion is reduced.
    pub(super) fn fresh_animation(&self) -> Animation {
        let mut a = Animation::default();
        let play = !self.reduced_motion();
        a.velocity_sweep.playing = play;
        a.concepts_sweep.playing = play;
        a
    }

    /// Restore every default: settings, cameras, mode, plan setup,
    /// animation; the planner's run is stopped and forgotten. The 3D views
    /// redraw: their scenes take new generations.
    pub fn reset(&mut self) {
        self.planning.reset_run();
        self.state = State::default();
        self.animation = self.fresh_animation();
        self.runtime.presenter.playback_pose = None;
        self.derived.forget_framing(false);
        self.refresh();
    }

    /// Re-derive what the state (and the animation) changed; cheap when
    /// nothing did.
    pub fn refresh(&mut self) {
        self.state.settings.tidy();
        let shown = self.shown_settings_of_state();
        let has_camera = self.state.velocity_camera.is_some();
        let frame = self.derived.refresh(has_camera, shown, &self.animation);
        let camera = self
            .state
            .velocity_camera
            .get_or_insert_with(derive::default_velocity_camera);
        if let Some(r) = frame {
            camera.frame([0.0; 3], r);
        }
        let robot = self
            .state
            .robot_camera
            .get_or_insert_with(OrbitCamera::default);
        if let Some((c, r)) = self.derived.robot_framing(robot) {
            robot.frame(c, r);
        }
        match self.derived.planar_change() {
            Some(true) => {
                robot.look_down();
                if let Some(v) = self.state.velocity_camera.as_mut() {
                    v.look_down();
                }
            }
            Some(false) => {
                let d = OrbitCamera::default();
                robot.look_from(d.yaw, d.pitch);
                let v = derive::default_velocity_camera();
                if let Some(c) = self.state.velocity_camera.as_mut() {
                    c.look_from(v.yaw, v.pitch);
                }
            }
            None => {}
        }
    }

    /// The settings the views show: the persisted ones, with the plan
    /// playback's pose in Plan mode.
    fn shown_settings_of_state(&self) -> Settings {
        let mut s = self.state.settings.clone();
        if self.state.mode == Mode::Plan {
            // Plan mode plans the PU-3RPR (sec. 8.3), whatever Explore
            // shows: its own robot, not a change of the settings.
            let st = s.show_builtin(plan::ROBOT);
            if let Some(p) = self.runtime.presenter.playback_pose {
                st.pose = Some(crate::pose::Pose::from(p));
            }
        }
        s
    }

    /// The settings the views and readouts show (see [`Self::refresh`]):
    /// [`State::settings`] with the plan playback's pose in Plan mode.
    pub fn shown_settings(&self) -> &Settings {
        self.derived.shown()
    }

    /// The evaluation of [`Self::shown_settings`].
    pub fn evaluation(&self) -> &Evaluation {
        self.derived.evaluation()
    }

    /// Joints beyond their limits in the drawn pose.
    pub fn faults(&self) -> &Faults {
        self.derived.faults()
    }

    /// The Concepts figure of the current example and sweep phase.
    pub fn concept_figure(&mut self) -> &Result<concepts::Figure, String> {
        let phase = self.animation.concepts_sweep.phase;
        self.derived.figure(&self.state.concepts, phase)
    }

    /// The plot jobs (indices along z and over the map).
    pub fn plot_jobs(&self) -> &plot_jobs::PlotJobs {
        self.derived.jobs()
    }

    /// Compute the plots to the end (tests, exports).
    pub fn finish_plot_jobs(&mut self) {
        self.derived.jobs_mut().finish();
    }

    /// Trajectory planning: the worker, its run, the playback.
    pub fn planning(&self) -> &plan::Planning {
        &self.planning
    }

    /// Trajectory planning, to drive.
    pub fn planning_mut(&mut self) -> &mut plan::Planning {
        &mut self.planning
    }

    /// The worker client the plans and the atlas start their tasks
    /// through (the browser gives it Web Workers).
    pub fn worker(&self) -> &worker_client::SharedClient {
        &self.worker
    }

    /// The design atlas's run, to drive.
    pub fn atlas_mut(&mut self) -> &mut atlas::AtlasRun {
        &mut self.atlas
    }

    /// The design atlas's run.
    pub fn atlas(&self) -> &atlas::AtlasRun {
        &self.atlas
    }

    /// Where exports go from now on (the browser's downloads, a folder).
    pub fn set_host(&mut self, host: Box<dyn export::Host>) {
        self.runtime.share.host = host;
    }

    /// Called at the end of every frame (the web crate answers the page's
    /// status queries from it).
    pub fn set_frame_hook(&mut self, hook: FrameHook) {
        self.runtime.harness.frame_hook = Some(hook);
    }

    /// Print no wall-clock times (frame time, a plan's run time), so that
    /// two renders of the same state are the same picture (snapshot tests).
    pub fn set_stable_text(&mut self, stable: bool) {
        self.runtime.harness.stable_text = stable;
    }

    /// Whether wall-clock times are left out of the text.
    pub fn stable_text(&self) -> bool {
        self.runtime.harness.stable_text
    }

    /// Screen rectangles (points) of widgets that scripts and tests look
    /// for: `"slider z"` (one per pose coordinate), `"Run"`, `"heat map"`.
    /// Refilled as the widgets are drawn; published by
    /// [`status_json`](Self::status_json).
    pub fn landmarks(&self) -> &std::collections::BTreeMap<String, egui::Rect> {
        &self.runtime.harness.landmarks
    }

    /// What a loaded state had that was replaced (its cameras), in words.
    pub fn notice(&self) -> Option<&str> {
        self.runtime.presenter.notice.as_deref()
    }

    /// The last export's outcome, in words.
    pub fn export_message(&self) -> Option<&str> {
        self.runtime.share.export_message.as_deref()
    }

    /// Frame statistics.
    pub fn stats(&self) -> &FrameStats {
        &self.runtime.harness.stats
    }

    /// Where a 3D view was last drawn (points).
    pub fn view_rect(&self, which: View) -> Option<egui::Rect> {
        self.runtime.layout.view_rects[which as usize]
    }

    /// Whether the 3D views render (a wgpu device is present).
    pub fn has_gpu(&self) -> bool {
        self.runtime.device.gpu.is_some()
    }

    /// Save text through the platform and remember the outcome.
    pub fn save_text(&mut self, name: &str, mime: &str, text: &str) {
        let outcome = self.runtime.share.host.save(name, mime, text.as_bytes());
        self.runtime.share.export_message = Some(outcome.unwrap_or_else(|e| format!("⚠ {e}")));
    }

    /// Advance the animations by `dt` seconds; repaint while one plays.
    fn animate(&mut self, ctx: &egui::Context, dt: f64) {
        let a = &mut self.animation;
        let c = &self.state.concepts;
        if self.state.mode == Mode::Concepts
            && c.example == concepts::Example::Mixed
            && c.sweep
            && a.concepts_sweep.playing
        {
            a.concepts_sweep.phase = (a.concepts_sweep.phase + dt / 12.0).rem_euclid(1.0);
            ctx.request_repaint();
        }
        if self.state.mode != Mode::Concepts
            && self.state.settings.display.sweep
            && a.velocity_sweep.playing
        {
            a.velocity_sweep.phase = (a.velocity_sweep.phase + dt / 20.0).rem_euclid(1.0);
            ctx.request_repaint();
        }
        self.atlas.poll();
        // Steps in the frame need frames; a worker calls for a frame with
        // its news (the page, for progress, at most four a second:
        // web/src/lib.rs), and this is only a safety net for it.
        if self.atlas.steps_in_frame() {
            ctx.request_repaint_after(Duration::from_millis(50));
        } else if self.atlas.is_running() {
            ctx.request_repaint_after(Duration::from_millis(250));
        }
        self.planning.poll();
        if self.planning.is_active() {
            // The worker asks for a repaint with each batch; this keeps the
            // in-frame fallback going too.
            ctx.request_repaint_after(Duration::from_millis(30));
        }
        self.runtime.presenter.playback_pose = None;
        if self.state.mode == Mode::Plan {
            if self.planning.playback.playing {
                ctx.request_repaint();
            }
            self.runtime.presenter.playback_pose = self.planning.advance(dt);
        }
    }
}

impl ManipulabApp {
    /// Keep egui's zoom and the state's UI scale together: a scale set in
    /// the state (the top bar, a loaded state) goes to egui; a zoom egui
    /// made (Ctrl +/−, Ctrl 0) goes to the state, so that it persists.
    fn sync_zoom(&mut self, ctx: &egui::Context) {
        // In the browser eframe leaves Ctrl +/−/0 to the page's own zoom
        // (`zoom_with_keyboard` off), which scales the page, not the app's
        // UI scale the key map and the tooltip promise: the app takes them
        // (the page keeps the browser from zooming as well, index.html).
        if !ctx.options(|o| o.zoom_with_keyboard) {
            use egui::gui_zoom::kb_shortcuts as kb;
            if ctx.input_mut(|i| i.consume_shortcut(&kb::ZOOM_RESET)) {
                ctx.set_zoom_factor(1.0);
            }
            if ctx.input_mut(|i| {
                i.consume_shortcut(&kb::ZOOM_IN) || i.consume_shortcut(&kb::ZOOM_IN_SECONDARY)
            }) {
                egui::gui_zoom::zoom_in(ctx);
            }
            if ctx.input_mut(|i| i.consume_shortcut(&kb::ZOOM_OUT)) {
                egui::gui_zoom::zoom_out(ctx);
            }
        }
        let want = self.state.ui_scale.repaired();
        self.state.ui_scale = want;
        let now = ctx.zoom_factor();
        match self.runtime.presenter.applied_zoom {
            Some(applied) if (now - applied).abs() > 1e-4 => {
                let z = UiScale(now).repaired();
                self.state.ui_scale = z;
                self.runtime.presenter.applied_zoom = Some(z.0);
                if (z.0 - now).abs() > 1e-4 {
                    ctx.set_zoom_factor(z.0);
                }
            }
            Some(applied) if (want.0 - applied).abs() <= 1e-4 => {}
            _ => {
                ctx.set_zoom_factor(want.0);
                self.runtime.presenter.applied_zoom = Some(want.0);
            }
        }
    }
}

impl eframe::App for ManipulabApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        self.runtime.layout.paint_background = false;
        self.show(ui, frame.wgpu_render_state());
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        // JSON, as the links: one serde format of the state in the bundle;
        // the files' texts in the store beside it.
        storage.set_string(STORAGE_KEY, self.saved_state_json());
    }

    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        // The panels draw no fill of their own (see `show`): the clear
        // colour is their background.
        visuals.panel_fill.to_normalized_gamma_f32()
    }
}

/// The panels' frame without its fill: the window's clear colour (the
/// same `panel_fill`, [`eframe::App::clear_color`]) is their background, so
/// no pixel of it is painted twice. On a software rasteriser each layer of
/// fill costs as much as the rest of a frame (docs/PERFORMANCE.md, *Frame
/// cost on a software rasteriser*).
fn unfilled(frame: egui::Frame) -> egui::Frame {
    frame.fill(egui::Color32::TRANSPARENT)
}

impl ManipulabApp {
    /// One frame of the whole window: `ui` is the window's root, `rs` draws
    /// the 3D views (without it they show a note). eframe calls this
    /// through [`eframe::App::ui`]; the UI tests call it directly.
    pub fn show(&mut self, ui: &mut egui::Ui, rs: Option<&egui_wgpu::RenderState>) {
        let start = Instant::now();
        self.runtime.harness.stats.start(start);
        let mut sections = Sections::new(
            self.runtime.harness.first_frames.len() < FIRST_FRAMES,
            start,
        );
        let ctx = ui.ctx().clone();
        self.runtime.layout.screen_width = ctx.content_rect().width();
        self.runtime.layout.screen_height = ctx.content_rect().height();
        self.runtime.harness.landmarks.clear();
        let now = ui.input(|i| i.time);
        let dt = self
            .runtime
            .presenter
            .last_time
            .map_or(0.0, |t| (now - t).clamp(0.0, 0.1));
        self.runtime.presenter.last_time = Some(now);
        self.sync_zoom(&ctx);
        if self.runtime.presenter.applied_theme != Some(self.state.theme) {
            ctx.set_theme(self.state.theme.preference());
            a11y::install_style(&ctx);
            self.runtime.presenter.applied_theme = Some(self.state.theme);
        }
        let reduced = self.reduced_motion();
        if self.runtime.presenter.applied_motion != Some(reduced) {
            if reduced {
                self.animation.velocity_sweep.playing = false;
                self.animation.concepts_sweep.playing = false;
            }
            self.runtime.presenter.applied_motion = Some(reduced);
        }
        self.take_dropped_files(&ctx);
        self.presenter_keys(&ctx);
        self.enter_tour_step(&ctx);
        self.animate(&ctx, dt);
        self.take_screenshot(&ctx);
        sections.mark("input");
        self.refresh();
        sections.mark("evaluation");

        let style = ui.style().clone();
        if self.runtime.layout.paint_background {
            ui.painter()
                .rect_filled(ctx.content_rect(), 0.0, style.visuals.panel_fill);
        }
        let side = unfilled(egui::Frame::side_top_panel(&style));
        egui::Panel::top("top")
            .frame(side)
            .show(ui, |ui| top_bar::top_bar(self, ui));
        sections.mark("top bar");
        if self.runtime.presenter.tour.is_some() {
            egui::Panel::top("tour")
                .frame(side)
                .show(ui, |ui| self.tour_panel(ui));
        }
        let below = ui.available_rect_before_wrap();
        self.runtime.layout.below_top_bar = Some(below.top());
        // The notice floats over the views, under the bars: a notice that
        // comes (a lost GPU, a link) moves no control from under the
        // pointer, as a panel pushing the layout down did.
        if self.runtime.presenter.notice.is_some() {
            let width = (below.width() - 24.0).clamp(120.0, 900.0);
            egui::Area::new(egui::Id::unique("notice"))
                .order(egui::Order::Foreground)
                .fixed_pos(egui::pos2(
                    below.center().x - 0.5 * width,
                    below.top() + 6.0,
                ))
                .show(&ctx, |ui| {
                    ui.set_width(width);
                    egui::Frame::popup(&style).show(ui, |ui| {
                        ui.horizontal_wrapped(|ui| {
                            if let Some(n) = &self.runtime.presenter.notice {
                                ui.colored_label(ui.visuals().error_fg_color, n);
                            }
                            if ui.small_button("Dismiss").clicked() {
                                self.runtime.presenter.notice = None;
                            }
                        });
                    });
                });
        }
        // Stacked plots have panels of their own ids, so that each layout
        // keeps its own size: taller where the plots stack.
        let stack = self.plots_stack();
        let stacked_height = 0.4 * ctx.content_rect().height();
        let short = self.is_short();
        let plots_central = short && self.runtime.layout.plots_shown;
        if self.state.mode == Mode::Plan && !short {
            // Full width: five plots side by side, or stacked.
            egui::Panel::bottom(if stack {
                "plan-plots-stacked"
            } else {
                "plan-plots"
            })
            .frame(side)
            .resizable(true)
            .default_size(if stack { stacked_height } else { 280.0 })
            .show(ui, |ui| plan::plots(self, ui));
        }
        let narrow = self.is_narrow();
        if !narrow {
            // The readouts show what the controls just set.
            for (panel, which) in [
                (
                    egui::Panel::left("controls").default_size(270.0),
                    Side::Controls,
                ),
                (
                    egui::Panel::right("readouts").default_size(290.0),
                    Side::Readouts,
                ),
            ] {
                panel.frame(side).resizable(true).show(ui, |ui| {
                    egui::ScrollArea::vertical().show(ui, |ui| self.side_content(ui, which));
                });
                self.refresh();
            }
        }
        sections.mark("side panels");
        // The index plots are hidden while planning: their jobs wait.
        let working = self.state.mode == Mode::Explore
            && self.derived.jobs_mut().advance(Duration::from_millis(3));
        if working {
            ctx.request_repaint();
        }
        if self.state.mode == Mode::Explore && !short {
            egui::Panel::bottom(if stack { "plots-stacked" } else { "plots" })
                .frame(side)
                .resizable(true)
                .default_size(if stack { stacked_height } else { 260.0 })
                .show(ui, |ui| explore::plots(self, ui));
        }
        sections.mark("plots");
        egui::CentralPanel::default()
            .frame(unfilled(egui::Frame::central_panel(&style)))
            .show(ui, |ui| {
                if self.state.mode == Mode::Concepts {
                    concepts::view(self, ui);
                    return;
                }
                if plots_central {
                    match self.state.mode {
                        Mode::Plan => plan::plots(self, ui),
                        _ => explore::plots(self, ui),
                    }
                    return;
                }
                let w = ui.available_width();
                let h = ui.available_height();
                // Side by side, or one above the other where the space is
                // taller than wide (a tablet in portrait, a phone).
                if w >= h {
                    ui.horizontal(|ui| {
                        ui.spacing_mut().item_spacing.x = 4.0;
                        let half = egui::vec2((w - 4.0) / 2.0, h);
                        ui.allocate_ui(half, |ui| self.view_3d(ui, View::Robot, rs));
                        ui.allocate_ui(half, |ui| self.view_3d(ui, View::Velocity, rs));
                    });
                } else {
                    ui.vertical(|ui| {
                        ui.spacing_mut().item_spacing.y = 4.0;
                        let half = egui::vec2(w, (h - 4.0) / 2.0);
                        ui.allocate_ui(half, |ui| self.view_3d(ui, View::Robot, rs));
                        ui.allocate_ui(half, |ui| self.view_3d(ui, View::Velocity, rs));
                    });
                }
            });
        sections.mark("views");
        if narrow {
            self.drawers(&ctx);
        }
        help::window(self, &ctx);
        if self.state.mode == Mode::Explore {
            atlas::window(self, &ctx);
            mechanism_file::editor(self, &ctx);
        }

        let submit = self
            .runtime
            .device
            .gpu
            .as_ref()
            .map_or(0.0, |g| g.renderer.take_submit_ms());
        self.runtime
            .harness
            .stats
            .push(start.elapsed().as_secs_f64() * 1e3, submit);
        a11y::focus_ring(&ctx);
        sections.mark("windows");
        if sections.on {
            self.runtime.harness.first_frames.push(sections.spent);
        }
        self.exit_when_measured(&ctx);
        if let Some(mut hook) = self.runtime.harness.frame_hook.take() {
            hook(self);
            self.runtime.harness.frame_hook = Some(hook);
        }
        self.share(now, &ctx);
    }

    /// Publish the state for sharing (the page's URL) when it changed, at
    /// most twice a second (browsers throttle URL updates that come faster).
    /// A frame too soon after the last publication asks for one when the
    /// half second is over, so that an app gone idle still publishes its
    /// last change (the link followed a tour step only once something else
    /// drew a frame).
    fn share(&mut self, now: f64, ctx: &egui::Context) {
        let files = &self.state.settings.files;
        let known = &self.runtime.share.left_out_of;
        if files.len() != known.len() || files.iter().zip(known).any(|(f, t)| !f.text.same(t)) {
            self.runtime.share.left_out = persist::link_json(&self.state).1;
            self.runtime.share.left_out_of = files.iter().map(|f| f.text.clone()).collect();
            ctx.request_repaint();
        }
        let since = now - self.runtime.share.shared_at;
        if since < 0.5 {
            ctx.request_repaint_after(Duration::from_secs_f64((0.5 - since).max(0.0)));
            return;
        }
        self.runtime.share.shared_at = now;
        // In a tour the link names the step (`#tour=N`), so that a slide
        // can link to it.
        let step = self.tour().map(|(_, k)| k + 1);
        if step.is_some() {
            if step != self.runtime.share.shared_tour {
                self.runtime.share.host.share_tour_step(step.unwrap_or(1));
                self.runtime.share.shared_tour = step;
                self.runtime.share.shared.clear();
            }
            return;
        }
        self.runtime.share.shared_tour = None;
        // The link (small files carried, the others named) and, where the
        // host keeps it (the browser's localStorage), the saved state: both
        // small whatever the files' sizes, and reading no text but the
        // carried ones.
        let (link, left_out) = persist::link_json(&self.state);
        self.runtime.share.left_out = left_out;
        let saved = if self.runtime.share.host.shares_links() {
            self.saved_state_json()
        } else {
            String::new()
        };
        if link != self.runtime.share.shared || saved != self.runtime.share.saved {
            self.runtime.share.host.share_state(&link, &saved);
            self.runtime.share.shared = link;
            self.runtime.share.saved = saved;
        }
    }

    /// The state as it is saved: each file's text in the store (written
    /// once) and named by its id; carried where there is no store or the
    /// store refused it (said once in the notice).
    pub fn saved_state_json(&mut self) -> String {
        let share = &mut self.runtime.share;
        let Some(store) = share.store.as_deref_mut() else {
            return persist::state_json(&self.state, |_, _| true);
        };
        let fresh: Vec<&model::FileText> = self
            .state
            .settings
            .files
            .iter()
            .map(|f| &f.text)
            .filter(|t| !share.stored.contains(&t.id()) && !share.refused.contains(&t.id()))
            .collect();
        let mut lines = Vec::new();
        if !fresh.is_empty() {
            let (kept, failed) = persist::keep_texts(store, &fresh);
            if share.stored.len() + kept.len() > persist::MAX_STORED {
                share.stored.clear();
            }
            share.stored.extend(kept);
            for (id, e) in failed {
                if let Some(f) = self.state.settings.files.iter().find(|f| f.text.id() == id) {
                    lines.push(format!(
                        "⚠ {} could not be stored ({e}); the saved state carries its text",
                        f.name
                    ));
                }
                if share.refused.len() >= persist::MAX_STORED {
                    share.refused.remove(0);
                }
                share.refused.push(id);
            }
        }
        let refused = &share.refused;
        let json = persist::state_json(&self.state, |_, t| refused.contains(&t.id()));
        for l in lines {
            self.add_notice(&l);
        }
        json
    }

    /// The files the link leaves out (too big for it), with the characters
    /// each would take.
    pub fn link_leaves_out(&self) -> &[(usize, usize)] {
        &self.runtime.share.left_out
    }

    /// Whether the window is narrower than [`NARROW_WIDTH`]: the side
    /// panels are drawers and the plots stack.
    pub fn is_narrow(&self) -> bool {
        self.runtime.layout.screen_width < NARROW_WIDTH
    }

    /// Whether the window is shorter than [`SHORT_HEIGHT`]: the plots
    /// take the views' place on demand.
    pub fn is_short(&self) -> bool {
        self.runtime.layout.screen_height > 0.0 && self.runtime.layout.screen_height < SHORT_HEIGHT
    }

    /// Whether the plots stack (narrower than [`STACK_WIDTH`]).
    pub fn plots_stack(&self) -> bool {
        self.runtime.layout.screen_width < STACK_WIDTH
    }

    /// A side panel's content (in its panel, or in its drawer).
    fn side_content(&mut self, ui: &mut egui::Ui, side: Side) {
        match (side, self.state.mode) {
            (Side::Controls, Mode::Concepts) => concepts::controls(self, ui),
            (Side::Controls, Mode::Explore) => explore::controls(self, ui),
            (Side::Controls, Mode::Plan) => plan::controls(self, ui),
            (Side::Readouts, Mode::Concepts) => concepts::readouts(self, ui),
            (Side::Readouts, Mode::Explore) => explore::readouts(self, ui),
            (Side::Readouts, Mode::Plan) => plan::readouts(self, ui),
        }
    }

    /// A narrow window's open drawers: the side panels over the views,
    /// below the top bar, as wide as fits.
    fn drawers(&mut self, ctx: &egui::Context) {
        let screen = ctx.content_rect();
        let top = self.runtime.layout.below_top_bar.unwrap_or(screen.top());
        for side in [Side::Controls, Side::Readouts] {
            if !self.runtime.layout.drawers[side as usize] {
                continue;
            }
            let w = (screen.width() - 24.0).clamp(120.0, 320.0);
            let h = (screen.bottom() - top - 12.0).max(60.0);
            let (align, name) = match side {
                Side::Controls => (egui::Align2::LEFT_TOP, "controls drawer"),
                Side::Readouts => (egui::Align2::RIGHT_TOP, "readouts drawer"),
            };
            let shown = egui::Area::new(egui::Id::unique(name))
                .movable(false)
                .order(egui::Order::Foreground)
                .anchor(align, egui::vec2(0.0, top - screen.top()))
                // Over the plots too, not only the central panel.
                .constrain_to(screen)
                .show(ctx, |ui| {
                    egui::Frame::popup(ui.style()).show(ui, |ui| {
                        ui.set_width(w);
                        egui::ScrollArea::vertical()
                            .max_height(h)
                            .min_scrolled_height(h)
                            .auto_shrink([false, true])
                            .show(ui, |ui| self.side_content(ui, side));
                    });
                });
            self.runtime
                .harness
                .landmarks
                .insert(name.into(), shown.response.rect);
        }
    }

    /// The last link published for sharing (JSON), if any.
    pub fn shared_state(&self) -> &str {
        &self.runtime.share.shared
    }

    /// The state now, as JSON, every file's text carried (a settings
    /// file's form).
    pub fn state_json(&self) -> String {
        serde_json::to_string(&self.state).unwrap_or_default()
    }
}

/// Open the desktop app, starting from `initial` settings when given
/// (else from the saved state), and giving `tour` from its step (0-based)
/// when given.
///
/// # Errors
/// When no window or GPU context can be created.
#[cfg(not(target_arch = "wasm32"))]
pub fn run_native(
    initial: Option<State>,
    tour: Option<(tour::Tour, usize)>,
    mechanism: Option<(String, String)>,
) -> eframe::Result {
    let mut options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("manipulab")
            .with_inner_size([1280.0, 800.0])
            .with_min_inner_size([800.0, 500.0]),
        ..Default::default()
    };
    if capture::exit_after_from_env().is_some() {
        // Measuring: draw as fast as frames can be made, not at the
        // display's (or Xvfb's emulated) refresh.
        options.wgpu_options.surface.present_mode = egui_wgpu::wgpu::PresentMode::AutoNoVsync;
    }
    // eframe's own storage (`app.ron`, where it would put it), with the
    // files' texts beside it; a saved state that cannot be read is kept
    // aside before eframe reads it, so that the next save does not
    // overwrite it.
    let storage = eframe::storage_dir("manipulab");
    let mut kept_aside = None;
    if let Some(dir) = &storage {
        let ron = dir.join("app.ron");
        kept_aside = persist::keep_unreadable_aside(&ron);
        options.persistence_path = Some(ron);
    }
    eframe::run_native(
        "manipulab",
        options,
        Box::new(|cc| {
            let store: Option<Box<dyn persist::TextStore>> = match storage {
                Some(d) => Some(Box::new(persist::DirStore::beside(&d))),
                None => None,
            };
            let mut app = ManipulabApp::new(cc, store);
            if let Some(p) = initial {
                app.apply_state(p);
            }
            if let Some(n) = kept_aside {
                app.add_notice(&n);
            }
            if let Some((name, text)) = mechanism {
                let _ = app.open_mechanism(&name, &text);
            }
            if let Some((t, step)) = tour {
                app.start_tour(t, step);
            }
            Ok(Box::new(app))
        }),
    )
}
