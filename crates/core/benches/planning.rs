//! Planning benchmarks: DP for formulation R (N = 20, S = 41) and GA-DP
//! beside it, for one and two free pose coordinates.
#![allow(missing_docs, clippy::expect_used)]

use std::hint::black_box;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use criterion::{Criterion, criterion_group, criterion_main};
use manipulab_core::planning::{GaParams, Meshgrid, Method, Planner, Problem, Scenario};

fn problem(free: Vec<(usize, [f64; 2])>, levels: usize, n: f64) -> Arc<Problem> {
    let mut m = Meshgrid::beta(Scenario {
        n,
        ..Scenario::default()
    });
    m.free = free;
    m.levels = levels;
    Arc::new(Problem::Meshgrid(m.grid().expect("feasible grid")))
}

fn solve(p: &Arc<Problem>, method: Method) -> f64 {
    let ga = GaParams {
        population: 120,
        generations: 1500,
        stall: 300,
        ..GaParams::default()
    };
    Planner::new(Arc::clone(p), method, &ga)
        .expect("solver")
        .run(&AtomicBool::new(false), |_| {})
        .expect("plan")
        .cost
}

fn planning(c: &mut Criterion) {
    let mut g = c.benchmark_group("plan_R");
    g.sample_size(20);
    let one = problem(vec![(2, [-0.35, 0.35])], 41, 5.0);
    g.bench_function("grid/N20_S41 (IK and m at 861 nodes)", |b| {
        b.iter(|| problem(black_box(vec![(2, [-0.35, 0.35])]), 41, 5.0));
    });
    g.bench_function("dp/beta/N20_S41", |b| {
        b.iter(|| solve(black_box(&one), Method::Dp));
    });
    g.bench_function("ga/beta/N20_S41", |b| {
        b.iter(|| solve(black_box(&one), Method::Ga));
    });
    // Issue #14's target: α and β free on 41 levels each, N = 20, n = 5
    // (1681 states per stage, 5.6·10⁷ transitions without pruning).
    let two41 = problem(vec![(1, [-0.35, 0.35]), (2, [-0.35, 0.35])], 41, 5.0);
    g.bench_function("dp/alpha_beta/N20_S41", |b| {
        b.iter(|| solve(black_box(&two41), Method::Dp));
    });
    let two = problem(vec![(1, [-0.1, 0.3]), (2, [-0.35, 0.35])], 15, 5.0);
    g.bench_function("dp/alpha_beta/N20_S15", |b| {
        b.iter(|| solve(black_box(&two), Method::Dp));
    });
    g.bench_function("ga/alpha_beta/N20_S15", |b| {
        b.iter(|| solve(black_box(&two), Method::Ga));
    });
    g.finish();
}

criterion_group!(benches, planning);
criterion_main!(benches);
