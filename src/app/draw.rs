//! Scenes of the two 3D views, built from the kinematics and the
//! evaluation: the robot view and the velocity-space view.

use crate::interference::{BodyScene, BodyShape, Clearance};
use crate::mechanism::{Drawing, Role, Stroke};
use crate::polytope::P3;
use crate::vec3::norm;

use super::model::{Settings, Velocity, ViewToggles};
use super::scene::{Scene, palette, srgb};

fn c((r, g, b): (u8, u8, u8), a: f32) -> [f32; 4] {
    srgb(r, g, b, a)
}

/// Which joints of the drawn pose are beyond their limits (true = fault).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Faults {
    /// One flag per leg or cable, then the cylinder (PU-3RPR).
    pub joints: Vec<bool>,
}

impl Faults {
    /// Whether anything is beyond its limits.
    pub fn any(&self) -> bool {
        self.joints.iter().any(|&f| f)
    }
}

/// The robot at the settings' pose, drawn even when out of reach (the
/// offending joints in red), with a ground grid and axes.
pub fn robot_scene(s: &Settings) -> (Scene, Faults) {
    let (scene, faults, _) = robot_scene_and_bounds(s);
    (scene, faults)
}

/// [`robot_scene`] and the sphere around the mechanism's drawing (centre,
/// radius; m), from the one drawing: for framing the robot view on a
/// mechanism of another size or place than the default camera's.
pub fn robot_scene_and_bounds(s: &Settings) -> (Scene, Faults, Option<([f32; 3], f32)>) {
    let mut scene = Scene::default();
    scene.ground_grid(0.6, 0.1);
    scene.axes([0.0; 3], 0.15);
    let (faults, bounds) = match s.mechanism() {
        Ok(m) => {
            let d = m.drawing(&s.pose(), &s.bodies.resolve(m.body_sizes()));
            #[allow(clippy::cast_possible_truncation)]
            let bounds = d.bounds().map(|(c, r)| (c.map(|v| v as f32), r as f32));
            (draw(&mut scene, &d), bounds)
        }
        Err(_) => (Faults::default(), None),
    };
    if let Some(bodies) = s.body_scene()
        && let Some(hit) = bodies.interference(s.bodies.margin())
    {
        interference(&mut scene, &bodies, &hit);
    }
    (scene, faults, bounds)
}

/// The interfering pair over the robot, in red and a little larger than
/// the links, with its closest points and the segment between them.
fn interference(scene: &mut Scene, bodies: &BodyScene, hit: &Clearance) {
    let red = c(palette::FAULT, 1.0);
    for (k, b) in bodies.bodies.iter().enumerate() {
        // A leg or cable is drawn whole (its joint-less copies follow it).
        let whole =
            k < bodies.drawn || matches!(b.shape, BodyShape::Disc { .. }) || b.name == "rod";
        if !whole || !hit.pair.contains(&b.name) {
            continue;
        }
        #[allow(clippy::cast_possible_truncation)]
        match b.shape {
            BodyShape::Capsule { a, b, radius } => {
                scene.cylinder(a, b, (radius * 1.15).max(0.006) as f32, red);
            }
            BodyShape::Disc {
                center,
                axis,
                radius,
                half_height,
            } => {
                let h = half_height.max(0.002) * 1.2;
                let end = |s: f64| {
                    [
                        center[0] + s * h * axis[0],
                        center[1] + s * h * axis[1],
                        center[2] + s * h * axis[2],
                    ]
                };
                scene.cylinder(end(-1.0), end(1.0), (radius * 1.02) as f32, red);
            }
        }
    }
    let mark = srgb(250, 200, 20, 1.0);
    scene.sphere(hit.points[0], 0.01, mark);
    scene.sphere(hit.points[1], 0.01, mark);
    scene.cylinder(hit.points[0], hit.points[1], 0.003, mark);
}

/// A mechanism's drawing in the scene, each role in its colour.
fn draw(scene: &mut Scene, d: &Drawing) -> Faults {
    let colour = |role: Role| match role {
        Role::Link => c(palette::LINK, 1.0),
        Role::Plate => c(palette::PLATE, 1.0),
        Role::Group(k) => c(palette::group(k), 1.0),
        Role::Fault => c(palette::FAULT, 1.0),
    };
    for stroke in &d.strokes {
        match stroke {
            Stroke::Sphere {
                center,
                radius,
                role,
            } => scene.sphere(*center, *radius, colour(*role)),
            Stroke::Cylinder { a, b, radius, role } => {
                scene.cylinder(*a, *b, *radius, colour(*role));
            }
            Stroke::Plate { points, role } => scene.plate(points, colour(*role)),
            Stroke::Axes { origin, length } => scene.axes(*origin, *length),
        }
    }
    Faults {
        joints: d.faults.clone(),
    }
}

/// Point of the sweep path at `phase`: the ray from the centre of the
/// first group's zonotope in the direction of a spiral over the sphere, cut
/// with its boundary (the facets cached in [`Velocity::sweep`]).
pub fn sweep_point(v: &Velocity, phase: f64) -> Option<P3> {
    let path = v.sweep.as_ref()?;
    let ctr = path.center;
    let t = phase.rem_euclid(1.0);
    let theta = std::f64::consts::PI * 0.5 * (1.0 - (std::f64::consts::TAU * t).cos());
    let phi = std::f64::consts::TAU * 6.0 * t;
    let u = [
        theta.sin() * phi.cos(),
        theta.sin() * phi.sin(),
        theta.cos(),
    ];
    let mut best = f64::INFINITY;
    for (normal, offset) in &path.facets {
        let nu: f64 = (0..3).map(|k| normal[k] * u[k]).sum();
        if nu > 1e-12 {
            let nc: f64 = (0..3).map(|k| normal[k] * ctr[k]).sum();
            best = best.min((offset - nc) / nu);
        }
    }
    if !best.is_finite() {
        // A flat or degenerate zonotope: slide along its support instead.
        best = path.zonotope.support(u);
    }
    let s = best.max(0.0);
    Some([ctr[0] + s * u[0], ctr[1] + s * u[1], ctr[2] + s * u[2]])
}

/// Outlines left behind by the sweep, and their spacing in phase.
const GHOSTS: u32 = 8;
const GHOST_STEP: f64 = 0.01;

/// Length of the velocity view's axes: 0.6 × the sum of the mixed
/// polytope's generator lengths (a bound on its radius).
pub fn axis_length(v: &Velocity) -> f64 {
    0.6 * v
        .mixed
        .generators()
        .iter()
        .map(|g| norm(*g))
        .sum::<f64>()
        .max(1e-6)
}

/// The velocity-space scene: groups, mixed polytope, ellipsoid,
/// consistent polytope and the sweep (at `sweep_phase`), as the toggles say.
pub fn velocity_scene(v: &Velocity, d: &ViewToggles, sweep_phase: f64) -> Scene {
    let mut scene = Scene::default();
    let r = axis_length(v) / 0.6;
    scene.axes([0.0; 3], 0.6 * r);
    let dark = srgb(20, 22, 28, 1.0);
    let sweeping = d.sweep && v.groups.len() >= 2;
    if sweeping {
        let am = &v.groups[0].mesh;
        let bm = &v.groups[1].mesh;
        let b_outline = &v.groups[1].outline;
        scene.polytope(
            am,
            [0.0; 3],
            c(palette::group(0), 0.45),
            c(palette::group(0), 1.0),
        );
        // Ghosts: earlier positions of B as outlines, fading.
        for k in 1..=GHOSTS {
            let ph = sweep_phase - f64::from(k) * GHOST_STEP;
            if let Some(p) = sweep_point(v, ph) {
                let off = p;
                #[allow(clippy::cast_precision_loss)]
                let alpha = 0.4 * (1.0 - k as f32 / (GHOSTS + 1) as f32);
                scene.polytope(b_outline, off, [0.0; 4], c(palette::group(1), alpha));
            }
        }
        if let Some(p) = sweep_point(v, sweep_phase) {
            let off = p;
            scene.polytope(
                bm,
                off,
                c(palette::group(1), 0.55),
                c(palette::group(1), 1.0),
            );
            scene.sphere(p, (0.015 * r) as f32, dark);
        }
        scene.polytope(
            &v.mixed_mesh,
            [0.0; 3],
            c(palette::MIXED, 0.12),
            c(palette::MIXED, 0.9),
        );
    } else {
        if d.groups {
            for (k, g) in v.groups.iter().enumerate() {
                scene.polytope(
                    &g.mesh,
                    [0.0; 3],
                    c(palette::group(k), 0.35),
                    c(palette::group(k), 1.0),
                );
            }
        }
        if let (true, Some(m)) = (d.consistent, &v.consistent) {
            scene.polytope(
                m,
                [0.0; 3],
                c(palette::CONSISTENT, 0.35),
                c(palette::CONSISTENT, 1.0),
            );
        }
        if d.mixed {
            scene.polytope(&v.mixed_mesh, [0.0; 3], c(palette::MIXED, 0.28), dark);
        }
    }
    // The pinned direction: an arrow from the origin to the largest speed
    // along it.
    if let Some(pin) = d.pinned
        && let Some(p) = super::explore::pick::exit(v, pin.target, pin.direction)
    {
        let arrow = srgb(250, 200, 20, 1.0);
        #[allow(clippy::cast_possible_truncation)]
        let w = (0.012 * r) as f32;
        scene.cylinder([0.0; 3], p.point, w, arrow);
        scene.sphere(p.point, 2.2 * w, arrow);
    }
    if d.ellipsoid {
        scene.ellipsoid(
            v.ellipsoid.center,
            &v.ellipsoid.axes,
            c(palette::ELLIPSOID, 1.0),
        );
    }
    scene
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::polytope::Zonotope;

    #[test]
    fn crossing_legs_are_drawn_red_with_their_closest_points() {
        let red = c(palette::FAULT, 1.0);
        let reds = |s: &Settings| {
            robot_scene(s)
                .0
                .opaque
                .iter()
                .filter(|v| v.color == red)
                .count()
        };
        let mut s = Settings::default();
        let free = reds(&s);
        // Legs 1 and 2 cross on the z axis (see the interference tests).
        s.builtin_mut("rpc3").pose = Some(crate::pose::Pose::of([
            -0.4,
            -0.6 / (3f64.sqrt() / 2.0),
            0.5,
        ]));
        assert!(s.interference().is_some());
        assert!(reds(&s) > free, "the interfering pair is drawn red");
        assert_eq!(
            s.sample().unwrap_err(),
            super::super::model::Excluded::Unreachable
        );
        // Within the joint limits but interfering: a margin above the
        // default pose's smallest clearance.
        let mut t = Settings::default();
        t.bodies
            .set("margin", t.clearance().unwrap().distance + 0.001)
            .unwrap();
        assert_eq!(
            t.sample().unwrap_err(),
            super::super::model::Excluded::Interference
        );
        assert!(Settings::default().sample().is_ok());
    }

    #[test]
    fn robot_scene_flags_the_leg_out_of_reach() {
        let mut s = Settings::default();
        let (scene, f) = robot_scene(&s);
        assert!(!scene.opaque.is_empty());
        assert_eq!(f.joints, vec![false; 3]);
        s.builtin_mut("rpc3").pose = Some(crate::pose::Pose::of([0.0, 0.0, 0.9]));
        let (_, f) = robot_scene(&s);
        assert!(f.any());
        s.show_builtin("pu3rpr").pose = Some(crate::pose::Pose::of([0.9, 0.0, 0.0]));
        let (_, f) = robot_scene(&s);
        assert_eq!(f.joints, vec![false, false, false, true]);
    }

    #[test]
    fn sweep_point_lies_on_the_first_group_boundary() {
        let v = Settings::default().evaluate().velocity.unwrap();
        let a = &v.groups[0].zonotope;
        for k in 0..50 {
            let p = sweep_point(&v, f64::from(k) / 50.0).unwrap();
            let b = a.boundary();
            let worst = b
                .facets
                .iter()
                .map(|f| (0..3).map(|i| f.normal[i] * p[i]).sum::<f64>() - f.offset)
                .fold(f64::NEG_INFINITY, f64::max);
            assert!(worst.abs() < 1e-9, "{worst}");
        }
        // Translating the second group to any such point stays inside the sum.
        let p = sweep_point(&v, 0.37).unwrap();
        let g = &v.groups[1].zonotope;
        let c = g.center();
        let moved = Zonotope::new(
            3,
            [c[0] + p[0], c[1] + p[1], c[2] + p[2]],
            g.generators().to_vec(),
        )
        .unwrap();
        for vert in moved.boundary().vertices {
            for f in &v.boundary.facets {
                let h: f64 = (0..3).map(|i| f.normal[i] * vert.point[i]).sum();
                assert!(h <= f.offset + 1e-9);
            }
        }
    }

    #[test]
    fn velocity_scene_follows_the_toggles() {
        let mut s = Settings::default();
        let v = s.evaluate().velocity.unwrap();
        let all = velocity_scene(&v, &s.display, 0.0);
        assert_eq!(all.translucent.len(), 3);
        s.display.groups = false;
        assert_eq!(velocity_scene(&v, &s.display, 0.0).translucent.len(), 1);
        s.display.sweep = true;
        let sw = velocity_scene(&v, &s.display, 0.0);
        assert_eq!(sw.translucent.len(), 3);
    }
}
