//! The paper's Tables 2 and 3 computed from the model.
//!
//! Where a printed row follows from the definitions it is asserted to the
//! printed digits (the paper truncates to three decimals; see
//! docs/VALIDATION.md). Where it does not, the model's own values are
//! asserted against closed forms or independent computations, and the
//! difference is explained in docs/VALIDATION.md — the model is not bent.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::f64::consts::PI;

use approx::assert_relative_eq;
use manipulab_core::analysis::gmi_with;
use manipulab_core::mechanism::{Measure, Mechanism as _};
use manipulab_core::robots::rpc3::gmi as rpc3_gmi;
use manipulab_core::robots::rpc3::{Actuation, Rpc3, Rpc3Mechanism, WORKSPACE};
use manipulab_core::{Limit, PolytopeKind};

const Z: [f64; 6] = [0.4, 0.44, 0.48, 0.52, 0.56, 0.6];
const CONVENTIONAL_MANIPULABILITY: [f64; 6] = [0.334, 0.367, 0.404, 0.444, 0.489, 0.537];
const NEW_MANIPULABILITY: [f64; 6] = [8.018, 8.807, 9.695, 10.676, 11.748, 12.909];
const CONVENTIONAL_DEXTERITY: [f64; 6] = [0.032, 0.028, 0.025, 0.022, 0.019, 0.017];
const NEW_DEXTERITY: [f64; 6] = [0.527, 0.506, 0.489, 0.474, 0.462, 0.452];

/// Sec. 5 setup: prismatic actuation, ḋ1, ḋ2 ∈ [−1, 1] m/s, ḋ3 ∈ [−0.25, 0.25] m/s.
fn table3_limits() -> Vec<Limit> {
    vec![
        Limit::symmetric(1.0).unwrap(),
        Limit::symmetric(1.0).unwrap(),
        Limit::symmetric(0.25).unwrap(),
    ]
}

/// Truncate to `digits` decimals, as the paper's table does.
fn truncate(x: f64, digits: i32) -> f64 {
    let s = 10f64.powi(digits);
    (x * s + 1e-9).floor() / s
}

/// Closed form on the axis: leg rows `d_i0 = (−k cos α_i, −k sin α_i, h)`
/// with `k = (r_a − r_b)/d`, `h = z/d`, `d = √((r_a − r_b)² + z²)`, so
/// `det A_d = k² h · 3√3/2`.
fn det_ad_on_axis(z: f64) -> f64 {
    let d = (0.09 + z * z).sqrt();
    let (k, h) = (0.3 / d, z / d);
    k * k * h * 1.5 * 3f64.sqrt()
}

/// Table 3's indices at `z`, through the one per-pose evaluation.
fn table3(z: f64) -> manipulab_core::Indices {
    let m = Rpc3Mechanism::new(Default::default(), Actuation::Prismatic).unwrap();
    let limits = table3_limits();
    let measure = Measure::new(&m, &limits, PolytopeKind::Sum, None).unwrap();
    m.indices(&[0.0, 0.0, z], &measure).unwrap()
}

#[test]
fn table3_conventional_manipulability_matches_printed_digits() {
    for (k, &z) in Z.iter().enumerate() {
        let w = table3(z).yoshikawa;
        // w = √det(J_s J_sᵀ) = 0.25 / det A_d for J_s = J diag(1, 1, 0.25).
        assert_relative_eq!(w, 0.25 / det_ad_on_axis(z), max_relative = 1e-12);
        // Agreement to the printed digits: within one unit of the third
        // decimal (the paper rounds some entries and truncates others:
        // 0.36699 is printed 0.367, 0.44486 is printed 0.444).
        assert!(
            (w - CONVENTIONAL_MANIPULABILITY[k]).abs() < 1e-3,
            "z = {z}: w = {w}"
        );
    }
}

#[test]
fn table3_conventional_dexterity_is_the_squared_inverse_condition_number() {
    // The printed row is λmin/λmax of J_s J_sᵀ = (σmin/σmax)² = (κ⁻¹)²,
    // not κ⁻¹ of eq. 2.3, which is what the model reports.
    for (k, &z) in Z.iter().enumerate() {
        let kinv = table3(z).inv_condition;
        assert_eq!(
            truncate(kinv * kinv, 3),
            CONVENTIONAL_DEXTERITY[k],
            "z = {z}: κ⁻¹ = {kinv}"
        );
    }
    // κ⁻¹ itself, regression values (eq. 2.3).
    assert_relative_eq!(table3(0.4).inv_condition, 0.181_17, epsilon = 1e-5);
    assert_relative_eq!(table3(0.6).inv_condition, 0.132_75, epsilon = 1e-5);
}

#[test]
fn table3_new_manipulability_is_the_box_volume_times_det_j() {
    for (k, &z) in Z.iter().enumerate() {
        let i = table3(z);
        // vol(J · box) = |det J| · vol(box) = |det J| · (2 · 2 · 0.5) (m/s)³.
        let exact = 2.0 / det_ad_on_axis(z);
        assert_relative_eq!(i.summary.volume, exact, max_relative = 1e-12);
        assert_eq!((i.summary.vertices, i.summary.facets), (8, 6));
        // The printed value is exactly three times the exact volume at every
        // height, to the printed digits (docs/VALIDATION.md).
        assert_eq!(truncate(3.0 * exact, 3), NEW_MANIPULABILITY[k], "z = {z}");
        assert!(i.summary.volume < NEW_MANIPULABILITY[k] / 2.9);
    }
}

#[test]
fn table3_new_dexterity_model_values_and_trend() {
    let mut prev = f64::INFINITY;
    for &z in &Z {
        let s = table3(z).summary;
        // μmin: the facet planes are d_i0 · ṗ = ±limit_i with unit rows, so
        // the nearest is the 0.25 m/s one.
        assert_relative_eq!(s.mu_min, 0.25, max_relative = 1e-12);
        assert!(s.origin_inside);
        // μmax: the farthest corner image J · (±1, ±1, ±0.25).
        let m = Rpc3::default()
            .velocity_model([0.0, 0.0, z], Actuation::Prismatic, &table3_limits())
            .unwrap();
        let j = &m.groups[0].jacobian;
        let mut far: f64 = 0.0;
        for s1 in [-1.0, 1.0] {
            for s2 in [-1.0, 1.0] {
                for s3 in [-0.25, 0.25] {
                    let v = j * nalgebra::DVector::from_vec(vec![s1, s2, s3]);
                    far = far.max(v.norm());
                }
            }
        }
        assert_relative_eq!(s.mu_max, far, max_relative = 1e-12);
        assert!(s.dexterity < prev, "ι falls with height, as in the paper");
        prev = s.dexterity;
    }
    // The paper's ι also falls monotonically, but does not follow from the
    // definitions at this setup (docs/VALIDATION.md).
    assert!(NEW_DEXTERITY.windows(2).all(|w| w[1] < w[0]));
    assert_relative_eq!(table3(0.4).summary.dexterity, 0.128_39, epsilon = 1e-5);
    assert_relative_eq!(table3(0.6).summary.dexterity, 0.095_77, epsilon = 1e-5);
}

/// GMI on the paper's workspace with the sec. 4.1 limits (0.25 m/s,
/// 0.5 rad/s), 41³ midpoint grid.
fn table2(a: Actuation) -> f64 {
    let g = rpc3_gmi(
        &Rpc3::default(),
        a,
        &a.default_limits(),
        PolytopeKind::Sum,
        WORKSPACE,
        [41, 41, 41],
        &|_, _| {},
    )
    .unwrap();
    assert_eq!((g.samples, g.excluded, g.singular), (41 * 41 * 41, 0, 0));
    g.gmi
}

#[test]
fn table2_gmi_from_the_model() {
    let (p, r, m) = (
        table2(Actuation::Prismatic),
        table2(Actuation::Revolute),
        table2(Actuation::Mixed),
    );
    // Model values (docs/VALIDATION.md has them beside the printed ones:
    // 0.2412, 0.2375, 0.9536).
    assert_relative_eq!(p, 0.2171, epsilon = 5e-5);
    assert_relative_eq!(r, 0.2111, epsilon = 5e-5);
    assert_relative_eq!(m, 3.0928, epsilon = 5e-4);
    // Ordering as printed: prismatic slightly above revolute, mixed far above.
    assert!(p > r && m > 4.0 * p);
}

#[test]
fn table2_prismatic_gmi_by_an_independent_computation() {
    // Independent of the polytope code: vol = 8 · 0.25³ / |det A_d| with
    // A_d's rows the unit legs, each leg built here from the geometry.
    let alpha = [0.0, 2.0 * PI / 3.0, 4.0 * PI / 3.0];
    let g = gmi_with(
        WORKSPACE,
        &[15, 15, 15],
        |p| {
            let rows: Vec<[f64; 3]> = alpha
                .iter()
                .map(|&a: &f64| {
                    let (s, c) = a.sin_cos();
                    let w = [p[0] - 0.3 * c, p[1] - 0.3 * s, p[2]];
                    let ew = -s * w[0] + c * w[1];
                    let leg = [w[0] + s * ew, w[1] - c * ew, w[2]];
                    let n = (leg[0] * leg[0] + leg[1] * leg[1] + leg[2] * leg[2]).sqrt();
                    [leg[0] / n, leg[1] / n, leg[2] / n]
                })
                .collect();
            let det = nalgebra::Matrix3::from_fn(|i, j| rows[i][j]).determinant();
            Ok(8.0 * 0.25f64.powi(3) / det.abs())
        },
        &|_, _| {},
    )
    .unwrap();
    let model = rpc3_gmi(
        &Rpc3::default(),
        Actuation::Prismatic,
        &Actuation::Prismatic.default_limits(),
        PolytopeKind::Sum,
        WORKSPACE,
        [15, 15, 15],
        &|_, _| {},
    )
    .unwrap();
    assert_relative_eq!(g.gmi, model.gmi, max_relative = 1e-12);
}

#[test]
fn table2_mixed_value_is_bounded_below_by_brunn_minkowski() {
    // vol(A ⊕ B) ≥ (vol(A)^⅓ + vol(B)^⅓)³ at every pose, so the mean over
    // the workspace is at least the mean of that bound — which is already
    // above the printed 0.9536 (docs/VALIDATION.md).
    let r = Rpc3::default();
    let a = Actuation::Mixed;
    let lim = a.default_limits();
    let bound = gmi_with(
        WORKSPACE,
        &[11, 11, 11],
        |p| {
            let i = r
                .velocity_model(manipulab_core::pose::three(p), a, &lim)?
                .indices(PolytopeKind::Sum)?;
            let (x, y) = (i.group_volumes[0].volume, i.group_volumes[1].volume);
            assert!(i.summary.volume >= (x.cbrt() + y.cbrt()).powi(3) * (1.0 - 1e-12));
            Ok((x.cbrt() + y.cbrt()).powi(3))
        },
        &|_, _| {},
    )
    .unwrap();
    assert!(bound.gmi > 1.7, "{}", bound.gmi);
    let printed_mixed = 0.9536;
    assert!(
        bound.gmi / printed_mixed > 1.7,
        "the bound exceeds the printed value"
    );
}
