//! Polytope benchmarks: the full mixed polytope of a 3×6 Jacobian.
#![allow(missing_docs, clippy::expect_used)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use manipulab::PolytopeKind;
use manipulab::polytope::Zonotope;
use manipulab::robots::rpc3::{Actuation, Rpc3};
use nalgebra::DMatrix;

/// The mixed 3-RPC's [J_d | J_θ] at an off-axis pose, and its limits.
fn mixed_jacobian() -> (DMatrix<f64>, Vec<manipulab::Limit>) {
    let a = Actuation::Mixed;
    let m = Rpc3::default()
        .velocity_model([0.03, -0.02, 0.47], a, &a.default_limits())
        .expect("reachable pose");
    let j = DMatrix::from_fn(3, 6, |r, c| m.groups[c / 3].jacobian[(r, c % 3)]);
    (j, a.default_limits())
}

fn polytope(c: &mut Criterion) {
    let (j, lim) = mixed_jacobian();
    c.bench_function("mixed_3x6/summary (volume, facets, μmin, μmax)", |b| {
        b.iter(|| Zonotope::from_jacobian(black_box(&j), black_box(&lim)).map(|z| z.summary()));
    });
    let z = Zonotope::from_jacobian(&j, &lim).expect("valid");
    c.bench_function("mixed_3x6/volume", |b| b.iter(|| black_box(&z).volume()));
    c.bench_function(
        "mixed_3x6/boundary (vertices with signs, facet polygons)",
        |b| {
            b.iter(|| black_box(&z).boundary());
        },
    );
    c.bench_function("mixed_3x6/mesh", |b| b.iter(|| black_box(&z).mesh()));
    let r = Rpc3::default();
    let a = Actuation::Mixed;
    let l = a.default_limits();
    c.bench_function("rpc3_mixed/indices from pose (sum)", |b| {
        b.iter(|| r.indices(black_box([0.03, -0.02, 0.47]), a, &l, PolytopeKind::Sum));
    });
    c.bench_function(
        "rpc3_mixed/indices from pose (consistent, parry3d hull)",
        |b| {
            b.iter(|| {
                r.indices(
                    black_box([0.03, -0.02, 0.47]),
                    a,
                    &l,
                    PolytopeKind::Consistent,
                )
            });
        },
    );
}

criterion_group!(benches, polytope);
criterion_main!(benches);
