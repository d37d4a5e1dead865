//! Polytope properties against independent computations: parry3d's convex
//! hull, scaling laws, Minkowski-sum algebra, degenerate inputs, and
//! property tests over random Jacobians.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use approx::assert_relative_eq;
use manipulab_core::polytope::{P3, SlabPolytope, Zonotope};
use manipulab_core::{Limit, PolytopeKind};
use nalgebra::{DMatrix, Point3};
use proptest::prelude::*;

fn sym(v: &[f64]) -> Vec<Limit> {
    v.iter().map(|&x| Limit::symmetric(x).unwrap()).collect()
}

/// Volume of the convex hull of `pts` by parry3d (independent of our
/// determinant formula and facet enumeration).
fn parry_hull_volume(pts: &[P3]) -> f64 {
    let p: Vec<Point3<f64>> = pts.iter().map(|q| Point3::new(q[0], q[1], q[2])).collect();
    let (v, t) = parry3d_f64::transformation::convex_hull(&p);
    let s: f64 = t
        .iter()
        .map(|f| {
            let (a, b, c) = (v[f[0] as usize], v[f[1] as usize], v[f[2] as usize]);
            a.coords.dot(&b.coords.cross(&c.coords))
        })
        .sum();
    (s / 6.0).abs()
}

/// All 2^n corner images `c + Σ ±g_k` (a superset of the vertices).
fn corner_images(z: &Zonotope) -> Vec<P3> {
    let g = z.generators();
    (0..1u32 << g.len())
        .map(|mask| {
            let mut p = z.center();
            for (k, gk) in g.iter().enumerate() {
                let s = if mask >> k & 1 == 1 { 1.0 } else { -1.0 };
                for r in 0..3 {
                    p[r] += s * gk[r];
                }
            }
            p
        })
        .collect()
}

fn jac(d: usize, n: usize, v: &[f64]) -> DMatrix<f64> {
    DMatrix::from_row_slice(d, n, v)
}

/// A mixed 3×6 Jacobian of the 3-RPC kind at the workspace centre.
fn mixed_3x6() -> Zonotope {
    let r = manipulab_core::robots::rpc3::Rpc3::default();
    let a = manipulab_core::robots::rpc3::Actuation::Mixed;
    r.velocity_model([0.01, -0.02, 0.5], a, &a.default_limits())
        .unwrap()
        .mixed_polytope()
        .unwrap()
}

#[test]
fn cartesian_robot_j_identity() {
    // Paper sec. 3.2: the 2-norm calls it isotropic; the ∞-norm polytope is
    // a square with μmin = 1, μmax = √2.
    let z = Zonotope::from_jacobian(&DMatrix::identity(2, 2), &sym(&[1.0, 1.0])).unwrap();
    let s = z.summary();
    assert_relative_eq!(s.mu_min, 1.0);
    assert_relative_eq!(s.mu_max, 2f64.sqrt());
    assert_relative_eq!(s.dexterity, 1.0 / 2f64.sqrt());
}

#[test]
fn zonotope_volume_equals_parry_hull_volume() {
    let z = mixed_3x6();
    let b = z.boundary();
    let verts: Vec<P3> = b.vertices.iter().map(|v| v.point).collect();
    assert_relative_eq!(z.volume(), parry_hull_volume(&verts), max_relative = 1e-9);
    // The vertex set is the hull of all 2^n corner images.
    assert_relative_eq!(
        z.volume(),
        parry_hull_volume(&corner_images(&z)),
        max_relative = 1e-9
    );
    // Euler: V − E + F = 2 and our count agrees with the built boundary.
    let s = z.summary();
    assert_eq!((s.vertices, s.facets), (b.vertices.len(), b.facets.len()));
    let edges: usize = b.facets.iter().map(|f| f.vertices.len()).sum::<usize>() / 2;
    assert_eq!(s.vertices + s.facets, edges + 2);
    // The mesh closes around the same volume.
    assert_relative_eq!(z.mesh().enclosed_volume(), z.volume(), max_relative = 1e-9);
}

#[test]
fn parry_hull_can_fail_on_thin_polytopes_ours_does_not() {
    // A thin parallelepiped (det J = 0.0017) with asymmetric limits, found
    // by the property test: SciPy's Qhull gives 1.7147333444734674e-5.
    let j = jac(
        3,
        3,
        &[
            -0.18154756589115922,
            -1.0981554890547127,
            -1.3130449788319438,
            0.6642952390499097,
            -0.9920520162086593,
            -0.4474752537782499,
            -0.7329552442777001,
            -1.0113192303090588,
            -1.711874513979828,
        ],
    );
    let lims = [
        Limit::new(0.0, 0.16765278880928983).unwrap(),
        Limit::new(-0.05, 0.05).unwrap(),
        Limit::new(0.0, 0.5898480900198818).unwrap(),
    ];
    let z = Zonotope::from_jacobian(&j, &lims).unwrap();
    assert_relative_eq!(z.volume(), 1.714_733_344_473_467_4e-5, max_relative = 1e-9);
    let slab =
        SlabPolytope::from_inverse_jacobian(&j.clone().try_inverse().unwrap(), &lims).unwrap();
    assert_relative_eq!(slab.volume().unwrap(), z.volume(), max_relative = 1e-9);
    assert_relative_eq!(
        slab.mesh().unwrap().enclosed_volume(),
        z.volume(),
        max_relative = 1e-9
    );
}

#[test]
fn scaling_limits_scales_volume_by_c_to_the_d() {
    let cases = [
        (1, jac(1, 3, &[1.0, -0.5, 2.0])),
        (2, jac(2, 3, &[1.0, 0.2, -0.4, 0.3, 1.0, 0.8])),
        (
            3,
            jac(
                3,
                4,
                &[1.0, 0.2, 0.0, 0.5, 0.1, 0.9, 0.3, -0.2, -0.2, 0.0, 1.1, 0.4],
            ),
        ),
    ];
    for (d, j) in cases {
        let lim = sym(&vec![0.3; j.ncols()]);
        let v = Zonotope::from_jacobian(&j, &lim).unwrap().volume();
        for c in [0.5, 2.0, 7.0] {
            let lc: Vec<Limit> = lim
                .iter()
                .map(|l| Limit::new(l.min * c, l.max * c).unwrap())
                .collect();
            let vc = Zonotope::from_jacobian(&j, &lc).unwrap().volume();
            assert_relative_eq!(vc, v * c.powi(d), max_relative = 1e-12);
        }
    }
}

#[test]
fn minkowski_sum_commutes_and_grows() {
    let r = manipulab_core::robots::rpc3::Rpc3::default();
    let a = manipulab_core::robots::rpc3::Actuation::Mixed;
    let m = r
        .velocity_model([0.03, 0.02, 0.45], a, &a.default_limits())
        .unwrap();
    let zs = m.group_zonotopes().unwrap();
    let ab = zs[0].minkowski_sum(&zs[1]).unwrap();
    let ba = zs[1].minkowski_sum(&zs[0]).unwrap();
    assert_relative_eq!(ab.volume(), ba.volume(), max_relative = 1e-12);
    let mut pa: Vec<P3> = ab.boundary().vertices.iter().map(|v| v.point).collect();
    let mut pb: Vec<P3> = ba.boundary().vertices.iter().map(|v| v.point).collect();
    let key = |p: &P3| (p[0] * 1e9).round() as i64;
    pa.sort_by_key(key);
    pb.sort_by_key(key);
    assert_eq!(pa.len(), pb.len());
    for (p, q) in pa.iter().zip(&pb) {
        for k in 0..3 {
            assert_relative_eq!(p[k], q[k], epsilon = 1e-12);
        }
    }
    assert!(ab.volume() >= zs[0].volume() && ab.volume() >= zs[1].volume());
    // Brunn–Minkowski: vol(A ⊕ B)^(1/3) ≥ vol(A)^(1/3) + vol(B)^(1/3).
    assert!(ab.volume().cbrt() >= zs[0].volume().cbrt() + zs[1].volume().cbrt() - 1e-12);
    assert!(
        zs[0]
            .minkowski_sum(&zs[0].project(&[0, 1]).unwrap())
            .is_err()
    );
}

#[test]
fn singular_and_rank_deficient_jacobians() {
    let cases = [
        jac(3, 3, &[1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 0.5, 1.0, 1.5]), // rank 1
        jac(3, 3, &[1.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0]), // rank 2
        jac(
            3,
            6,
            &[
                1.0, 0.0, 1.0, 2.0, -1.0, 0.5, 0.0, 1.0, 1.0, 0.3, 0.2, 0.1, 0.0, 0.0, 0.0, 0.0,
                0.0, 0.0,
            ],
        ),
        jac(3, 2, &[1.0, 0.0, 0.0, 1.0, 0.0, 0.0]), // fewer actuators than DOF
        DMatrix::zeros(3, 3),
        jac(2, 2, &[1.0, -1.0, -1.0, 1.0]),
    ];
    for j in cases {
        let n = j.ncols();
        let lim = sym(&vec![0.5; n]);
        let z = Zonotope::from_jacobian(&j, &lim).unwrap();
        let s = z.summary();
        assert_eq!(s.volume, 0.0, "{j}");
        assert_eq!(s.dexterity, 0.0);
        assert_eq!(s.mu_min, 0.0);
        assert!(!s.origin_inside);
        assert!(s.mu_max.is_finite());
        let model = manipulab_core::VelocityModel::new(
            (0..j.nrows())
                .map(|_| manipulab_core::TaskRow::new("v", "m/s"))
                .collect(),
            vec![manipulab_core::ActuatorGroup {
                name: "g".into(),
                kind: manipulab_core::ActuatorKind::Prismatic,
                jacobian: j.clone(),
                inverse: None,
                limits: lim,
            }],
        )
        .unwrap();
        let i = model.indices(PolytopeKind::Sum).unwrap();
        assert!(
            i.yoshikawa.abs() < 1e-12 && i.inv_condition.abs() < 1e-12,
            "{i:?}"
        );
        let _ = z.mesh();
    }
}

#[test]
fn non_finite_inputs_are_errors() {
    let j = jac(2, 2, &[1.0, f64::NAN, 0.0, 1.0]);
    assert!(Zonotope::from_jacobian(&j, &sym(&[1.0, 1.0])).is_err());
    let j = DMatrix::identity(2, 2);
    assert!(Zonotope::from_jacobian(&j, &sym(&[1.0])).is_err());
    assert!(Zonotope::from_jacobian(&DMatrix::identity(4, 4), &sym(&[1.0; 4])).is_err());
    let bad = [
        Limit {
            min: 1.0,
            max: -1.0,
        },
        Limit {
            min: -1.0,
            max: 1.0,
        },
    ];
    assert!(Zonotope::from_jacobian(&j, &bad).is_err());
    assert!(SlabPolytope::from_inverse_jacobian(&j, &bad).is_err());
}

fn arb_case() -> impl Strategy<Value = (usize, DMatrix<f64>, Vec<Limit>)> {
    (2usize..=3, 0usize..=5, any::<bool>()).prop_flat_map(|(d, extra, deficient)| {
        let n = d + extra;
        (
            prop::collection::vec(-2.0f64..2.0, d * n),
            prop::collection::vec((-1.0f64..0.0, 0.0f64..1.0, any::<bool>()), n),
        )
            .prop_map(move |(v, l)| {
                let mut j = DMatrix::from_row_slice(d, n, &v);
                if deficient {
                    // Make every column lie in the plane (or line) of the first d−1.
                    for c in d - 1..n {
                        let w = 0.3 * (c as f64 + 1.0);
                        let col = j.column(0) * w + j.column(d - 2) * (1.0 - w);
                        j.set_column(c, &col);
                    }
                }
                let lims = l
                    .into_iter()
                    .map(|(lo, hi, symmetric)| {
                        if symmetric {
                            Limit::symmetric(hi + 0.05).unwrap()
                        } else {
                            Limit::new(lo, hi).unwrap()
                        }
                    })
                    .collect();
                (d, j, lims)
            })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn random_jacobians_are_consistent((d, j, lims) in arb_case()) {
        let z = Zonotope::from_jacobian(&j, &lims).unwrap();
        let s = z.summary();
        for v in [s.volume, s.mu_min, s.mu_max, s.dexterity] {
            prop_assert!(v.is_finite() && v >= 0.0);
        }
        prop_assert!(s.mu_min <= s.mu_max + 1e-12);
        prop_assert!(s.dexterity <= 1.0);
        let b = z.boundary();
        prop_assert_eq!(s.vertices, b.vertices.len());
        prop_assert_eq!(s.facets, b.facets.len());
        // μmax is attained at a vertex and bounds every corner image.
        let vmax = b.vertices.iter().map(|v| v.point.iter().map(|x| x * x).sum::<f64>().sqrt()).fold(0.0, f64::max);
        prop_assert!((vmax - s.mu_max).abs() <= 1e-9 * (1.0 + s.mu_max));
        if z.generators().len() <= 8 {
            for p in corner_images(&z) {
                prop_assert!(p.iter().map(|x| x * x).sum::<f64>().sqrt() <= s.mu_max * (1.0 + 1e-9) + 1e-12);
            }
        }
        // The ball of radius μmin fits inside: h(u) ≥ μmin for any unit u.
        for u in [[1.0f64, 0.0, 0.0], [0.0, 1.0, 0.0], [0.6, -0.8, 0.0], [0.48, 0.6, 0.64]] {
            let u = if d == 2 { [u[0], u[1], 0.0] } else { u };
            let nu = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
            let u = [u[0] / nu, u[1] / nu, u[2] / nu];
            prop_assert!(z.support(u) >= s.mu_min - 1e-9);
        }
        // Every facet's vertices lie on its plane.
        for f in &b.facets {
            for &i in &f.vertices {
                let p = b.vertices[i].point;
                let h = f.normal[0] * p[0] + f.normal[1] * p[1] + f.normal[2] * p[2];
                prop_assert!((h - f.offset).abs() <= 1e-9 * (1.0 + f.offset.abs()));
            }
        }
        if d == 3 && s.volume > 0.0 {
            prop_assert!((z.mesh().enclosed_volume() - s.volume).abs() <= 1e-9 * s.volume);
        }
        // parry3d's hull, where it is reliable: well-conditioned polytopes
        // (it can lose facets of very thin ones, see
        // `parry_hull_can_fail_on_thin_polytopes_ours_does_not`).
        let extent: f64 = z.generators().iter().map(|g| (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt()).sum();
        if d == 3 && s.volume > 1e-2 * extent.powi(3) && z.generators().len() <= 8 {
            let hull = parry_hull_volume(&corner_images(&z));
            prop_assert!((hull - s.volume).abs() <= 1e-7 * s.volume, "{} vs {}", hull, s.volume);
        }
        // A square Jacobian: the slab form of the same box is independent
        // code (vertex enumeration, facet pyramids) for the same set.
        if d == 3
            && j.ncols() == 3
            && s.volume > 0.0
            && let Some(inv) = j.clone().try_inverse()
        {
            let slab = SlabPolytope::from_inverse_jacobian(&inv, &lims).unwrap().summary().unwrap();
            prop_assert!((slab.volume - s.volume).abs() <= 1e-6 * s.volume, "{} vs {}", slab.volume, s.volume);
        }
    }

    #[test]
    fn square_groups_consistent_equals_zonotope(v in prop::collection::vec(-1.0f64..1.0, 9), l in prop::collection::vec(0.05f64..1.0, 3)) {
        let a = DMatrix::from_row_slice(3, 3, &v) + DMatrix::identity(3, 3) * 2.5;
        let lims = sym(&l);
        let slab = SlabPolytope::from_inverse_jacobian(&a, &lims).unwrap().summary().unwrap();
        let z = Zonotope::from_jacobian(&a.try_inverse().unwrap(), &lims).unwrap().summary();
        prop_assert!((slab.volume - z.volume).abs() <= 1e-8 * z.volume);
        prop_assert!((slab.mu_min - z.mu_min).abs() <= 1e-8 * z.mu_max);
        prop_assert!((slab.mu_max - z.mu_max).abs() <= 1e-8 * z.mu_max);
    }
}

/// Both robots' velocity models at a regular pose, with their default limits.
fn robot_models(scale: &[f64]) -> Vec<(&'static str, manipulab_core::VelocityModel)> {
    use manipulab_core::robots::pu3rpr::Pu3rpr;
    use manipulab_core::robots::rpc3::{Actuation, Rpc3};
    let scaled = |lims: Vec<Limit>| -> Vec<Limit> {
        lims.iter()
            .zip(scale.iter().cycle())
            .map(|(l, c)| Limit::new(l.min * c, l.max * c).unwrap())
            .collect()
    };
    let rpc = Rpc3::default()
        .velocity_model(
            [0.03, -0.02, 0.55],
            Actuation::Mixed,
            &scaled(Actuation::Mixed.default_limits()),
        )
        .unwrap();
    let pu = Pu3rpr::default();
    let pu_lims = scaled(pu.default_limits());
    let pu = pu.velocity_model([0.6, 0.1, -0.05], &pu_lims).unwrap();
    vec![("rpc3", rpc), ("pu3rpr", pu)]
}

/// Volumes of each group's zonotope, the mixed polytope and the consistent
/// polytope, with μmin and whether the origin is inside.
fn volumes(m: &manipulab_core::VelocityModel) -> Vec<(f64, f64, bool)> {
    let sums = m.sum_polytopes().unwrap();
    let mut out: Vec<(f64, f64, bool)> = sums
        .groups
        .iter()
        .chain(std::iter::once(&sums.mixed))
        .map(|z| {
            let s = z.summary();
            (s.volume, s.mu_min, s.origin_inside)
        })
        .collect();
    let c = m.consistent_polytope().unwrap().summary().unwrap();
    out.push((c.volume, c.mu_min, c.origin_inside));
    out
}

/// Issue #13: limits × c give volume × c^d and μmin × c, for every group,
/// the mixed and the consistent polytope of both robots, from c = 1e-9 to
/// 1e9 (the tolerances are relative to the generators' scale).
#[test]
fn scale_invariance_from_1e_minus_9_to_1e9() {
    let base: Vec<Vec<(f64, f64, bool)>> = robot_models(&[1.0])
        .iter()
        .map(|(_, m)| volumes(m))
        .collect();
    for e in -9..=9 {
        let c = 10f64.powi(e);
        for ((name, m), b) in robot_models(&[c]).iter().zip(&base) {
            let d = m.dim() as i32;
            for (k, (got, want)) in volumes(m).iter().zip(b).enumerate() {
                if want.0 == 0.0 {
                    // A flat group (the PU-3RPR's one cylinder) stays flat.
                    assert!(got.0 == 0.0 && !got.2, "{name} polytope {k} at c = {c:e}");
                    continue;
                }
                assert!(want.2, "{name} polytope {k} at c = 1");
                assert_relative_eq!(got.0, want.0 * c.powi(d), max_relative = 1e-9);
                assert_relative_eq!(got.1, want.1 * c, max_relative = 1e-9);
                assert!(
                    got.2,
                    "{name} polytope {k}: origin reported outside at c = {c:e}"
                );
            }
        }
    }
}

/// Issue #13: one actuator 1e9 times slower or faster than the others used
/// to flatten the polytope (volume exactly 0, origin outside) because the
/// flatness test was relative to the whole extent. Scaling one limit by c
/// scales each zonotope's volume by an amount the determinant sum gives
/// exactly; the mixed polytope keeps the origin inside and a positive
/// volume, and matches the determinant sum of its own generators.
#[test]
fn one_actuator_far_from_the_others_keeps_its_volume() {
    for c in [1e-9, 1e-6, 1e6, 1e9] {
        // Scale only the first actuator of each robot.
        let mut scale = vec![1.0; 6];
        scale[0] = c;
        for (name, m) in robot_models(&scale) {
            let sums = m.sum_polytopes().unwrap();
            for z in sums.groups.iter().chain(std::iter::once(&sums.mixed)) {
                if z.generators().len() < m.dim() {
                    continue; // the PU-3RPR's cylinder alone is flat
                }
                let s = z.summary();
                assert!(s.volume > 0.0, "{name} c = {c:e}: volume 0");
                assert!(s.origin_inside, "{name} c = {c:e}: origin outside");
                assert!(s.mu_min > 0.0 && s.mu_min.is_finite());
                // Independent: the box corners' hull would lose the thin
                // direction; the triple-product sum of the generators does not.
                let g = z.generators();
                let mut raw = 0.0;
                if m.dim() == 3 {
                    for i in 0..g.len() {
                        for j in i + 1..g.len() {
                            for k in j + 1..g.len() {
                                let (a, b, cc) = (g[i], g[j], g[k]);
                                raw += (a[0] * (b[1] * cc[2] - b[2] * cc[1])
                                    - a[1] * (b[0] * cc[2] - b[2] * cc[0])
                                    + a[2] * (b[0] * cc[1] - b[1] * cc[0]))
                                    .abs();
                            }
                        }
                    }
                    assert_relative_eq!(s.volume, 8.0 * raw, max_relative = 1e-9);
                }
            }
        }
    }
}

/// Issue #15: the largest speed along a direction. The exit point lies in
/// the zonotope (the support function, computed from the generators
/// alone, bounds it in every direction) and on the facet it names, whose
/// plane supports the zonotope, so it is the farthest point along û; the
/// actuators free there are exactly the generators in the facet's plane,
/// the others sit at the bound their sign on the facet normal gives.
#[test]
fn ray_exits_agree_with_the_support_function_and_the_facet_signs() {
    use manipulab_core::polytope::Bound;
    let z = mixed_3x6();
    let b = z.boundary();
    let mut rng = 12345u64;
    let mut unit = || {
        rng = rng
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (rng >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    for _ in 0..200 {
        let u = [unit(), unit(), unit()];
        let e = b.ray_exit(u).expect("origin inside");
        let f = &b.facets[e.facet];
        // On the facet's plane…
        assert_relative_eq!(
            f.normal[0] * e.point[0] + f.normal[1] * e.point[1] + f.normal[2] * e.point[2],
            f.offset,
            max_relative = 1e-12
        );
        // …and inside the zonotope: h(v) ≥ v·x for many directions v.
        for _ in 0..50 {
            let v = [unit(), unit(), unit()];
            let vx = v[0] * e.point[0] + v[1] * e.point[1] + v[2] * e.point[2];
            assert!(z.support(v) >= vx - 1e-12 * (1.0 + z.support(v).abs()));
        }
        // …and the farthest along û (issue #22, item 9): the facet's plane
        // supports the zonotope (its offset is the support function along
        // its normal), so every point beyond the exit along û is outside.
        let h = z.support(f.normal);
        assert_relative_eq!(h, f.offset, max_relative = 1e-12);
        let beyond = e.point.map(|x| x * (1.0 + 1e-9));
        let past = f.normal[0] * beyond[0] + f.normal[1] * beyond[1] + f.normal[2] * beyond[2];
        assert!(past > h, "a point beyond the exit is still inside");
        // The facet's sign vector: in-plane generators are free.
        for (k, g) in z.generators().iter().enumerate() {
            let p = f.normal[0] * g[0] + f.normal[1] * g[1] + f.normal[2] * g[2];
            let norm = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt();
            let want = if p.abs() <= 1e-10 * norm {
                Bound::Free
            } else if p > 0.0 {
                Bound::Max
            } else {
                Bound::Min
            };
            assert_eq!(e.bounds[k], want, "generator {k}");
        }
    }
    // Along a coordinate axis of a unit box, the speed is 1 and the
    // actuator along it is at its max, the others free.
    let cube = Zonotope::from_jacobian(&DMatrix::identity(3, 3), &sym(&[1.0, 1.0, 1.0])).unwrap();
    let e = cube.boundary().ray_exit([0.0, 0.0, 2.0]).unwrap();
    assert_relative_eq!(e.speed, 1.0, epsilon = 1e-15);
    assert_eq!(e.bounds, vec![Bound::Free, Bound::Free, Bound::Max]);
    // A ray that cannot be cast reports nothing.
    assert!(cube.boundary().ray_exit([0.0; 3]).is_none());
    assert!(cube.boundary().ray_exit([f64::NAN, 0.0, 1.0]).is_none());
    let shifted = Zonotope::new(3, [5.0, 0.0, 0.0], cube.generators().to_vec()).unwrap();
    assert!(
        shifted.boundary().ray_exit([1.0, 0.0, 0.0]).is_none(),
        "origin outside"
    );
}

/// Issue #15: the consistent polytope's largest speed along a direction:
/// just inside the exit point every slab holds, just beyond it the named
/// actuator's does not, and that actuator sits exactly at the named bound.
#[test]
fn slab_ray_exits_stop_at_the_named_actuator() {
    use manipulab_core::polytope::Bound;
    let a = DMatrix::from_row_slice(
        6,
        3,
        &[
            1.0, 0.2, 0.0, //
            -0.3, 1.0, 0.1, //
            0.0, 0.4, 1.0, //
            0.7, -0.2, 0.5, //
            0.1, 0.9, -0.6, //
            -0.5, 0.3, 0.8,
        ],
    );
    let limits = vec![
        Limit::new(-0.25, 0.25).unwrap(),
        Limit::new(-0.2, 0.3).unwrap(),
        Limit::new(-0.25, 0.25).unwrap(),
        Limit::new(-0.5, 0.5).unwrap(),
        Limit::new(-0.4, 0.6).unwrap(),
        Limit::new(-0.5, 0.5).unwrap(),
    ];
    let p = SlabPolytope::from_inverse_jacobian(&a, &limits).unwrap();
    let mut rng = 99u64;
    let mut unit = || {
        rng = rng
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (rng >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    for _ in 0..300 {
        let u = [unit(), unit(), unit()];
        let e = p.ray_exit(u).unwrap();
        let at = |t: f64| e.point.map(|x| x * t);
        assert!(p.contains(at(1.0 - 1e-7)));
        assert!(!p.contains(at(1.0 + 1e-7)));
        let row = a.row(e.actuator);
        let v: f64 = (0..3).map(|c| row[c] * e.point[c]).sum();
        let l = limits[e.actuator];
        let want = match e.bound {
            Bound::Max => l.max,
            Bound::Min => l.min,
            Bound::Free => panic!("a slab exit is at a bound"),
        };
        assert_relative_eq!(v, want, max_relative = 1e-12);
    }
    assert!(p.ray_exit([0.0; 3]).is_none());
    assert!(p.ray_exit([f64::INFINITY, 0.0, 0.0]).is_none());
}

/// The parts of an n-D zonotope against their vertices projected and
/// hulled (issue #37): a random 6-D zonotope of 6 to 9 generators,
/// projected on three of its rows by the n-D code and measured by the 3-D
/// code, has parry3d's hull volume of the whole's vertices projected on
/// those rows, and no projected vertex farther than its μmax.
#[test]
fn an_n_dimensional_part_is_its_vertices_projected_and_hulled() {
    use manipulab_core::polytope::nd::ZonotopeN;
    let mut state = 0x853c_49e6_748f_ea9b_u64;
    let mut unit = move || {
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        (state.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    };
    for case in 0..40 {
        let p = 6 + case % 4;
        let gens: Vec<Vec<f64>> = (0..p).map(|_| (0..6).map(|_| unit()).collect()).collect();
        let center: Vec<f64> = (0..6).map(|_| 0.1 * unit()).collect();
        let z = ZonotopeN::new(6, &center, &gens).unwrap();
        let rows = [[0, 1, 2], [3, 4, 5], [0, 2, 4], [5, 1, 3]][case % 4];
        let part = z.project(&rows).unwrap();
        let low = part.to_zonotope().expect("three rows");
        let s = low.summary();
        let projected: Vec<P3> = z
            .vertices()
            .unwrap()
            .iter()
            .map(|v| [v.point[rows[0]], v.point[rows[1]], v.point[rows[2]]])
            .collect();
        let hull = parry_hull_volume(&projected);
        assert_relative_eq!(s.volume, hull, max_relative = 1e-9);
        let far = projected
            .iter()
            .map(|q| (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]).sqrt())
            .fold(0.0, f64::max);
        assert_relative_eq!(s.mu_max, far, max_relative = 1e-12);
    }
}

/// `max cᵀx` subject to `A x = b`, `x ≥ 0`: a dense two-phase simplex
/// with Bland's rule (independent of the polytope code: no facets, no
/// supports). `None` where the program is infeasible or unbounded.
#[allow(clippy::needless_range_loop)] // a tableau: rows against rows
fn simplex(a: &[Vec<f64>], b: &[f64], c: &[f64]) -> Option<f64> {
    let (m, nv) = (a.len(), c.len());
    let w = nv + m + 1;
    let mut t = vec![vec![0.0; w]; m];
    for i in 0..m {
        let sg = if b[i] < 0.0 { -1.0 } else { 1.0 };
        for j in 0..nv {
            t[i][j] = sg * a[i][j];
        }
        t[i][nv + i] = 1.0;
        t[i][w - 1] = sg * b[i];
    }
    let mut basis: Vec<usize> = (nv..nv + m).collect();
    let pivot = |t: &mut Vec<Vec<f64>>, basis: &mut Vec<usize>, r: usize, e: usize| {
        let d = t[r][e];
        for v in &mut t[r] {
            *v /= d;
        }
        for i in 0..t.len() {
            if i != r && t[i][e] != 0.0 {
                let f = t[i][e];
                for j in 0..w {
                    t[i][j] -= f * t[r][j];
                }
            }
        }
        basis[r] = e;
    };
    // Maximises `cost` over the columns below `allowed`; false where
    // unbounded.
    let run = |t: &mut Vec<Vec<f64>>, basis: &mut Vec<usize>, cost: &[f64], allowed: usize| {
        for _ in 0..10_000 {
            let reduced =
                |j: usize| cost[j] - (0..m).map(|i| cost[basis[i]] * t[i][j]).sum::<f64>();
            let Some(e) = (0..allowed).find(|&j| !basis.contains(&j) && reduced(j) > 1e-11) else {
                return true;
            };
            let r = (0..m).filter(|&i| t[i][e] > 1e-12).min_by(|&i, &k| {
                (t[i][w - 1] / t[i][e])
                    .total_cmp(&(t[k][w - 1] / t[k][e]))
                    .then(basis[i].cmp(&basis[k]))
            });
            let Some(r) = r else { return false };
            pivot(t, basis, r, e);
        }
        panic!("the simplex did not end in 10 000 pivots");
    };
    let mut phase1 = vec![0.0; nv + m];
    for v in &mut phase1[nv..] {
        *v = -1.0;
    }
    run(&mut t, &mut basis, &phase1, nv + m);
    let infeasibility: f64 = (0..m)
        .filter(|&i| basis[i] >= nv)
        .map(|i| t[i][w - 1])
        .sum();
    if infeasibility > 1e-9 {
        return None;
    }
    // Drive the artificials left in the basis (at zero) out of it.
    for r in 0..m {
        if basis[r] >= nv
            && let Some(e) = (0..nv).find(|&j| t[r][j].abs() > 1e-9 && !basis.contains(&j))
        {
            pivot(&mut t, &mut basis, r, e);
        }
    }
    let mut phase2 = vec![0.0; nv + m];
    phase2[..nv].copy_from_slice(c);
    if !run(&mut t, &mut basis, &phase2, nv) {
        return None;
    }
    Some((0..m).map(|i| phase2[basis[i]] * t[i][w - 1]).sum())
}

/// The ray exit along unit `u` as a linear program: `max t` with
/// `t·u = c + G q`, `−1 ≤ q ≤ 1` (in standard form: `q = y − 1`,
/// `y + s = 2`).
fn lp_ray_exit(n: usize, c: &[f64], gens: &[Vec<f64>], u: &[f64]) -> Option<f64> {
    let p = gens.len();
    // Variables: y (p), s (p), t.
    let nv = 2 * p + 1;
    let mut a = Vec::new();
    let mut b = Vec::new();
    for i in 0..n {
        let mut row = vec![0.0; nv];
        for (k, g) in gens.iter().enumerate() {
            row[k] = g[i];
        }
        row[2 * p] = -u[i];
        a.push(row);
        b.push(-c[i] + gens.iter().map(|g| g[i]).sum::<f64>());
    }
    for k in 0..p {
        let mut row = vec![0.0; nv];
        row[k] = 1.0;
        row[p + k] = 1.0;
        a.push(row);
        b.push(2.0);
    }
    let mut cost = vec![0.0; nv];
    cost[2 * p] = 1.0;
    simplex(&a, &b, &cost)
}

/// μmin against a linear program (issue #37, item 5): along the nearest
/// facet's normal the LP's ray exit is μmin, along any other direction
/// no nearer; and the LP's exit is the n-D code's `ray_exit`. In 2 to 6
/// dimensions, with up to 6 generators more than the dimension.
#[test]
fn mu_min_is_a_linear_programs_nearest_exit() {
    use manipulab_core::polytope::nd::ZonotopeN;
    let mut state = 0x6a09_e667_f3bc_c908u64;
    let mut unit = move || {
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        (state.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    };
    let mut checked = 0;
    for case in 0..60 {
        let n = 2 + case % 5;
        let p = n + case % 7;
        let gens: Vec<Vec<f64>> = (0..p).map(|_| (0..n).map(|_| unit()).collect()).collect();
        let c: Vec<f64> = (0..n).map(|_| 0.05 * unit()).collect();
        let z = ZonotopeN::new(n, &c, &gens).unwrap();
        let s = z.summary().unwrap();
        if !s.origin_inside {
            continue;
        }
        let facets = z.facets().unwrap();
        let nearest = facets
            .iter()
            .min_by(|a, b| a.offset.total_cmp(&b.offset))
            .unwrap();
        let exit = lp_ray_exit(n, &c, &gens, &nearest.normal[..n]).unwrap();
        assert!(
            (exit - s.mu_min).abs() <= 1e-9 * s.mu_max,
            "{case}: LP {exit} vs μmin {}",
            s.mu_min
        );
        for _ in 0..20 {
            let mut u: Vec<f64> = (0..n).map(|_| unit()).collect();
            let l = u.iter().map(|v| v * v).sum::<f64>().sqrt();
            u.iter_mut().for_each(|v| *v /= l);
            let exit = lp_ray_exit(n, &c, &gens, &u).unwrap();
            assert!(
                exit >= s.mu_min - 1e-9 * s.mu_max,
                "{case}: {exit} < μmin {}",
                s.mu_min
            );
            let ours = z.ray_exit(&u).unwrap().unwrap().speed;
            assert!(
                (exit - ours).abs() <= 1e-9 * s.mu_max,
                "{case}: LP {exit} vs ray_exit {ours}"
            );
        }
        checked += 1;
    }
    assert!(checked > 40, "{checked}");
}
