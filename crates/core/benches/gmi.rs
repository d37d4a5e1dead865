//! Workspace benchmarks: the GMI of the 3-RPC on a 41³ grid, and the
//! design atlas (21 × 21 designs over an 11³ grid each, issue #15).
#![allow(missing_docs, clippy::expect_used)]

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use manipulab_core::PolytopeKind;
use manipulab_core::robots::rpc3::gmi as rpc3_gmi;
use manipulab_core::robots::rpc3::{Actuation, Rpc3, WORKSPACE};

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
                    WORKSPACE,
                    black_box([41, 41, 41]),
                    &|_, _| {},
                )
            });
        });
    }
    g.finish();
}

/// GMI as `manipulab gmi` computes it: with the interference check at
/// every sample (the default bodies; the paper's workspace is free).
fn gmi_with_interference(c: &mut Criterion) {
    use manipulab_core::interference::BodySizes;
    use manipulab_core::mechanism::Measure;
    use manipulab_core::robots::rpc3::Rpc3Mechanism;
    let m = Rpc3Mechanism::default();
    let limits = Actuation::Mixed.default_limits();
    let bodies = BodySizes::default();
    let measure =
        Measure::new(&m, &limits, PolytopeKind::Sum, Some(&bodies)).expect("a good measure");
    let mut g = c.benchmark_group("gmi");
    g.sample_size(20);
    g.bench_function("rpc3_mixed_with_interference/41x41x41", |b| {
        b.iter(|| {
            manipulab_core::analysis::gmi(
                &m,
                &measure,
                WORKSPACE,
                black_box(&[41, 41, 41]),
                &|_, _| {},
            )
        });
    });
    g.finish();
}

fn atlas(c: &mut Criterion) {
    use manipulab_core::atlas::{AtlasJob, Vary};
    use manipulab_core::mechanism::Mechanism;
    use manipulab_core::robots::rpc3::Rpc3Mechanism;
    let job = AtlasJob {
        design: Rpc3Mechanism::default().design(),
        vary: [
            Vary::parse("r_b=0.1:0.3:21").expect("vary"),
            Vary::parse("r_a=0.4:0.6:21").expect("vary"),
        ],
        limits: Actuation::Mixed.default_limits(),
        polytope: PolytopeKind::Sum,
        workspace: WORKSPACE,
        grid: vec![11, 11, 11],
        bodies: Default::default(),
    };
    let mut g = c.benchmark_group("atlas");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    g.bench_function("rpc3_mixed/21x21_designs/11x11x11", |b| {
        b.iter(|| {
            job.run(
                &std::sync::atomic::AtomicBool::new(false),
                black_box(&|_, _| {}),
            )
        });
    });
    g.finish();
}

/// The per-pose clearance the atlas and `gmi` run at every sample, beside
/// the per-pose velocity model and polytope volume it joins.
fn clearance(c: &mut Criterion) {
    use manipulab_core::interference::{BodySizes, Sizes};
    use manipulab_core::mechanism::check_scene;
    use manipulab_core::mechanism::{Measure, Mechanism};
    use manipulab_core::robots::pu3rpr::Pu3rprMechanism;
    use manipulab_core::robots::rpc3::Rpc3Mechanism;
    // The bodies as the app draws them (solved without the joint limits)
    // and their check, as the one evaluation makes it.
    let check =
        |m: &dyn Mechanism, p, sizes: &Sizes| check_scene(&m.bodies(p, sizes), sizes.margin);
    let m = Rpc3Mechanism::default();
    let pu = Pu3rprMechanism::default();
    let sizes = BodySizes::default().resolve(m.body_sizes());
    let pu_sizes = BodySizes::default().resolve(pu.body_sizes());
    let limits = Actuation::Mixed.default_limits();
    let p = [0.03, -0.02, 0.5];
    let mut g = c.benchmark_group("per_pose");
    g.bench_function("rpc3_interference_check", |b| {
        b.iter(|| check(&m, black_box(&p), &sizes));
    });
    g.bench_function("rpc3_min_clearance", |b| {
        b.iter(|| m.bodies(black_box(&p), &sizes).min_clearance());
    });
    g.bench_function("pu3rpr_interference_check", |b| {
        b.iter(|| check(&pu, black_box(&[0.55, 0.1, -0.2]), &pu_sizes));
    });
    let paper = Measure::new(&m, &limits, PolytopeKind::Sum, None).expect("a good measure");
    let mut data = manipulab_core::mechanism::Data::new();
    g.bench_function("rpc3_mixed_volume", |b| {
        b.iter(|| m.volume(&mut data, black_box(&p), &paper));
    });
    g.finish();
}

criterion_group!(benches, gmi, gmi_with_interference, atlas, clearance);
criterion_main!(benches);
