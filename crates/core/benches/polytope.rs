//! Polytope benchmarks: the full mixed polytope of a 3×6 Jacobian.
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

criterion_group!(benches, polytope);
criterion_main!(benches);
