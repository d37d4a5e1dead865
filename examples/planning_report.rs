//! Prints the numbers of docs/PLANNING.md:
//! `cargo run --release --example planning_report`.

use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use manipulab::planning::{GaParams, Meshgrid, Method, NullSpace, Planner, Problem, Scenario, Xi};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    println!("Formulation P: V against constant k_d (ξ = ones)");
    println!(
        "| k_d | V (n = 0) | kinetic | V (n = 1) | n/m part | max |z err| (m) | max |α err| (rad) | max |β err| (rad) |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for i in 0..=20 {
        let kd = f64::from(i) * 0.05;
        let p = |n: f64| NullSpace {
            scenario: Scenario {
                n,
                ..Scenario::default()
            },
            xi: Xi::Ones,
            per_stage: false,
            kd_range: [0.0, 1.0],
            levels: 21,
        };
        let (a, b) = (p(0.0).simulate(&[kd]), p(1.0).simulate(&[kd]));
        match (a, b) {
            (Some(a), Some(b)) => println!(
                "| {kd:.2} | {:.6} | {:.6} | {:.6} | {:.6} | {:.2e} | {:.2e} | {:.2e} |",
                a.cost.total(),
                a.cost.kinetic,
                b.cost.total(),
                b.cost.manipulability,
                a.tracking_error[0],
                a.tracking_error[1],
                a.tracking_error[2]
            ),
            _ => println!("| {kd:.2} | infeasible | | | | | | |"),
        }
    }
    for n in [0.0, 1.0, 5.0] {
        let m = Meshgrid::beta(Scenario {
            n,
            ..Scenario::default()
        });
        let p = Arc::new(Problem::Meshgrid(m.grid()?));
        let plan = Planner::new(p, Method::Dp, &GaParams::default())?
            .run(&AtomicBool::new(false), |_| {})?;
        let betas: Vec<String> = plan
            .trajectory
            .poses
            .iter()
            .map(|x| format!("{:.4}", x[2]))
            .collect();
        println!(
            "R n={n}: V={:.6} kin={:.6} man={:.6} beta=[{}]",
            plan.cost,
            plan.kinetic_energy,
            plan.manipulability_term,
            betas.join(", ")
        );
    }
    println!("\nDP against GA-DP (formulation R, N = 20)");
    println!(
        "| free | S | n | DP V | DP transitions | DP ms | GA V (seeds 1–5) | worst gap | seeds within 0.1 % | evaluations to 0.1 % (median) | ms to 0.1 % (median) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    for (free, levels) in [
        (vec![(2usize, [-0.35, 0.35])], 41usize),
        (vec![(1, [-0.1, 0.3]), (2, [-0.35, 0.35])], 15),
    ] {
        for n in [0.0, 1.0, 5.0] {
            let mut m = Meshgrid::beta(Scenario {
                n,
                ..Scenario::default()
            });
            m.free = free.clone();
            m.levels = levels;
            let p = Arc::new(Problem::Meshgrid(m.grid()?));
            let dp = Planner::new(Arc::clone(&p), Method::Dp, &GaParams::default())?
                .run(&AtomicBool::new(false), |_| {})?;
            let mut costs = Vec::new();
            let mut evals = Vec::new();
            let mut ms = Vec::new();
            for seed in 1..=5 {
                let ga = GaParams {
                    seed,
                    population: 120,
                    generations: 1500,
                    stall: 300,
                    ..GaParams::default()
                };
                // The first generation whose best is within 0.1 % of DP's V.
                let mut reached = None;
                let g = Planner::new(Arc::clone(&p), Method::Ga, &ga)?.run(
                    &AtomicBool::new(false),
                    |e| {
                        if reached.is_none() && e.best <= dp.cost * 1.001 {
                            reached = Some((e.evaluations, e.elapsed_ms));
                        }
                    },
                )?;
                costs.push(g.cost);
                if let Some((ev, t)) = reached {
                    evals.push(ev);
                    ms.push(t);
                }
            }
            evals.sort_unstable();
            ms.sort_by(f64::total_cmp);
            let hits = evals.len();
            let worst = costs.iter().copied().fold(0.0, f64::max);
            let names = if free.len() == 1 { "β" } else { "α, β" };
            let cs: Vec<String> = costs.iter().map(|c| format!("{c:.6}")).collect();
            let median = |v: &[f64]| {
                if v.is_empty() {
                    f64::NAN
                } else {
                    v[v.len() / 2]
                }
            };
            let ev: Vec<f64> = evals.iter().map(|&e| e as f64).collect();
            println!(
                "| {names} | {levels} | {n} | {:.6} | {} | {:.1} | {} | {:+.2} % | {hits}/5 | {:.0} | {:.1} |",
                dp.cost,
                dp.evaluations,
                dp.wall_ms,
                cs.join(", "),
                100.0 * (worst - dp.cost) / dp.cost,
                median(&ev),
                median(&ms)
            );
        }
    }
    Ok(())
}
