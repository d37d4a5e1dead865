//! The interactive app (eframe + wgpu): both mechanisms and their velocity
//! polytopes in 3D, the paper's indices beside the conventional ones, and
//! plots along z and over the workspace. Native and in the browser.
//!
//! Layout follows DESIGN §5: controls on the left, the robot and velocity
//! views in the centre, readouts on the right, plots below the views. The
//! science stays in the core: this module only calls it and draws.

pub mod camera;
pub mod concepts;
pub mod draw;
pub mod export;
pub mod jobs;
pub mod model;
pub mod panels;
pub mod plan;
pub mod render;
pub mod scene;

use serde::{Deserialize, Serialize};
use web_time::{Duration, Instant};

use crate::planning::PlanSpec;
use camera::OrbitCamera;
use draw::Faults;
use model::{Evaluation, RobotKind, Settings};
use render::{Renderer3d, ViewTarget};
use scene::Scene;

/// A state from JSON: either the whole persisted state (`{"settings": …,
/// "mode": …, "plan": …}`, what the browser puts in a shared link) or just
/// the settings object.
///
/// # Errors
/// Not JSON, or neither shape.
pub fn parse_state(text: &str) -> Result<Persisted, String> {
    let v: serde_json::Value = serde_json::from_str(text).map_err(|e| e.to_string())?;
    let whole = [
        "settings",
        "mode",
        "plan",
        "robot_camera",
        "velocity_camera",
    ]
    .iter()
    .any(|k| v.get(k).is_some());
    if whole {
        serde_json::from_value(v).map_err(|e| e.to_string())
    } else {
        let settings: Settings = serde_json::from_value(v).map_err(|e| e.to_string())?;
        Ok(Persisted {
            settings,
            ..Persisted::default()
        })
    }
}

/// Key of the persisted state in eframe's storage.
const STORAGE_KEY: &str = "manipulab-v1";

/// What survives a restart.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Persisted {
    /// All settings.
    pub settings: Settings,
    /// Robot-view camera.
    pub robot_camera: Option<OrbitCamera>,
    /// Velocity-view camera.
    pub velocity_camera: Option<OrbitCamera>,
    /// Explore or plan.
    pub mode: Mode,
    /// The planning setup.
    pub plan: PlanSpec,
    /// The Concepts view's example and its settings.
    pub concepts: concepts::ConceptSettings,
}

/// The app's modes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Mode {
    /// The planar examples of the paper's sec. 3 (Fig. 1–2).
    Concepts,
    /// Both mechanisms, their polytopes and indices.
    #[default]
    Explore,
    /// The PU-3RPR's trajectory planning (DP, GA-DP).
    Plan,
}

/// Called with the app at the end of every frame.
pub type FrameHook = Box<dyn FnMut(&ManipulabApp)>;

/// A screenshot that has arrived, with the view it was taken for.
type Shot = std::sync::Arc<std::sync::Mutex<Option<(Capture, std::sync::Arc<egui::ColorImage>)>>>;

/// What a screenshot is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Capture {
    /// A 3D view's PNG export (the frame cropped to the view).
    View(View),
    /// The whole window, saved at exit (`MANIPULAB_SCREENSHOT`).
    Window,
}

struct Gpu {
    /// The adapter: backend and name, e.g. `Vulkan: llvmpipe (…)`.
    adapter: String,
    renderer: Renderer3d,
    robot: Option<ViewTarget>,
    velocity: Option<ViewTarget>,
}

/// Median CPU time of recent frames.
#[derive(Clone, Debug, Default)]
pub struct FrameStats {
    recent: Vec<f64>,
    render: Vec<f64>,
    frames: u64,
    render_this_frame: f64,
    submit: Vec<f64>,
    interval: Vec<f64>,
    last_start: Option<Instant>,
}

impl FrameStats {
    /// A frame starts: the interval since the last one.
    fn start(&mut self, now: Instant) {
        if let Some(last) = self.last_start.replace(now) {
            if self.interval.len() == 120 {
                self.interval.remove(0);
            }
            self.interval.push((now - last).as_secs_f64() * 1e3);
        }
    }

    /// Median wall time between frames, ms (includes waiting for events
    /// or the display).
    pub fn median_interval_ms(&self) -> Option<f64> {
        Self::median(&self.interval)
    }

    fn push(&mut self, ms: f64, submit_ms: f64) {
        if self.recent.len() == 120 {
            self.recent.remove(0);
            self.render.remove(0);
            self.submit.remove(0);
        }
        self.submit.push(submit_ms);
        self.recent.push(ms);
        self.render.push(self.render_this_frame);
        self.render_this_frame = 0.0;
        self.frames += 1;
    }

    fn median(v: &[f64]) -> Option<f64> {
        if v.is_empty() {
            return None;
        }
        let mut v = v.to_vec();
        v.sort_by(f64::total_cmp);
        Some(v[v.len() / 2])
    }

    /// Median CPU time of the last (up to) 120 frames' `ui` calls, ms.
    pub fn median_ms(&self) -> Option<f64> {
        Self::median(&self.recent)
    }

    /// Median of the part spent encoding and submitting the 3D views, ms
    /// (with a software rasteriser this includes its wait).
    pub fn median_render_ms(&self) -> Option<f64> {
        Self::median(&self.render)
    }

    /// Median of the part spent in `queue.submit`, ms (the software
    /// rasteriser's work on a machine without a GPU).
    pub fn median_submit_ms(&self) -> Option<f64> {
        Self::median(&self.submit)
    }

    /// Median CPU time of the app's own work (all but `queue.submit`), ms.
    pub fn median_app_ms(&self) -> Option<f64> {
        let v: Vec<f64> = self
            .recent
            .iter()
            .zip(&self.submit)
            .map(|(a, b)| a - b)
            .collect();
        Self::median(&v)
    }

    /// Frames drawn so far.
    pub fn frames(&self) -> u64 {
        self.frames
    }
}

/// The heat map's texture: the job revision and index it shows, and the
/// value range of its colour scale.
type MapTexture = ((u64, model::PlotIndex), egui::TextureHandle, (f64, f64));

/// The app.
pub struct ManipulabApp {
    /// Everything the user sets.
    pub settings: Settings,
    evaluated: Option<Settings>,
    /// The evaluation of `settings`.
    pub evaluation: Evaluation,
    robot_scene: Scene,
    /// Bumped whenever a scene is rebuilt (the renderer re-uploads then).
    scene_generation: u64,
    /// Joints beyond their limits in the drawn pose.
    pub faults: Faults,
    velocity_scene: Scene,
    /// Robot-view camera.
    pub robot_camera: OrbitCamera,
    /// Velocity-view camera.
    pub velocity_camera: OrbitCamera,
    framed: Option<(RobotKind, f32)>,
    /// Plot jobs.
    pub jobs: jobs::Jobs,
    map_texture: Option<MapTexture>,
    gpu: Option<Gpu>,
    /// CPU time per frame.
    pub stats: FrameStats,
    /// Where the velocity view was drawn last frame (points).
    pub velocity_rect: Option<egui::Rect>,
    exit_after: Option<u64>,
    last_time: Option<f64>,
    /// Explore or plan.
    pub mode: Mode,
    /// The Concepts view's settings.
    pub concepts: concepts::ConceptSettings,
    /// Trajectory planning.
    pub planning: plan::Planning,
    /// Where exports go.
    pub platform: Box<dyn export::Platform>,
    /// Where each 3D view was drawn last frame (points).
    view_rects: [Option<egui::Rect>; 2],
    shot: Shot,
    shot_requested: Option<f64>,
    shared: String,
    shared_at: f64,
    screen_width: f32,
    /// The last export's outcome, in words.
    pub export_message: Option<String>,
    /// Called at the end of every frame (the web crate publishes
    /// [`status_json`](Self::status_json) for the page's scripts).
    pub frame_hook: Option<FrameHook>,
    /// Screen rectangles (points) of widgets that scripts and tests look
    /// for: `"slider z"` (one per pose coordinate), `"Run"`, `"heat map"`.
    /// Refilled as the widgets are drawn; published by
    /// [`status_json`](Self::status_json).
    pub landmarks: std::collections::BTreeMap<String, egui::Rect>,
    /// Print no wall-clock times (frame time, a plan's run time), so that
    /// two renders of the same state are the same picture (snapshot tests).
    pub stable_text: bool,
    /// `MANIPULAB_SCREENSHOT`: save the whole window as this PNG before
    /// closing at `MANIPULAB_EXIT_AFTER_FRAMES` (native only).
    exit_screenshot: Option<std::path::PathBuf>,
    /// The closing line is printed and the window asked to close.
    exit_announced: bool,
}

/// Background of the 3D views (linear RGB, the clear colour), dark and
/// light theme.
pub const VIEW_BACKGROUND: [[f64; 3]; 2] = [[0.02, 0.022, 0.03], [0.93, 0.94, 0.96]];

impl ManipulabApp {
    /// Create the app, restoring the persisted state when there is one.
    pub fn new(cc: &eframe::CreationContext<'_>) -> Self {
        let persisted: Persisted = cc
            .storage
            .and_then(|s| eframe::get_value(s, STORAGE_KEY))
            .unwrap_or_default();
        install_fonts(&cc.egui_ctx);
        Self::with_render_state(persisted, cc.wgpu_render_state.as_ref())
    }

    /// The app at a state, drawing its 3D views with `rs` when there is
    /// one. Its fonts go into the context separately ([`install_fonts`]);
    /// [`ManipulabApp::new`] does both, for eframe.
    pub fn with_render_state(persisted: Persisted, rs: Option<&egui_wgpu::RenderState>) -> Self {
        let mut app = Self::with_state(persisted);
        app.gpu = rs.map(|rs| Gpu {
            adapter: {
                let i = rs.adapter.get_info();
                format!("{:?}: {}", i.backend, i.name)
            },
            renderer: Renderer3d::new(rs),
            robot: None,
            velocity: None,
        });
        app.exit_after = exit_after_from_env();
        #[cfg(not(target_arch = "wasm32"))]
        if app.exit_after.is_some() {
            app.exit_screenshot = std::env::var_os("MANIPULAB_SCREENSHOT").map(Into::into);
        }
        app
    }

    /// The app without a GPU (its 3D views show a note), from a state.
    pub fn with_state(p: Persisted) -> Self {
        let mut app = Self {
            settings: p.settings,
            evaluated: None,
            evaluation: Settings::default().evaluate(),
            robot_scene: Scene::default(),
            scene_generation: 0,
            faults: Faults::default(),
            velocity_scene: Scene::default(),
            robot_camera: p.robot_camera.unwrap_or_default(),
            velocity_camera: p
                .velocity_camera
                .unwrap_or_else(|| OrbitCamera::new([0.0; 3], 1.0, 0.7, 0.4)),
            framed: None,
            jobs: jobs::Jobs::default(),
            map_texture: None,
            gpu: None,
            stats: FrameStats::default(),
            velocity_rect: None,
            exit_after: None,
            last_time: None,
            mode: p.mode,
            concepts: p.concepts,
            planning: plan::Planning::new(p.plan),
            platform: export::default_platform(),
            view_rects: [None; 2],
            shot: Shot::default(),
            shot_requested: None,
            shared: String::new(),
            shared_at: f64::NEG_INFINITY,
            screen_width: 0.0,
            export_message: None,
            frame_hook: None,
            landmarks: std::collections::BTreeMap::new(),
            stable_text: false,
            exit_screenshot: None,
            exit_announced: false,
        };
        app.refresh();
        if p.velocity_camera.is_some() {
            app.framed = Some((app.settings.robot, app.velocity_radius()));
        }
        app
    }

    /// Take over a saved or shared state (settings, cameras, mode, plan
    /// setup); the GPU, the worker and the platform stay.
    pub fn apply_state(&mut self, p: Persisted) {
        self.settings = p.settings;
        if let Some(c) = p.robot_camera {
            self.robot_camera = c;
        }
        if let Some(c) = p.velocity_camera {
            self.velocity_camera = c;
            self.framed = None;
        }
        self.mode = p.mode;
        self.concepts = p.concepts;
        self.planning.spec = p.plan;
        self.refresh();
        if p.velocity_camera.is_some() {
            self.framed = Some((self.settings.robot, self.velocity_radius()));
        }
    }

    /// What a script (or a test) may ask about the running app, as JSON:
    /// mode, robot, pose, the index readouts (or the message), the plan's
    /// status and progress, and the frame statistics.
    pub fn status_json(&self) -> String {
        let readout = match &self.evaluation.readout {
            Ok(r) => serde_json::json!({
                "m": r.indices.summary.volume,
                "mu_min": r.indices.summary.mu_min,
                "dexterity": r.indices.summary.dexterity,
                "yoshikawa": r.indices.yoshikawa,
                "inv_condition": r.indices.inv_condition,
            }),
            Err(msg) => serde_json::json!({ "error": msg }),
        };
        let run = &self.planning.run;
        let plans: Vec<_> = run
            .plans
            .iter()
            .map(|p| serde_json::json!({"method": p.method, "cost": p.cost, "steps": p.steps}))
            .collect();
        serde_json::json!({
            "mode": self.mode,
            "robot": self.settings.robot,
            "pose": self.settings.pose(),
            "readout": readout,
            "plan": {
                "status": plan::status_text(&self.planning),
                "backend": self.planning.backend_name(),
                "events": run.events,
                "ga_steps": run.ga.points.len(),
                "dp_steps": run.dp.points.len(),
                "plans": plans,
                "errors": run.errors,
            },
            "concepts": (self.mode == Mode::Concepts)
                .then(|| self.concepts.figure().ok())
                .flatten()
                .map(|f| {
                let s = f.indices.summary;
                serde_json::json!({
                    "example": self.concepts.example,
                    "m": s.volume,
                    "mu_min": s.mu_min,
                    "mu_max": s.mu_max,
                    "dexterity": s.dexterity,
                    "inv_condition": f.indices.inv_condition,
                })
            }),
            "renderer": self.gpu.as_ref().map(|g| g.adapter.clone()),
            "export_message": self.export_message,
            "widgets": self
                .landmarks
                .iter()
                .map(|(k, r)| (k.clone(), serde_json::json!([r.min.x, r.min.y, r.max.x, r.max.y])))
                .collect::<serde_json::Map<_, _>>(),
            "frames": self.stats.frames(),
            "median_frame_ms": self.stats.median_ms(),
            "median_app_ms": self.stats.median_app_ms(),
            "median_interval_ms": self.stats.median_interval_ms(),
        })
        .to_string()
    }

    /// Where a 3D view was last drawn (points).
    pub fn view_rect(&self, which: View) -> Option<egui::Rect> {
        self.view_rects[which as usize]
    }

    /// Whether the 3D views render (a wgpu device is present).
    pub fn has_gpu(&self) -> bool {
        self.gpu.is_some()
    }

    /// Restore every default (settings and cameras).
    pub fn reset(&mut self) {
        self.planning.reset_run();
        let mut planning = std::mem::take(&mut self.planning);
        planning.spec = PlanSpec::default();
        *self = Self {
            gpu: self.gpu.take(),
            exit_after: self.exit_after,
            platform: std::mem::replace(&mut self.platform, Box::new(export::Nowhere)),
            frame_hook: self.frame_hook.take(),
            planning,
            ..Self::with_state(Persisted::default())
        };
    }

    fn velocity_radius(&self) -> f32 {
        self.velocity_scene.bounds().map_or(1.0, |(_, r)| r)
    }

    /// Re-evaluate after a change of settings; cheap when nothing changed.
    pub fn refresh(&mut self) {
        if self.evaluated.as_ref() == Some(&self.settings) {
            return;
        }
        let s = &self.settings;
        let geometry_changed = self.evaluated.as_ref().is_none_or(|e| {
            let mut a = e.clone();
            a.display = s.display.clone();
            a != *s
        });
        if geometry_changed {
            self.evaluation = s.evaluate();
            let (scene, faults) = draw::robot_scene(s);
            self.robot_scene = scene;
            self.faults = faults;
        } else if s.display.consistent
            && self
                .evaluation
                .velocity
                .as_ref()
                .is_some_and(|v| v.consistent.is_none())
        {
            self.evaluation = s.evaluate();
        }
        self.scene_generation += 1;
        self.velocity_scene = self
            .evaluation
            .velocity
            .as_ref()
            .map(|v| draw::velocity_scene(v, &s.display))
            .unwrap_or_default();
        self.jobs.sync(s);
        // Frame the velocity view when the robot changes or the polytope
        // outgrows (or shrinks well inside) the view.
        let r = self.velocity_radius();
        let refit = match self.framed {
            None => true,
            Some((robot, r0)) => robot != s.robot || !(0.55..=1.8).contains(&(r / r0)),
        };
        if refit && self.evaluation.velocity.is_some() {
            self.velocity_camera.frame([0.0; 3], r);
            self.framed = Some((s.robot, r));
        }
        self.evaluated = Some(self.settings.clone());
    }

    /// The persisted part of the state.
    pub fn persisted(&self) -> Persisted {
        Persisted {
            settings: self.settings.clone(),
            robot_camera: Some(self.robot_camera),
            velocity_camera: Some(self.velocity_camera),
            mode: self.mode,
            plan: self.planning.spec.clone(),
            concepts: self.concepts.clone(),
        }
    }

    /// Ask for a PNG of a 3D view; it is saved when the frame arrives.
    pub fn request_png(&mut self, ctx: &egui::Context, which: View) {
        self.request_capture(ctx, Capture::View(which));
    }

    fn request_capture(&mut self, ctx: &egui::Context, which: Capture) {
        let slot = std::sync::Arc::clone(&self.shot);
        let repaint = ctx.clone();
        ctx.request_screenshot(move |img| {
            if let Ok(mut s) = slot.lock() {
                *s = Some((which, img));
            }
            repaint.request_repaint();
        });
        self.shot_requested = Some(ctx.input(|i| i.time));
    }

    fn take_screenshot(&mut self, ctx: &egui::Context) {
        let Some((which, img)) = self.shot.lock().ok().and_then(|mut s| s.take()) else {
            // Keep frames coming while the picture is on its way (reading
            // it back may need a few); give up after 10 s with a message.
            if let Some(t0) = self.shot_requested {
                if ctx.input(|i| i.time) - t0 > 10.0 {
                    self.shot_requested = None;
                    self.exit_screenshot = None;
                    self.export_message =
                        Some("⚠ the screenshot for the PNG did not arrive".into());
                } else {
                    ctx.request_repaint_after(Duration::from_millis(50));
                }
            }
            return;
        };
        self.shot_requested = None;
        let which = match which {
            Capture::View(v) => v,
            Capture::Window => {
                let Some(path) = self.exit_screenshot.take() else {
                    return;
                };
                let outcome = write_png(&path, &img);
                self.export_message = Some(outcome.unwrap_or_else(|e| format!("⚠ {e}")));
                return;
            }
        };
        let Some(rect) = self.view_rects[which as usize] else {
            return;
        };
        // The screenshot is in pixels; the rect in points.
        #[allow(clippy::cast_precision_loss)]
        let ppp = img.size[0] as f32 / self.screen_width.max(1.0);
        let bounds = egui::Rect::from_min_size(
            egui::Pos2::ZERO,
            egui::vec2(img.size[0] as f32, img.size[1] as f32) / ppp,
        );
        let rect = rect.intersect(bounds);
        let outcome = if rect.is_positive() {
            self.platform
                .save_png(which.file_name(), &img.region(&rect, Some(ppp)))
        } else {
            Err("the view is not on screen".into())
        };
        self.export_message = Some(outcome.unwrap_or_else(|e| format!("⚠ {e}")));
    }

    /// Save text through the platform and remember the outcome.
    pub fn save_text(&mut self, name: &str, mime: &str, text: &str) {
        let outcome = self.platform.save(name, mime, text.as_bytes());
        self.export_message = Some(outcome.unwrap_or_else(|e| format!("⚠ {e}")));
    }

    fn view_3d(&mut self, ui: &mut egui::Ui, which: View, rs: Option<&egui_wgpu::RenderState>) {
        let size = ui.available_size();
        let (rect, resp) = ui.allocate_exact_size(size, egui::Sense::click_and_drag());
        self.view_rects[which as usize] = Some(rect);
        let cam = match which {
            View::Robot => &mut self.robot_camera,
            View::Velocity => &mut self.velocity_camera,
        };
        if resp.dragged_by(egui::PointerButton::Primary) {
            let d = resp.drag_delta();
            cam.rotate([d.x, d.y]);
        }
        if resp.dragged_by(egui::PointerButton::Secondary) {
            let d = resp.drag_delta();
            cam.pan([d.x, d.y], rect.height());
        }
        if resp.double_clicked() {
            cam.reset();
        }
        if resp.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                cam.zoom(scroll);
            }
        }
        let cam = *cam;
        let dark = ui.visuals().dark_mode;
        let bg = VIEW_BACKGROUND[usize::from(!dark)];
        let ppp = ui.ctx().pixels_per_point();
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let px = [
            (rect.width() * ppp).round().max(1.0) as u32,
            (rect.height() * ppp).round().max(1.0) as u32,
        ];
        let painter = ui.painter_at(rect);
        let scene = match which {
            View::Robot => &self.robot_scene,
            View::Velocity => &self.velocity_scene,
        };
        match (&mut self.gpu, rs) {
            (Some(gpu), Some(rs)) if rect.width() >= 1.0 && rect.height() >= 1.0 => {
                let slot = match which {
                    View::Robot => &mut gpu.robot,
                    View::Velocity => &mut gpu.velocity,
                };
                let t0 = Instant::now();
                let id = gpu
                    .renderer
                    .render(rs, slot, px, &cam, scene, self.scene_generation, bg);
                self.stats.render_this_frame += t0.elapsed().as_secs_f64() * 1e3;
                let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
                painter.image(id, rect, uv, egui::Color32::WHITE);
            }
            _ => {
                painter.rect_filled(rect, 0.0, ui.visuals().extreme_bg_color);
                painter.text(
                    rect.center(),
                    egui::Align2::CENTER_CENTER,
                    "3D view needs a wgpu device",
                    egui::FontId::proportional(14.0),
                    ui.visuals().weak_text_color(),
                );
            }
        }
        let title = match which {
            View::Robot => {
                let [a, b, c] = self.settings.pose_ranges().map(|r| r.0);
                let p = self.settings.pose();
                format!(
                    "{} at ({a}, {b}, {c}) = ({}, {}, {})",
                    self.settings.robot.label(),
                    panels::num(p[0]),
                    panels::num(p[1]),
                    panels::num(p[2])
                )
            }
            View::Velocity => "Velocity space".to_owned(),
        };
        painter.text(
            rect.left_top() + egui::vec2(8.0, 6.0),
            egui::Align2::LEFT_TOP,
            title,
            egui::FontId::proportional(13.0),
            ui.visuals().text_color(),
        );
        // Axis names at the axis tips.
        let labels: Vec<(String, [f32; 3])> = match which {
            View::Robot => vec![
                ("x".into(), [0.18, 0.0, 0.0]),
                ("y".into(), [0.0, 0.18, 0.0]),
                ("z".into(), [0.0, 0.0, 0.18]),
            ],
            View::Velocity => self
                .evaluation
                .velocity
                .as_ref()
                .map(|v| {
                    #[allow(clippy::cast_possible_truncation)]
                    let r = draw::axis_length(v) as f32 * 1.08;
                    v.rows
                        .iter()
                        .enumerate()
                        .map(|(k, name)| {
                            let mut p = [0.0; 3];
                            p[k] = r;
                            (name.clone(), p)
                        })
                        .collect()
                })
                .unwrap_or_default(),
        };
        for (name, p) in labels {
            if let Some(s) = cam.project(p, [rect.width(), rect.height()]) {
                painter.text(
                    rect.min + egui::vec2(s[0], s[1]),
                    egui::Align2::CENTER_CENTER,
                    name,
                    egui::FontId::proportional(14.0),
                    ui.visuals().strong_text_color(),
                );
            }
        }
        painter.text(
            rect.left_bottom() + egui::vec2(8.0, -6.0),
            egui::Align2::LEFT_BOTTOM,
            "drag: rotate · right-drag: pan · wheel: zoom · double-click: reset",
            egui::FontId::proportional(11.0),
            ui.visuals().weak_text_color(),
        );
        match which {
            View::Robot => {
                if let Err(msg) = &self.evaluation.readout {
                    let color = egui::Color32::from_rgb(230, 60, 45);
                    let galley = painter.layout(
                        format!("⚠ {msg}"),
                        egui::FontId::proportional(14.0),
                        color,
                        (rect.width() - 24.0).max(40.0),
                    );
                    let pos = rect.center_bottom()
                        - egui::vec2(0.5 * galley.size().x, 26.0 + galley.size().y);
                    painter.rect_filled(
                        egui::Rect::from_min_size(pos, galley.size()).expand(4.0),
                        4.0,
                        ui.visuals().extreme_bg_color.gamma_multiply(0.85),
                    );
                    painter.galley(pos, galley, color);
                }
            }
            View::Velocity => {
                if self.evaluation.velocity.is_none() {
                    painter.text(
                        rect.center(),
                        egui::Align2::CENTER_CENTER,
                        "no velocity polytope at this pose",
                        egui::FontId::proportional(14.0),
                        ui.visuals().weak_text_color(),
                    );
                }
                self.velocity_rect = Some(rect);
                self.hover_vertex(ui, &resp, rect, &cam);
            }
        }
    }

    /// Hover on a vertex of the mixed polytope: which actuator speeds make it.
    fn hover_vertex(
        &self,
        ui: &egui::Ui,
        resp: &egui::Response,
        rect: egui::Rect,
        cam: &OrbitCamera,
    ) {
        let Some(v) = &self.evaluation.velocity else {
            return;
        };
        if !self.settings.display.mixed && !self.settings.display.sweep {
            return;
        }
        let Some(pos) = resp.hover_pos() else {
            return;
        };
        let size = [rect.width(), rect.height()];
        let mut best: Option<(f32, usize, egui::Pos2)> = None;
        for (k, vert) in v.boundary.vertices.iter().enumerate() {
            #[allow(clippy::cast_possible_truncation)]
            let p = vert.point.map(|x| x as f32);
            if let Some(s) = cam.project(p, size) {
                let sp = rect.min + egui::vec2(s[0], s[1]);
                let d = sp.distance(pos);
                if d < 10.0 && best.is_none_or(|b| d < b.0) {
                    best = Some((d, k, sp));
                }
            }
        }
        let Some((_, k, sp)) = best else {
            return;
        };
        ui.painter().circle_stroke(
            sp,
            5.0,
            egui::Stroke::new(2.0, egui::Color32::from_rgb(250, 200, 20)),
        );
        let text = panels::vertex_text(
            &v.boundary.vertices[k],
            &v.rows,
            &self.evaluation.actuators,
            &self.evaluation,
        );
        egui::Tooltip::always_open(
            ui.ctx().clone(),
            ui.layer_id(),
            resp.id.with("vertex"),
            egui::PopupAnchor::Pointer,
        )
        .show(|ui| {
            ui.label(egui::RichText::new(text).monospace());
        });
    }
}

/// The two 3D views.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum View {
    /// The mechanism.
    Robot = 0,
    /// Its velocity polytopes.
    Velocity = 1,
}

impl View {
    fn file_name(self) -> &'static str {
        match self {
            Self::Robot => "manipulab-robot-view.png",
            Self::Velocity => "manipulab-velocity-view.png",
        }
    }
}

/// Add a glyph subset of DejaVu Sans as a fallback font: egui's default
/// fonts lack the paper's symbols (ẋ, θ̇, κ⁻¹).
pub fn install_fonts(ctx: &egui::Context) {
    let mut fonts = egui::FontDefinitions::default();
    fonts.font_data.insert(
        "dejavu-math".into(),
        std::sync::Arc::new(egui::FontData::from_static(include_bytes!(
            "../../assets/fonts/DejaVuSans-math-subset.ttf"
        ))),
    );
    for family in [egui::FontFamily::Proportional, egui::FontFamily::Monospace] {
        fonts
            .families
            .entry(family)
            .or_default()
            .push("dejavu-math".into());
    }
    // egui shapes each run in one font and drops a combining mark that the
    // run's font lacks, so `q̇` in the default font loses its dot. The
    // `marks` family puts a DejaVu subset with q, θ, the digits and the
    // combining dot (U+0307, with its GPOS anchors) first; see [`marked`].
    fonts.font_data.insert(
        "dejavu-marks".into(),
        std::sync::Arc::new(egui::FontData::from_static(include_bytes!(
            "../../assets/fonts/DejaVuSans-marks-subset.ttf"
        ))),
    );
    let mut marks = vec!["dejavu-marks".to_owned()];
    marks.extend(
        fonts
            .families
            .get(&egui::FontFamily::Proportional)
            .cloned()
            .unwrap_or_default(),
    );
    fonts
        .families
        .insert(egui::FontFamily::Name(MARKS.into()), marks);
    ctx.set_fonts(fonts);
}

/// The font family of [`marked`] text.
pub const MARKS: &str = "marks";

/// A label's text, drawn in the [`MARKS`] family when it holds a combining
/// dot (`q̇1`, `θ̇2`) so that the dot shows.
pub fn marked(text: &str) -> egui::RichText {
    let t = egui::RichText::new(text);
    if text.contains('\u{307}') {
        t.family(egui::FontFamily::Name(MARKS.into()))
    } else {
        t
    }
}

fn exit_after_from_env() -> Option<u64> {
    #[cfg(not(target_arch = "wasm32"))]
    {
        std::env::var("MANIPULAB_EXIT_AFTER_FRAMES")
            .ok()
            .and_then(|v| v.parse().ok())
    }
    #[cfg(target_arch = "wasm32")]
    {
        None
    }
}

impl eframe::App for ManipulabApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        self.show(ui, frame.wgpu_render_state());
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, STORAGE_KEY, &self.persisted());
    }
}

impl ManipulabApp {
    /// One frame of the whole window: `ui` is the window's root, `rs` draws
    /// the 3D views (without it they show a note). eframe calls this
    /// through [`eframe::App::ui`]; the UI tests call it directly.
    pub fn show(&mut self, ui: &mut egui::Ui, rs: Option<&egui_wgpu::RenderState>) {
        let start = Instant::now();
        self.stats.start(start);
        self.screen_width = ui.ctx().content_rect().width();
        self.landmarks.clear();
        let now = ui.input(|i| i.time);
        let dt = self.last_time.map_or(0.0, |t| (now - t).clamp(0.0, 0.1));
        self.last_time = Some(now);
        let c = &mut self.concepts;
        if self.mode == Mode::Concepts
            && c.example == concepts::Example::Mixed
            && c.sweep
            && c.sweep_playing
        {
            c.sweep_phase = (c.sweep_phase + dt / 12.0).rem_euclid(1.0);
            ui.ctx().request_repaint();
        }
        if self.settings.display.sweep && self.settings.display.sweep_playing {
            self.settings.display.sweep_phase =
                (self.settings.display.sweep_phase + dt / 20.0).rem_euclid(1.0);
            ui.ctx().request_repaint();
        }

        self.planning.poll();
        if self.planning.is_active() {
            // The worker asks for a repaint with each batch; this keeps the
            // in-frame fallback going too.
            ui.ctx().request_repaint_after(Duration::from_millis(30));
        }
        if self.mode == Mode::Plan {
            self.settings.robot = RobotKind::Pu3rpr;
            if self.planning.playback.playing {
                ui.ctx().request_repaint();
            }
            if let Some(pose) = self.planning.advance(dt) {
                self.settings.pu_pose = pose;
            }
        }
        self.take_screenshot(&ui.ctx().clone());

        egui::Panel::top("top").show(ui, |ui| panels::top_bar(self, ui));
        if self.mode == Mode::Plan {
            // Full width: five plots side by side.
            egui::Panel::bottom("plan-plots")
                .resizable(true)
                .default_size(280.0)
                .show(ui, |ui| plan::plots(self, ui));
        }
        egui::Panel::left("controls")
            .resizable(true)
            .default_size(270.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| match self.mode {
                    Mode::Concepts => concepts::controls(self, ui),
                    Mode::Explore => panels::controls(self, ui),
                    Mode::Plan => plan::controls(self, ui),
                });
            });
        self.refresh();
        egui::Panel::right("readouts")
            .resizable(true)
            .default_size(290.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| match self.mode {
                    Mode::Concepts => concepts::readouts(self, ui),
                    Mode::Explore => panels::readouts(self, ui),
                    Mode::Plan => plan::readouts(self, ui),
                });
            });
        // The index plots are hidden while planning: their jobs wait.
        let working = self.mode == Mode::Explore && self.jobs.advance(Duration::from_millis(3));
        if working {
            ui.ctx().request_repaint();
        }
        if self.mode == Mode::Explore {
            egui::Panel::bottom("plots")
                .resizable(true)
                .default_size(260.0)
                .show(ui, |ui| panels::plots(self, ui));
        }
        egui::CentralPanel::default().show(ui, |ui| {
            if self.mode == Mode::Concepts {
                concepts::view(self, ui);
                return;
            }
            let w = ui.available_width();
            let h = ui.available_height();
            ui.horizontal(|ui| {
                ui.spacing_mut().item_spacing.x = 4.0;
                let half = egui::vec2((w - 4.0) / 2.0, h);
                ui.allocate_ui(half, |ui| self.view_3d(ui, View::Robot, rs));
                ui.allocate_ui(half, |ui| self.view_3d(ui, View::Velocity, rs));
            });
        });

        let submit = self
            .gpu
            .as_ref()
            .map_or(0.0, |g| g.renderer.take_submit_ms());
        self.stats.push(start.elapsed().as_secs_f64() * 1e3, submit);
        if let Some(n) = self.exit_after
            && self.stats.frames() >= n
            && !self.exit_announced
        {
            if self.exit_screenshot.is_some() {
                // Take the picture of the window first; close once it is saved.
                if self.shot_requested.is_none() {
                    self.request_capture(ui.ctx(), Capture::Window);
                }
            } else {
                self.exit_announced = true;
                #[cfg(not(target_arch = "wasm32"))]
                if let Some(msg) = &self.export_message {
                    println!("manipulab: {msg}");
                }
                #[cfg(not(target_arch = "wasm32"))]
                println!(
                    "manipulab: {} frames; median per frame: {:.2} ms between frames, {:.2} ms in ui(), of which 3D views {:.2} ms, queue.submit {:.2} ms; app's own CPU time {:.2} ms; plan: {}; 3D views {}",
                    self.stats.frames(),
                    self.stats.median_interval_ms().unwrap_or(0.0),
                    self.stats.median_ms().unwrap_or(0.0),
                    self.stats.median_render_ms().unwrap_or(0.0),
                    self.stats.median_submit_ms().unwrap_or(0.0),
                    self.stats.median_app_ms().unwrap_or(0.0),
                    plan::status_text(&self.planning),
                    if self.has_gpu() {
                        "rendered with wgpu"
                    } else {
                        "not rendered"
                    },
                );
                ui.ctx().send_viewport_cmd(egui::ViewportCommand::Close);
            }
        }
        if self.exit_after.is_some() {
            ui.ctx().request_repaint();
        }
        if let Some(mut hook) = self.frame_hook.take() {
            hook(self);
            self.frame_hook = Some(hook);
        }
        // Publish the setup for sharing at most twice a second (browsers
        // throttle URL updates that come faster).
        if now - self.shared_at >= 0.5 {
            self.shared_at = now;
            let shared = serde_json::to_string(&self.persisted()).unwrap_or_default();
            if shared != self.shared {
                self.platform.share_state(&shared);
                self.shared = shared;
            }
        }
    }
}

/// Save a screenshot as a PNG file, through the export's file platform.
fn write_png(path: &std::path::Path, img: &egui::ColorImage) -> Result<String, String> {
    #[cfg(not(target_arch = "wasm32"))]
    {
        let dir = path
            .parent()
            .unwrap_or(std::path::Path::new(""))
            .to_path_buf();
        let name = path
            .file_name()
            .and_then(|n| n.to_str())
            .ok_or_else(|| format!("{} is not a file name", path.display()))?;
        export::Platform::save_png(&export::Files { dir }, name, img)
    }
    #[cfg(target_arch = "wasm32")]
    {
        let _ = img;
        Err(format!("cannot write {}: no files here", path.display()))
    }
}

/// Open the desktop app, starting from `initial` settings when given
/// (else from the saved state).
///
/// # Errors
/// When no window or GPU context can be created.
#[cfg(not(target_arch = "wasm32"))]
pub fn run_native(initial: Option<Persisted>) -> eframe::Result {
    let mut options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("manipulab")
            .with_inner_size([1280.0, 800.0])
            .with_min_inner_size([800.0, 500.0]),
        ..Default::default()
    };
    if exit_after_from_env().is_some() {
        // Measuring: draw as fast as frames can be made, not at the
        // display's (or Xvfb's emulated) refresh.
        options.wgpu_options.surface.present_mode = egui_wgpu::wgpu::PresentMode::AutoNoVsync;
    }
    eframe::run_native(
        "manipulab",
        options,
        Box::new(|cc| {
            let mut app = ManipulabApp::new(cc);
            if let Some(p) = initial {
                app.apply_state(p);
            }
            Ok(Box::new(app))
        }),
    )
}
