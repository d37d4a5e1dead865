//! A described mechanism against the built-in it describes, in one run:
//! the 3-RPC written in the format (assets/mechanisms/rpc3.toml) and the
//! built-in `rpc3`, per pose (`m`, μ and ζ with the interference check)
//! and over the GMI's 41³ grid; an atlas over each (a design of the file
//! is its tape at other values, not a compile); and what compiling the
//! file costs.
#![allow(missing_docs, clippy::expect_used)]

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use manipulab_core::PolytopeKind;
use manipulab_core::described::Described;
use manipulab_core::interference::BodySizes;
use manipulab_core::mechanism::{Data, Measure, Mechanism};
use manipulab_core::robots::rpc3::Rpc3Mechanism;

const RPC3: &str = include_str!("../../../assets/mechanisms/rpc3.toml");

fn pair() -> [(&'static str, Box<dyn Mechanism>); 2] {
    [
        ("builtin", Box::new(Rpc3Mechanism::default())),
        (
            "file",
            Box::new(Described::from_text(RPC3, "rpc3.toml").expect("the asset compiles")),
        ),
    ]
}

fn per_pose(c: &mut Criterion) {
    let bodies = BodySizes::default();
    let mut g = c.benchmark_group("described/rpc3_mixed_per_pose");
    for (name, m) in pair() {
        let limits = m.default_limits();
        let measure = Measure::new(m.as_ref(), &limits, PolytopeKind::Sum, Some(&bodies))
            .expect("a good measure");
        // One workspace for every pose, as the GMI's pieces keep one.
        let mut data = Data::new();
        g.bench_function(name, |b| {
            b.iter(|| m.summary(&mut data, black_box(&[0.02, -0.03, 0.5]), &measure));
        });
    }
    g.finish();
}

const GOUGH_STEWART: &str = include_str!("../../../assets/mechanisms/gough-stewart.toml");

/// The Gough–Stewart platform from its file (issue #37, item 6), per pose:
/// the inverse kinematics, the exact Jacobian and the 6-D polytope's `m`
/// (`volume`, the GMI's), its summary (`m`, μmin, μmax), and the summary
/// with its two parts (`report`: the velocity model too, as `index` has
/// it), with the interference check of its six legs.
fn gough_stewart(c: &mut Criterion) {
    let bodies = BodySizes::default();
    let m = Described::from_text(GOUGH_STEWART, "gough-stewart.toml").expect("the asset compiles");
    let limits = m.default_limits();
    let measure =
        Measure::new(&m, &limits, PolytopeKind::Sum, Some(&bodies)).expect("a good measure");
    let pose = [0.02, -0.03, 0.62, 0.1, -0.05, 0.08];
    let mut g = c.benchmark_group("described/gough_stewart_per_pose");
    let mut data = Data::new();
    g.bench_function("volume", |b| {
        b.iter(|| m.volume(&mut data, black_box(&pose), &measure));
    });
    g.bench_function("summary", |b| {
        b.iter(|| m.summary(&mut data, black_box(&pose), &measure));
    });
    g.bench_function("summary_and_parts", |b| {
        b.iter(|| {
            let s = m.summary(&mut data, black_box(&pose), &measure);
            let model = m
                .velocity_model(black_box(&pose), &limits)
                .expect("reachable");
            let parts: Vec<_> = m
                .parts()
                .iter()
                .map(|p| model.part_summary(PolytopeKind::Sum, Some(&p.rows[..])))
                .collect();
            (s, parts)
        });
    });
    // The per-pose entry with the parts: one solve, the 6-D polytope's
    // summary and its projection on each part (`Want::Parts`).
    g.bench_function("parts", |b| {
        b.iter(|| {
            m.evaluate(
                &mut data,
                black_box(&pose),
                &measure,
                manipulab_core::mechanism::Want::Parts(m.parts()),
            )
        });
    });
    // As `index` has it: one solve for the report (the summary, the
    // velocity model and the bodies), the parts from its model.
    g.bench_function("report_and_parts", |b| {
        b.iter(|| {
            let r = m.report(black_box(&pose), &measure).expect("reachable");
            let model = r.model.as_ref().expect("a model");
            let parts: Vec<_> = m
                .parts()
                .iter()
                .map(|p| model.part_summary(PolytopeKind::Sum, Some(&p.rows[..])))
                .collect();
            (r.summary.is_ok(), parts)
        });
    });
    g.finish();
}

fn gmi(c: &mut Criterion) {
    let bodies = BodySizes::default();
    let mut g = c.benchmark_group("described/rpc3_mixed_gmi");
    g.sample_size(20).measurement_time(Duration::from_secs(8));
    for (name, m) in pair() {
        let limits = m.default_limits();
        let measure = Measure::new(m.as_ref(), &limits, PolytopeKind::Sum, Some(&bodies))
            .expect("a good measure");
        g.bench_function(format!("{name}/41x41x41"), |b| {
            b.iter(|| {
                manipulab_core::analysis::gmi(
                    m.as_ref(),
                    &measure,
                    m.workspace(),
                    black_box(&[41, 41, 41]),
                    &|_, _| {},
                )
            });
        });
    }
    g.finish();
}

/// The atlas of issue #36's figure (100 × 100 designs, one pose each:
/// what a design costs) and the 21 × 21 atlas over 11³ poses, for the
/// built-in and the file in one run.
fn atlas(c: &mut Criterion) {
    use manipulab_core::atlas::{AtlasJob, Vary};
    let mut g = c.benchmark_group("described/rpc3_mixed_atlas");
    g.sample_size(10).measurement_time(Duration::from_secs(8));
    for (name, m) in pair() {
        for (designs, grid) in [(100, [1, 1, 1]), (21, [11, 11, 11])] {
            let job = AtlasJob {
                design: m.design(),
                vary: [
                    Vary::parse(&format!("r_a=0.3:0.6:{designs}")).expect("vary"),
                    Vary::parse(&format!("r_b=0.1:0.3:{designs}")).expect("vary"),
                ],
                limits: m.default_limits(),
                polytope: PolytopeKind::Sum,
                workspace: m.workspace(),
                grid: grid.to_vec(),
                bodies: BodySizes::default(),
            };
            let label = format!(
                "{name}/{designs}x{designs}_designs/{}x{}x{}",
                grid[0], grid[1], grid[2]
            );
            g.bench_function(label, |b| {
                b.iter(|| {
                    job.run(
                        &std::sync::atomic::AtomicBool::new(false),
                        black_box(&|_, _| {}),
                    )
                    .expect("the atlas runs")
                });
            });
        }
    }
    g.finish();
}

fn compile(c: &mut Criterion) {
    c.bench_function("described/compile_rpc3", |b| {
        b.iter(|| Described::from_text(black_box(RPC3), "rpc3.toml"));
    });
    // The file grown by one-line quantities to about 0.25 and 1 MB (issue
    // #34: the compile was quadratic in the size, minutes for 1 MB).
    let mut g = c.benchmark_group("described/compile_grown");
    g.sample_size(10);
    for n in [22_000, 90_000] {
        let extra: String = (0..n).map(|i| format!("k{i}=\"x\"\n")).collect();
        let text = RPC3.replacen("[quantities]\n", &format!("[quantities]\n{extra}"), 1);
        g.bench_function(format!("{} KB", text.len() / 1000), |b| {
            b.iter(|| Described::from_text(black_box(&text), "grown.toml"));
        });
    }
    g.finish();
}

criterion_group!(benches, per_pose, gough_stewart, gmi, atlas, compile);
criterion_main!(benches);
