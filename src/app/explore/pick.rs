//! Picking any point of a polytope in the velocity view (issue #15,
//! item 2): a ray from the camera through the pointer is cast with parry3d
//! against the convex hull of every polytope shown; at the nearest hit, the
//! direction `û` from the origin through it gives the largest speed along
//! `û` (the gauge), the facet it leaves through, and where each actuator
//! stands there — all from the core ([`crate::polytope::Boundary::ray_exit`],
//! [`crate::polytope::SlabPolytope::ray_exit`]), so the ray cast only
//! chooses the direction and the two computations check each other.

use parry3d_f64::math::{Isometry, Point, Vector};
use parry3d_f64::query::{Ray, RayCast};
use parry3d_f64::shape::ConvexPolyhedron;
use serde::{Deserialize, Serialize};

use crate::app::format::num;
use crate::app::model::{Actuator, Velocity, ViewToggles};
use crate::polytope::{Bound, Mesh, P3};

/// Which polytope a pick or a pinned direction refers to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum PickTarget {
    /// The mixed (Minkowski-sum) polytope.
    Mixed,
    /// One actuator group's zonotope, by index.
    Group(usize),
    /// The consistent polytope.
    Consistent,
}

/// A direction pinned by a click: drawn as an arrow, its readout kept.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Pinned {
    /// The direction (any length; only its sense counts).
    pub direction: P3,
    /// The polytope it was picked on.
    pub target: PickTarget,
}

/// The largest speed along a direction in one polytope.
#[derive(Clone, Debug, PartialEq)]
pub struct Pick {
    /// The polytope.
    pub target: PickTarget,
    /// The unit direction `û`.
    pub direction: P3,
    /// The largest speed along `û`, task units.
    pub speed: f64,
    /// The exit point `speed · û`.
    pub point: P3,
    /// The facet left through (zonotopes; the consistent polytope's facet
    /// is the stopping actuator's slab).
    pub facet: Option<usize>,
    /// Per actuator of the model, in order: where it stands at the exit
    /// point (`None`: not an actuator of this polytope).
    pub bounds: Vec<Option<Bound>>,
}

/// The largest speed along `u` in `target`, if it is shown and bounded.
pub fn exit(v: &Velocity, target: PickTarget, u: P3) -> Option<Pick> {
    match target {
        PickTarget::Mixed => {
            let e = v.boundary.ray_exit(u)?;
            Some(Pick {
                target,
                direction: e.direction,
                speed: e.speed,
                point: e.point,
                facet: Some(e.facet),
                bounds: e.bounds.into_iter().map(Some).collect(),
            })
        }
        PickTarget::Group(g) => {
            let shape = v.groups.get(g)?;
            let e = shape.zonotope.boundary().ray_exit(u)?;
            let before: usize = v.groups[..g]
                .iter()
                .map(|s| s.zonotope.generators().len())
                .sum();
            let total: usize = v.groups.iter().map(|s| s.zonotope.generators().len()).sum();
            let mut bounds = vec![None; total];
            for (k, b) in e.bounds.into_iter().enumerate() {
                if let Some(slot) = bounds.get_mut(before + k) {
                    *slot = Some(b);
                }
            }
            Some(Pick {
                target,
                direction: e.direction,
                speed: e.speed,
                point: e.point,
                facet: Some(e.facet),
                bounds,
            })
        }
        PickTarget::Consistent => {
            let e = v.consistent_slabs.as_ref()?.ray_exit(u)?;
            let n = v.mixed.generators().len();
            let bounds = (0..n)
                .map(|k| {
                    Some(if k == e.actuator {
                        e.bound
                    } else {
                        Bound::Free
                    })
                })
                .collect();
            Some(Pick {
                target,
                direction: e.direction,
                speed: e.speed,
                point: e.point,
                facet: Some(e.actuator),
                bounds,
            })
        }
    }
}

fn hull(mesh: &Mesh) -> Option<ConvexPolyhedron> {
    let pts: Vec<Point<f64>> = mesh.positions.iter().map(|p| Point::from(*p)).collect();
    if pts.len() < 4 {
        return None;
    }
    ConvexPolyhedron::from_convex_hull(&pts)
}

/// The polytopes the velocity view shows, as pick targets with their
/// meshes (the sweep shows the mixed polytope and the first group).
fn shown<'a>(v: &'a Velocity, d: &ViewToggles) -> Vec<(PickTarget, &'a Mesh)> {
    let mut out = Vec::new();
    if d.sweep && v.groups.len() >= 2 {
        out.push((PickTarget::Mixed, &v.mixed_mesh));
        out.push((PickTarget::Group(0), &v.groups[0].mesh));
        return out;
    }
    if d.mixed {
        out.push((PickTarget::Mixed, &v.mixed_mesh));
    }
    if d.groups {
        for (k, g) in v.groups.iter().enumerate() {
            out.push((PickTarget::Group(k), &g.mesh));
        }
    }
    if d.consistent
        && let Some(m) = &v.consistent
    {
        out.push((PickTarget::Consistent, m));
    }
    out
}

/// The nearest shown polytope surface hit by the ray `origin + t·dir`
/// (`t > 0`), with the speed along the direction from the origin through
/// the hit, or `None` when the ray misses every polytope.
pub fn pick(v: &Velocity, d: &ViewToggles, origin: P3, dir: P3) -> Option<(Pick, P3)> {
    let ray = Ray::new(Point::from(origin), Vector::from(dir));
    if !(origin.iter().chain(&dir).all(|x| x.is_finite())) || ray.dir.norm() == 0.0 {
        return None;
    }
    let id = Isometry::identity();
    let mut best: Option<(f64, PickTarget)> = None;
    for (target, mesh) in shown(v, d) {
        let Some(h) = hull(mesh) else { continue };
        if let Some(t) = h.cast_ray(&id, &ray, f64::MAX, true)
            && t > 0.0
            && best.is_none_or(|b| t < b.0)
        {
            best = Some((t, target));
        }
    }
    let (t, target) = best?;
    let hit = ray.point_at(t);
    let hit = [hit.x, hit.y, hit.z];
    exit(v, target, hit).map(|p| (p, hit))
}

/// The readout of a pick: the direction, the largest speed along it, the
/// facet, and each actuator's place there.
pub fn pick_text(p: &Pick, rows: &[String], acts: &[Actuator], unit: &str) -> String {
    let name = match p.target {
        PickTarget::Mixed => "mixed polytope".to_owned(),
        PickTarget::Group(g) => format!("group {} zonotope", g + 1),
        PickTarget::Consistent => "consistent polytope".to_owned(),
    };
    let dir: Vec<String> = rows
        .iter()
        .zip(p.direction)
        .map(|(r, x)| format!("{r} {}", num(x)))
        .collect();
    let mut s = format!(
        "û = ({})\nat most {} {unit}\n{name}, facet {}\n",
        dir.join(", "),
        num(p.speed),
        p.facet.map_or_else(|| "—".to_owned(), |f| f.to_string())
    );
    for (a, b) in acts.iter().zip(&p.bounds) {
        let what = match b {
            Some(Bound::Max) => format!("max {:+.4} {}", a.limit.max, a.unit),
            Some(Bound::Min) => format!("min {:+.4} {}", a.limit.min, a.unit),
            Some(Bound::Free) => "free".to_owned(),
            None => "—".to_owned(),
        };
        s.push_str(&format!("{:>4} {what}\n", a.name));
    }
    s.trim_end().to_owned()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::model::Settings;

    fn velocity(consistent: bool) -> Velocity {
        let mut s = Settings::default();
        s.display.consistent = consistent;
        s.evaluate().velocity.unwrap()
    }

    fn units() -> impl FnMut() -> f64 {
        let mut rng = 4242u64;
        move || {
            rng = rng
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (rng >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        }
    }

    /// A ray from far out along `u` towards the origin hits the surface
    /// where the core's gauge along `u` says: parry's ray cast and the
    /// facet computation agree.
    #[test]
    fn the_picked_speed_is_the_gauge_along_the_direction() {
        let v = velocity(true);
        let mut r = units();
        for (toggles, target) in [
            (
                ViewToggles {
                    groups: false,
                    ..ViewToggles::default()
                },
                PickTarget::Mixed,
            ),
            (
                ViewToggles {
                    mixed: false,
                    groups: false,
                    consistent: true,
                    ..ViewToggles::default()
                },
                PickTarget::Consistent,
            ),
        ] {
            for _ in 0..100 {
                let u = [r(), r(), r()];
                let n = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
                let u = u.map(|x| x / n);
                let far = u.map(|x| 50.0 * x);
                let (p, hit) = pick(&v, &toggles, far, u.map(|x| -x)).unwrap();
                assert_eq!(p.target, target);
                let want = exit(&v, target, u).unwrap();
                let dist = (hit[0] * hit[0] + hit[1] * hit[1] + hit[2] * hit[2]).sqrt();
                assert!(
                    (dist - want.speed).abs() <= 1e-6 * want.speed,
                    "{target:?}: ray cast {dist} vs gauge {}",
                    want.speed
                );
                assert!((p.speed - want.speed).abs() <= 1e-6 * want.speed);
            }
        }
    }

    /// The saturated set of a zonotope pick is its facet's sign vector.
    #[test]
    fn the_saturated_actuators_are_the_facet_signs() {
        let v = velocity(false);
        let mut r = units();
        for _ in 0..100 {
            let u = [r(), r(), r()];
            let p = exit(&v, PickTarget::Mixed, u).unwrap();
            let f = &v.boundary.facets[p.facet.unwrap()];
            for (k, g) in v.mixed.generators().iter().enumerate() {
                let s = f.normal[0] * g[0] + f.normal[1] * g[1] + f.normal[2] * g[2];
                let len = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt();
                let want = if s.abs() <= 1e-10 * len {
                    Bound::Free
                } else if s > 0.0 {
                    Bound::Max
                } else {
                    Bound::Min
                };
                assert_eq!(p.bounds[k], Some(want));
            }
            // A group's pick marks the other group's actuators as absent.
            let g = exit(&v, PickTarget::Group(1), u).unwrap();
            assert!(g.bounds[..3].iter().all(Option::is_none));
            assert!(g.bounds[3..].iter().all(Option::is_some));
        }
    }

    #[test]
    fn a_ray_that_misses_reports_nothing() {
        let v = velocity(false);
        let d = ViewToggles::default();
        // Far to the side, parallel to the z axis.
        assert!(pick(&v, &d, [40.0, 40.0, 40.0], [0.0, 0.0, -1.0]).is_none());
        // Pointing away from the polytopes.
        assert!(pick(&v, &d, [0.0, 0.0, 40.0], [0.0, 0.0, 1.0]).is_none());
        // No direction, or not a number.
        assert!(pick(&v, &d, [0.0, 0.0, 40.0], [0.0; 3]).is_none());
        assert!(pick(&v, &d, [f64::NAN, 0.0, 40.0], [0.0, 0.0, -1.0]).is_none());
        // Nothing shown.
        let none = ViewToggles {
            mixed: false,
            groups: false,
            ..ViewToggles::default()
        };
        assert!(pick(&v, &none, [0.0, 0.0, 40.0], [0.0, 0.0, -1.0]).is_none());
    }

    #[test]
    fn the_readout_names_every_actuator() {
        let s = Settings::default();
        let e = s.evaluate();
        let v = e.velocity.as_ref().unwrap();
        let p = exit(v, PickTarget::Mixed, [0.2, 0.1, 1.0]).unwrap();
        let t = pick_text(&p, &v.rows, &e.actuators, "m/s");
        assert_eq!(t.lines().count(), 3 + 6, "{t}");
        assert!(t.contains("at most") && t.contains("ḋ1") && t.contains("θ̇3"));
    }
}
