//! Workspace benchmark: the GMI of the mixed 3-RPC on a 41³ grid.
#![allow(missing_docs, clippy::expect_used)]

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use manipulab::PolytopeKind;
use manipulab::analysis::rpc3_gmi;
use manipulab::robots::rpc3::{Actuation, Rpc3, Workspace};

fn gmi(c: &mut Criterion) {
    let r = Rpc3::default();
    let mut g = c.benchmark_group("gmi");
    g.sample_size(20).measurement_time(Duration::from_secs(8));
    for a in [Actuation::Prismatic, Actuation::Mixed] {
        let l = a.default_limits();
        g.bench_function(format!("rpc3_{a}/41x41x41"), |b| {
            b.iter(|| {
                rpc3_gmi(
                    &r,
                    a,
                    &l,
                    PolytopeKind::Sum,
                    Workspace::default(),
                    black_box([41, 41, 41]),
                    &|_, _| {},
                )
            });
        });
    }
    g.finish();
}

criterion_group!(benches, gmi);
criterion_main!(benches);
