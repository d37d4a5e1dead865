//! Polytope benchmarks: the full mixed polytope of a 3×6 Jacobian, and
//! the n-D code's on 6×6 and 6×12 ones (issue #37).
//!
//! `scripts/bench-kernels` runs these beside pycapacity on the same
//! Jacobian (written to `$MANIPULAB_BENCH_JACOBIAN` when it is set).
#![allow(missing_docs, clippy::expect_used)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use manipulab_core::PolytopeKind;
use manipulab_core::mechanism::{Measure, Mechanism as _};
use manipulab_core::polytope::{Boundary, Zonotope};
use manipulab_core::robots::rpc3::{Actuation, Rpc3, Rpc3Mechanism};
use nalgebra::DMatrix;

/// The mixed 3-RPC's [J_d | J_θ] at an off-axis pose, and its limits.
fn mixed_jacobian() -> (DMatrix<f64>, Vec<manipulab_core::Limit>) {
    let a = Actuation::Mixed;
    let m = Rpc3::default()
        .velocity_model([0.03, -0.02, 0.47], a, &a.default_limits())
        .expect("reachable pose");
    let j = DMatrix::from_fn(3, 6, |r, c| m.groups[c / 3].jacobian[(r, c % 3)]);
    (j, a.default_limits())
}

/// The Gough–Stewart platform's 6×6 forward Jacobian, and beside it the
/// 6-RUS hexapod's at its own pose: a 6×12 mixed Jacobian (two groups of
/// six), from the bundled files.
fn six_dof_jacobians() -> (DMatrix<f64>, DMatrix<f64>, Vec<manipulab_core::Limit>) {
    use manipulab_core::described::Described;
    let of = |text: &str, name: &str, pose: &[f64]| {
        let m = Described::from_text(text, name).expect("the asset compiles");
        let model = m
            .velocity_model(pose, &m.default_limits())
            .expect("reachable pose");
        (model.groups[0].jacobian.clone(), m.default_limits())
    };
    let (a, la) = of(
        include_str!("../../../assets/mechanisms/gough-stewart.toml"),
        "gough-stewart.toml",
        &[0.02, -0.03, 0.62, 0.1, -0.05, 0.08],
    );
    let (b, lb) = of(
        include_str!("../../../assets/mechanisms/hexapod-rus.toml"),
        "hexapod-rus.toml",
        &[0.01, 0.02, 0.42, -0.05, 0.04, 0.06],
    );
    let wide = DMatrix::from_fn(6, 12, |r, c| if c < 6 { a[(r, c)] } else { b[(r, c - 6)] });
    let limits = la.into_iter().chain(lb).collect();
    (a, wide, limits)
}

/// A Jacobian and its limits as JSON, for the comparison with pycapacity
/// (`name`.json beside `$MANIPULAB_BENCH_JACOBIAN`).
fn write_jacobian_as(name: &str, j: &DMatrix<f64>, lim: &[manipulab_core::Limit]) {
    let Some(path) = std::env::var_os("MANIPULAB_BENCH_JACOBIAN") else {
        return;
    };
    let path = std::path::Path::new(&path).with_file_name(format!("{name}.json"));
    let rows: Vec<Vec<f64>> = (0..j.nrows())
        .map(|r| (0..j.ncols()).map(|c| j[(r, c)]).collect())
        .collect();
    let text = serde_json::json!({
        "jacobian": rows,
        "dq_min": lim.iter().map(|l| l.min).collect::<Vec<_>>(),
        "dq_max": lim.iter().map(|l| l.max).collect::<Vec<_>>(),
    });
    std::fs::write(path, text.to_string()).expect("write the Jacobian");
}

/// The Jacobian and limits as JSON, for the comparison with pycapacity.
fn write_jacobian(j: &DMatrix<f64>, lim: &[manipulab_core::Limit]) {
    let Some(path) = std::env::var_os("MANIPULAB_BENCH_JACOBIAN") else {
        return;
    };
    let rows: Vec<Vec<f64>> = (0..j.nrows())
        .map(|r| (0..j.ncols()).map(|c| j[(r, c)]).collect())
        .collect();
    let z = Zonotope::from_jacobian(j, lim).expect("valid");
    let s = z.summary();
    let text = serde_json::json!({
        "jacobian": rows,
        "dq_min": lim.iter().map(|l| l.min).collect::<Vec<_>>(),
        "dq_max": lim.iter().map(|l| l.max).collect::<Vec<_>>(),
        "volume": s.volume,
        "vertices": s.vertices,
        "facets": s.facets,
    });
    std::fs::write(path, text.to_string()).expect("write the Jacobian");
}

fn polytope(c: &mut Criterion) {
    let (j, lim) = mixed_jacobian();
    write_jacobian(&j, &lim);
    let mut g = c.benchmark_group("mixed_3x6");
    // From the Jacobian: the zonotope built, then volume, facets, μmin, μmax.
    g.bench_function("summary", |b| {
        b.iter(|| Zonotope::from_jacobian(black_box(&j), black_box(&lim)).map(|z| z.summary()));
    });
    let z = Zonotope::from_jacobian(&j, &lim).expect("valid");
    g.bench_function("volume", |b| b.iter(|| black_box(&z).volume()));
    // Vertices with their actuator signs and facet polygons, a new boundary.
    g.bench_function("boundary", |b| b.iter(|| black_box(&z).boundary()));
    // The same into the caller's buffers (the renderer's and a sweep's way).
    let mut out = Boundary::default();
    g.bench_function("boundary_into", |b| {
        b.iter(|| black_box(&z).boundary_into(black_box(&mut out)));
    });
    g.bench_function("mesh", |b| b.iter(|| black_box(&z).mesh()));
    g.finish();
    // Through the one per-pose evaluation, as the app's readouts ask.
    let m = Rpc3Mechanism::default();
    let l = Actuation::Mixed.default_limits();
    let sum = Measure::new(&m, &l, PolytopeKind::Sum, None).expect("a good measure");
    c.bench_function("rpc3_mixed/indices from pose (sum)", |b| {
        b.iter(|| m.indices(black_box(&[0.03, -0.02, 0.47]), &sum));
    });
    let consistent = Measure::new(&m, &l, PolytopeKind::Consistent, None).expect("a good measure");
    c.bench_function(
        "rpc3_mixed/indices from pose (consistent, parry3d hull)",
        |b| {
            b.iter(|| m.indices(black_box(&[0.03, -0.02, 0.47]), &consistent));
        },
    );
}

/// The n-D code on a 6×6 Jacobian (a parallelotope: the Gough–Stewart
/// platform's) and a 6×12 one (two hexapods' side by side, 2 048 vertices
/// and 1 584 facets): the summary from the Jacobian, and the 6×12's full
/// boundary (its vertices with their actuator signs and its facets).
fn n_dimensional(c: &mut Criterion) {
    use manipulab_core::polytope::nd::ZonotopeN;
    let (six, wide, lim) = six_dof_jacobians();
    write_jacobian_as("nd_6x6", &six, &lim[..6]);
    write_jacobian_as("nd_6x12", &wide, &lim);
    let mut g = c.benchmark_group("nd");
    g.bench_function("6x6/summary", |b| {
        b.iter(|| {
            ZonotopeN::from_jacobian(black_box(&six), black_box(&lim[..6]))
                .and_then(|z| z.summary())
        });
    });
    g.bench_function("6x12/summary", |b| {
        b.iter(|| {
            ZonotopeN::from_jacobian(black_box(&wide), black_box(&lim)).and_then(|z| z.summary())
        });
    });
    let z = ZonotopeN::from_jacobian(&wide, &lim).expect("valid");
    let (v, f) = (
        z.vertices().expect("bounded").len(),
        z.facets().expect("bounded").len(),
    );
    assert_eq!((v, f), (2048, 1584), "general position");
    g.bench_function("6x12/boundary", |b| {
        b.iter(|| (black_box(&z).vertices(), black_box(&z).facets()));
    });
    g.finish();
}

criterion_group!(benches, polytope, n_dimensional);
criterion_main!(benches);
