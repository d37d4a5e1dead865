//! GA-DP against DP (issue #14): success rates of GA-DP with the CLI's and
//! the app's defaults over seeds, and the crossover table of
//! docs/PLANNING.md.
//!
//! `cargo run --release --example ga_success [-- SEEDS [crossover]]`
//! (default 20 seeds; `crossover` adds the S × N sweep, 10 seeds each).
//! Timing is wall time of each solve on this machine (medians); it is a
//! report, not a test.

#![allow(clippy::expect_used, clippy::cast_precision_loss)]

use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

use manipulab::planning::{GaParams, Meshgrid, Method, Plan, Planner, Problem, Scenario};

fn grid(free: &[(usize, [f64; 2])], levels: usize, stages: usize, n: f64) -> Arc<Problem> {
    let mut m = Meshgrid::beta(Scenario {
        n,
        stages,
        ..Scenario::default()
    });
    m.free = free.to_vec();
    m.levels = levels;
    Arc::new(Problem::Meshgrid(m.grid().expect("feasible grid")))
}

fn solve(p: &Arc<Problem>, method: Method, ga: &GaParams) -> (Plan, f64) {
    let t = Instant::now();
    let plan = Planner::new(Arc::clone(p), method, ga)
        .expect("solver")
        .run(&AtomicBool::new(false), |_| {})
        .expect("plan");
    (plan, t.elapsed().as_secs_f64() * 1e3)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

const BETA: (usize, [f64; 2]) = (2, [-0.35, 0.35]);
const ALPHA: (usize, [f64; 2]) = (1, [-0.35, 0.35]);

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let seeds: u64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(20);
    let crossover = args.iter().any(|a| a == "crossover");
    println!("GA-DP (defaults) within 0.1 % of DP, S = 41, N = 20, seeds 1–{seeds}");
    println!(
        "| free | n | DP V | memetic GA-DP (default) | plain GA (refine 0) | median time memetic / plain / DP (ms) |"
    );
    println!("|---|---|---|---|---|---|");
    for (name, free) in [("β", vec![BETA]), ("α, β", vec![ALPHA, BETA])] {
        for n in [0.0, 1.0, 5.0] {
            let p = grid(&free, 41, 20, n);
            let (dp, dp_ms) = solve(&p, Method::Dp, &GaParams::default());
            let mut rates = Vec::new();
            let mut times = Vec::new();
            for refine in [GaParams::default().refine, 0] {
                let mut ok = 0;
                let mut t = Vec::new();
                for seed in 1..=seeds {
                    let ga = GaParams {
                        seed,
                        refine,
                        ..GaParams::default()
                    };
                    let (plan, ms) = solve(&p, Method::Ga, &ga);
                    t.push(ms);
                    if plan.cost <= dp.cost * 1.001 {
                        ok += 1;
                    }
                }
                rates.push(ok);
                times.push(median(t));
            }
            println!(
                "| {name} | {n} | {:.6} | {} of {seeds} | {} of {seeds} | {:.1} / {:.1} / {:.1} |",
                dp.cost, rates[0], rates[1], times[0], times[1], dp_ms
            );
        }
    }
    if !crossover {
        return;
    }
    println!();
    println!("Crossover: DP against GA-DP (defaults), n = 5, 10 seeds");
    println!(
        "| free | S | N | states | DP time (ms) | DP memory (MB) | GA-DP median time (ms) | GA-DP median gap | within 0.1 % |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for (name, free) in [("β", vec![BETA]), ("α, β", vec![ALPHA, BETA])] {
        for s in [15usize, 25, 41, 61, 81] {
            for stages in [20usize, 40] {
                let states = s.pow(free.len() as u32);
                let p = grid(&free, s, stages, 5.0);
                let (dp, dp_ms) = solve(&p, Method::Dp, &GaParams::default());
                // Grid nodes (pose, joints, m) and the DP's cost and
                // predecessor per node.
                let mb = ((stages + 1) * states * manipulab::planning::NODE_BYTES) as f64 / 1e6;
                let mut t = Vec::new();
                let mut gaps = Vec::new();
                let mut ok = 0;
                for seed in 1..=10 {
                    let ga = GaParams {
                        seed,
                        ..GaParams::default()
                    };
                    let (plan, ms) = solve(&p, Method::Ga, &ga);
                    t.push(ms);
                    let gap = plan.cost / dp.cost - 1.0;
                    gaps.push(gap);
                    if gap <= 1e-3 {
                        ok += 1;
                    }
                }
                println!(
                    "| {name} | {s} | {stages} | {states} | {dp_ms:.1} | {mb:.1} | {:.1} | {:.3} % | {ok} of 10 |",
                    median(t),
                    median(gaps) * 100.0
                );
            }
        }
    }
}
