//! The app's derived state: what the persisted state and the animation
//! determine, cached and keyed on exactly the inputs it comes from, so that
//! an idle frame, a camera drag or a playing sweep recomputes only what
//! changed.
//!
//! | derived                  | key                                              |
//! |--------------------------|--------------------------------------------------|
//! | evaluation, robot scene  | the shown settings without the view toggles (but with `consistent`, which adds a polytope) |
//! | velocity scene           | the evaluation's revision, the toggles, the sweep phase while the sweep is shown |
//! | Concepts figure          | the Concepts settings and the sweep phase         |
//! | plot jobs                | (inside [`PlotJobs::sync`]) the settings but the varied coordinates |
//!
//! Each 3D scene carries a generation from one counter that only grows, so
//! a generation never means two different scenes, not even across a
//! *Reset*; the renderer uploads a scene again only when its generation
//! changes.

use super::cache::{Heat, Keyed};
use super::concepts::{ConceptSettings, Figure};
use super::draw::{self, Faults};
use super::model::{Evaluation, Settings, Shown, ViewToggles};
use super::plot_jobs::PlotJobs;
use super::scene::Scene;
use super::{Animation, camera::OrbitCamera};

/// A 3D view's scene and the generation it was built at.
#[derive(Clone, Debug, Default)]
pub(super) struct Versioned {
    pub(super) scene: Scene,
    pub(super) generation: u64,
}

/// What the velocity scene is built from.
#[derive(Clone, Debug, PartialEq)]
struct VelocityKey {
    revision: u64,
    toggles: ViewToggles,
    /// The sweep's phase, while the sweep is shown.
    phase: Option<f64>,
}

pub(super) struct Derived {
    /// The last generation handed out.
    generations: u64,
    /// The settings the views show (the playback's pose in Plan mode).
    shown: Settings,
    eval_key: Option<Settings>,
    evaluation: Evaluation,
    /// Bumped with every new evaluation.
    revision: u64,
    faults: Faults,
    pub(super) robot: Versioned,
    velocity_key: Option<VelocityKey>,
    pub(super) velocity: Versioned,
    /// The robot and polytope radius the velocity camera was framed for.
    framed: Option<(Shown, f32)>,
    /// The robot the robot view's camera was last checked for.
    robot_framed: Option<Shown>,
    /// The robot last shown and whether it is planar (a task of at most
    /// 2 coordinates).
    planar: Option<(Shown, bool)>,
    /// The sphere around the robot's drawing at the shown pose.
    robot_bounds: Option<([f32; 3], f32)>,
    /// Take the state's velocity camera as framed on the next refresh (it
    /// came with a loaded state).
    trust_camera: bool,
    figure: Keyed<(ConceptSettings, u64), Result<Figure, String>>,
    jobs: PlotJobs,
    /// The heat map's texture, with the job revision and index it shows.
    pub(super) map_texture: super::explore::MapTexture,
    /// The design atlas's map: for (its cells' revision, merit, log scale).
    pub(super) atlas_map: Keyed<(u64, super::atlas::Merit, bool), Heat>,
    /// The plan's meshgrid: for (run id, view shown).
    pub(super) plan_grid: Keyed<(u64, usize), egui::TextureHandle>,
}

impl Derived {
    pub(super) fn new() -> Self {
        Self {
            generations: 0,
            shown: Settings::default(),
            eval_key: None,
            evaluation: Evaluation {
                readout: Err("not evaluated yet".into()),
                velocity: None,
                actuators: Vec::new(),
                clearance: None,
            },
            revision: 0,
            faults: Faults::default(),
            robot: Versioned::default(),
            velocity_key: None,
            velocity: Versioned::default(),
            framed: None,
            robot_framed: None,
            planar: None,
            robot_bounds: None,
            trust_camera: false,
            figure: Keyed::default(),
            jobs: PlotJobs::default(),
            map_texture: Keyed::default(),
            atlas_map: Keyed::default(),
            plan_grid: Keyed::default(),
        }
    }

    fn next_generation(&mut self) -> u64 {
        self.generations += 1;
        self.generations
    }

    /// Frame the velocity view on the next refresh, unless `trust_camera`:
    /// then the state's camera (loaded with it) counts as framed.
    pub(super) fn forget_framing(&mut self, trust_camera: bool) {
        self.framed = None;
        self.robot_framed = None;
        self.trust_camera = trust_camera;
    }

    fn velocity_radius(&self) -> f32 {
        self.velocity.scene.bounds().map_or(1.0, |(_, r)| r)
    }

    /// Bring everything up to date with `shown` (the settings the views
    /// show) and the animation. Returns the radius to frame the velocity
    /// camera to when the robot changed or the polytope outgrew the view
    /// (the caller owns the camera, a part of the persisted state);
    /// `has_camera`: the state has a velocity camera.
    pub(super) fn refresh(
        &mut self,
        has_camera: bool,
        shown: Settings,
        animation: &Animation,
    ) -> Option<f32> {
        let mut key = shown.clone();
        key.display = ViewToggles {
            consistent: shown.display.consistent,
            ..ViewToggles::default()
        };
        if self.eval_key.as_ref() != Some(&key) {
            self.evaluation = shown.evaluate();
            let (scene, faults, bounds) = draw::robot_scene_and_bounds(&shown);
            self.robot_bounds = bounds;
            let generation = self.next_generation();
            self.robot = Versioned { scene, generation };
            self.faults = faults;
            self.revision += 1;
            self.jobs.sync(&shown);
            self.eval_key = Some(key);
        }
        let d = &shown.display;
        let vkey = VelocityKey {
            revision: self.revision,
            toggles: d.clone(),
            phase: d.sweep.then_some(animation.velocity_sweep.phase),
        };
        if self.velocity_key.as_ref() != Some(&vkey) {
            let scene = self
                .evaluation
                .velocity
                .as_ref()
                .map(|v| draw::velocity_scene(v, d, animation.velocity_sweep.phase))
                .unwrap_or_default();
            let generation = self.next_generation();
            self.velocity = Versioned { scene, generation };
            self.velocity_key = Some(vkey);
        }
        self.shown = shown;
        // Frame the velocity view when the robot changes or the polytope
        // outgrows (or shrinks well inside) the view.
        let r = self.velocity_radius();
        if self.trust_camera && has_camera {
            self.framed = Some((self.shown.robot, r));
            self.robot_framed = Some(self.shown.robot);
        }
        self.trust_camera = false;
        let refit = match self.framed {
            None => true,
            Some((robot, r0)) => robot != self.shown.robot || !(0.55..=1.8).contains(&(r / r0)),
        };
        (refit && self.evaluation.velocity.is_some()).then(|| {
            self.framed = Some((self.shown.robot, r));
            r
        })
    }

    /// Where to frame the robot view's camera `cam` (centre, radius), when
    /// the robot changed (or on the first refresh) and its drawing does
    /// not sit well in that view: past its edge by more than a quarter, or
    /// filling less than 35 % of it (a file's mechanism of another size or
    /// place than the default camera's).
    pub(super) fn robot_framing(&mut self, cam: &OrbitCamera) -> Option<([f32; 3], f32)> {
        if self.robot_framed == Some(self.shown.robot) {
            return None;
        }
        self.robot_framed = Some(self.shown.robot);
        let (c, r) = self.robot_bounds?;
        // Within the camera's reach (a drawing at 1e300 m is not framed).
        if !(c.iter().all(|v| v.is_finite() && v.abs() < 1e3) && r.is_finite() && r < 1e3) {
            return None;
        }
        let half = cam.distance * (0.5 * cam.fov_y).tan();
        let off = (0..3)
            .map(|k| (c[k] - cam.target[k]).powi(2))
            .sum::<f32>()
            .sqrt();
        // The bounding sphere is loose (a drawing fills less of it than
        // it): out of view means more than a quarter past the view's edge.
        // The 3-RPC's and the PU-3RPR's (0.65 m, 0.11 and 0.17 m off the
        // default target, in a view 0.69 and 0.76 m across its half) sit.
        let sits = off + r <= 1.25 * half && r >= 0.35 * half;
        (!sits && r.is_finite() && r > 0.0).then_some((c, r))
    }

    /// Whether the mechanism shown is planar, when that changed with the
    /// robot: the views then look down on its plane (or, from a planar
    /// one, back from their default angles). A first robot that is not
    /// planar keeps the cameras as they are (a loaded state's).
    pub(super) fn planar_change(&mut self) -> Option<bool> {
        let robot = self.shown.robot;
        if self.planar.is_some_and(|(r, _)| r == robot) {
            return None;
        }
        let planar = self.shown.kind().task().len() <= 2;
        let before = self.planar.map(|(_, p)| p);
        self.planar = Some((robot, planar));
        (before != Some(planar) && (planar || before.is_some())).then_some(planar)
    }

    pub(super) fn shown(&self) -> &Settings {
        &self.shown
    }

    pub(super) fn evaluation(&self) -> &Evaluation {
        &self.evaluation
    }

    pub(super) fn faults(&self) -> &Faults {
        &self.faults
    }

    /// The Concepts figure at `phase`, computed when the settings or the
    /// phase (while the sweep shows) changed.
    pub(super) fn figure(&mut self, c: &ConceptSettings, phase: f64) -> &Result<Figure, String> {
        let shows_sweep = c.sweep && c.example == super::concepts::Example::Mixed;
        let key = (c.clone(), if shows_sweep { phase.to_bits() } else { 0 });
        self.figure.get_or_update(key, |_| c.figure(phase))
    }

    /// Drop the textures (made again by the next frame that shows them, in
    /// the context of that frame: a new GPU).
    pub(super) fn forget_textures(&mut self) {
        self.map_texture.clear();
        self.atlas_map.clear();
        self.plan_grid.clear();
    }

    pub(super) fn jobs(&self) -> &PlotJobs {
        &self.jobs
    }

    pub(super) fn jobs_mut(&mut self) -> &mut PlotJobs {
        &mut self.jobs
    }
}

/// The velocity view's camera before it is framed.
pub(super) fn default_velocity_camera() -> OrbitCamera {
    OrbitCamera::new([0.0; 3], 1.0, 0.7, 0.4)
}
