//! Trajectory planning: formulations P and R, DP, GA-DP and brute force.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use approx::assert_relative_eq;
use manipulab_core::planning::{
    GaParams, Gain, Meshgrid, Method, NullSpace, PlanError, Planner, Problem, Scenario, Xi,
};
use manipulab_core::robots::pu3rpr::Pu3rpr;
use nalgebra::{SMatrix, SVector};

fn mesh(stages: usize, levels: usize, n: f64) -> Arc<Problem> {
    let sc = Scenario {
        stages,
        n,
        ..Scenario::default()
    };
    let mut m = Meshgrid::beta(sc);
    m.levels = levels;
    m.free = vec![(2, [-0.12, 0.12])];
    Arc::new(Problem::Meshgrid(m.grid().unwrap()))
}

fn solve(p: &Arc<Problem>, method: Method, ga: &GaParams) -> manipulab_core::planning::Plan {
    Planner::new(Arc::clone(p), method, ga)
        .unwrap()
        .run(&AtomicBool::new(false), |_| {})
        .unwrap()
}

#[test]
fn null_space_term_keeps_the_task_velocity() {
    let r = Pu3rpr::default();
    for x in [[0.5, 0.0, 0.0], [0.56, 0.1, -0.2]] {
        let j = r.inverse_jacobian(x);
        let jf = r.forward_jacobian(x).unwrap();
        let yd = SVector::<f64, 3>::new(0.1, std::f64::consts::PI / 18.0, 0.0);
        let proj = SMatrix::<f64, 4, 4>::identity() - j * jf;
        for kd in [0.0, 0.2, 1.0] {
            let ldot = j * yd + proj * SVector::<f64, 4>::repeat(1.0) * kd;
            assert_relative_eq!(jf * ldot, yd, epsilon = 1e-12);
        }
        // The projector is idempotent and of rank 1 (one degree of redundancy).
        assert_relative_eq!(proj * proj, proj, epsilon = 1e-12);
        assert_relative_eq!(proj.trace(), 1.0, epsilon = 1e-12);
    }
}

#[test]
fn dp_equals_brute_force() {
    for n in [0.0, 1.0, 5.0] {
        let p = mesh(4, 6, n);
        let dp = solve(&p, Method::Dp, &GaParams::default());
        let bf = solve(&p, Method::Brute, &GaParams::default());
        assert_relative_eq!(dp.cost, bf.cost, max_relative = 1e-12);
        assert_eq!(bf.evaluations, 6u64.pow(4));
        assert_relative_eq!(
            dp.cost,
            dp.kinetic_energy + dp.manipulability_term,
            max_relative = 1e-12
        );
        if n == 0.0 {
            assert_eq!(dp.manipulability_term, 0.0);
        }
    }
}

/// Issue #14: the genome encoding of two free coordinates against brute
/// force (every path of a 3-stage α-β grid at 4 levels: 16³ paths).
#[test]
fn dp_equals_brute_force_with_two_free_coordinates() {
    for (n, fixed_end) in [(0.0, false), (1.0, false), (5.0, true)] {
        let sc = Scenario {
            stages: 3,
            n,
            ..Scenario::default()
        };
        let mut m = Meshgrid::beta(sc);
        m.levels = 4;
        m.free = vec![(1, [-0.04, 0.04]), (2, [-0.06, 0.06])];
        m.fixed_end = fixed_end;
        let p = Arc::new(Problem::Meshgrid(m.grid().unwrap()));
        let dp = solve(&p, Method::Dp, &GaParams::default());
        let bf = solve(&p, Method::Brute, &GaParams::default());
        assert_relative_eq!(dp.cost, bf.cost, max_relative = 1e-12);
        assert_eq!(dp.genome, bf.genome, "n = {n}");
        let genes = if fixed_end { 4 } else { 6 };
        assert_eq!(bf.evaluations, 4u64.pow(genes));
    }
}

/// Bellman's recursion as the plain double loop over every source and
/// target ([`manipulab_core::planning::Grid::transition`]): the reference the
/// pruned, parallel DP must equal.
fn plain_dp(g: &manipulab_core::planning::Grid) -> f64 {
    let states = g.meshgrid.states();
    let mut cost = vec![f64::INFINITY; states];
    cost[g.start] = 0.0;
    for k in 0..g.meshgrid.scenario.stages {
        let last = k + 1 == g.meshgrid.scenario.stages;
        let mut next = vec![f64::INFINITY; states];
        for (s2, slot) in next.iter_mut().enumerate() {
            if last && g.meshgrid.fixed_end && s2 != g.start {
                continue;
            }
            for (s, &c) in cost.iter().enumerate() {
                if let Some((parts, _)) = g.transition(k, s, s2).filter(|_| c.is_finite()) {
                    *slot = slot.min(c + parts.total());
                }
            }
        }
        cost = next;
    }
    cost.into_iter().fold(f64::INFINITY, f64::min)
}

/// Issue #14: the DP that skips transitions by a joint's rate window and
/// runs on all cores gives the plain double loop's optimum (1e-12), on the
/// paper's β grid and on α and β at 41 levels.
#[test]
fn pruned_dp_equals_the_plain_double_loop() {
    for (free, levels, fixed_end) in [
        (vec![(2, [-0.35, 0.35])], 41, false),
        (vec![(2, [-0.35, 0.35])], 41, true),
        (vec![(1, [-0.35, 0.35]), (2, [-0.35, 0.35])], 41, false),
        (vec![(0, [0.45, 0.65]), (2, [-0.35, 0.35])], 15, false),
    ] {
        for n in [0.0, 1.0, 5.0] {
            let mut m = Meshgrid::beta(Scenario {
                n,
                ..Scenario::default()
            });
            m.free = free.clone();
            m.levels = levels;
            m.fixed_end = fixed_end;
            let g = m.grid().unwrap();
            let want = plain_dp(&g);
            let p = Arc::new(Problem::Meshgrid(g));
            let dp = solve(&p, Method::Dp, &GaParams::default());
            assert_relative_eq!(dp.cost, want, max_relative = 1e-12);
        }
    }
}

/// Issue #14: GA-DP with its defaults (the memetic variant) reaches DP's
/// optimum within 0.1 % on the paper's grids — β free, and α and β free,
/// S = 41, N = 20, n = 0, 1, 5 — for seeds 1–5 (docs/PLANNING.md gives
/// 20 seeds: `cargo run --release --example ga_success`). The paper's
/// plain GA (refine 0) misses on some of them, which is why the default
/// changed.
#[test]
fn default_ga_dp_reaches_the_dp_optimum() {
    let beta = (2, [-0.35, 0.35]);
    let alpha = (1, [-0.35, 0.35]);
    let mut plain_misses = 0;
    for free in [vec![beta], vec![alpha, beta]] {
        for n in [0.0, 1.0, 5.0] {
            let mut m = Meshgrid::beta(Scenario {
                n,
                ..Scenario::default()
            });
            m.free = free.clone();
            let p = Arc::new(Problem::Meshgrid(m.grid().unwrap()));
            let dp = solve(&p, Method::Dp, &GaParams::default());
            for seed in 1..=5 {
                let ga = GaParams {
                    seed,
                    ..GaParams::default()
                };
                let g = solve(&p, Method::Ga, &ga);
                assert!(
                    g.cost <= dp.cost * 1.001,
                    "free {free:?}, n = {n}, seed {seed}: V = {} against DP's {}",
                    g.cost,
                    dp.cost
                );
                assert!(g.cost >= dp.cost * (1.0 - 1e-12), "below the optimum");
                let plain = solve(&p, Method::Ga, &GaParams { refine: 0, ..ga });
                if plain.cost > dp.cost * 1.001 {
                    plain_misses += 1;
                }
            }
        }
    }
    assert!(
        plain_misses > 0,
        "the plain GA no longer misses: the test lost its contrast"
    );
}

#[test]
fn ga_reaches_the_dp_optimum_for_fixed_seeds() {
    let p = mesh(6, 7, 1.0);
    let dp = solve(&p, Method::Dp, &GaParams::default());
    for seed in [1, 2, 3] {
        let ga = GaParams {
            seed,
            ..GaParams::default()
        };
        let g = solve(&p, Method::Ga, &ga);
        assert_relative_eq!(g.cost, dp.cost, max_relative = 1e-12);
    }
}

#[test]
fn same_seed_same_result() {
    let p = mesh(10, 15, 1.0);
    let ga = GaParams {
        seed: 42,
        generations: 40,
        ..GaParams::default()
    };
    let a = solve(&p, Method::Ga, &ga);
    let b = solve(&p, Method::Ga, &ga);
    assert_eq!(
        (a.cost, &a.genome, a.evaluations),
        (b.cost, &b.genome, b.evaluations)
    );
}

#[test]
fn cancel_stops_within_one_step() {
    let p = mesh(10, 15, 1.0);
    let cancel = AtomicBool::new(false);
    let mut planner = Planner::new(
        Arc::clone(&p),
        Method::Ga,
        &GaParams {
            stall: 1000,
            ..GaParams::default()
        },
    )
    .unwrap();
    let mut seen = 0;
    let r = planner.run(&cancel, |ev| {
        seen += 1;
        assert!(ev.best <= ev.mean && ev.mean <= ev.worst);
        if ev.step == 3 {
            cancel.store(true, Ordering::Relaxed);
        }
    });
    assert_eq!(seen, 3);
    assert_eq!(r.unwrap_err(), PlanError::Cancelled);
    assert!(planner.step().is_none());
}

#[test]
fn progress_events_stream_and_dp_stage_by_stage() {
    let p = mesh(8, 9, 1.0);
    let mut planner = Planner::new(Arc::clone(&p), Method::Dp, &GaParams::default()).unwrap();
    let mut events = Vec::new();
    while let Some(e) = planner.step() {
        events.push(e);
    }
    assert_eq!(events.len(), 8);
    assert!(
        events
            .windows(2)
            .all(|w| w[1].evaluations > w[0].evaluations)
    );
    assert_eq!(events.last().unwrap().best_genome.len(), 8);
    let plan = planner.result().unwrap();
    assert_relative_eq!(plan.cost, events.last().unwrap().best, max_relative = 1e-12);
    assert_eq!(plan.trajectory.poses.len(), 9);
    assert_eq!(plan.trajectory.tracking_error, [0.0, 0.0, 0.0]);
    assert_relative_eq!(
        *plan.trajectory.cumulative_cost.last().unwrap(),
        plan.cost,
        max_relative = 1e-12
    );
}

#[test]
fn infeasible_and_inapplicable_are_clear_errors() {
    // Cables that can hardly move: no path keeps the cable speeds.
    let mut sc = Scenario {
        stages: 5,
        ..Scenario::default()
    };
    for l in &mut sc.limits {
        l.min = -0.001;
        l.max = 0.001;
    }
    let mut m = Meshgrid::beta(sc);
    m.levels = 5;
    let p = Arc::new(Problem::Meshgrid(m.grid().unwrap()));
    let e = Planner::new(Arc::clone(&p), Method::Dp, &GaParams::default())
        .unwrap()
        .run(&AtomicBool::new(false), |_| {})
        .unwrap_err();
    assert!(matches!(e, PlanError::Infeasible(_)), "{e}");
    let e = Planner::new(p, Method::Ga, &GaParams::default())
        .unwrap()
        .run(&AtomicBool::new(false), |_| {})
        .unwrap_err();
    assert!(matches!(e, PlanError::Infeasible(_)), "{e}");
    // Start out of reach.
    let mut m = Meshgrid::beta(Scenario::default());
    m.free = vec![(0, [2.0, 3.0])];
    assert!(matches!(m.grid(), Err(PlanError::Infeasible(_))));
    // Bad settings.
    assert!(
        Meshgrid::beta(Scenario {
            stages: 0,
            ..Scenario::default()
        })
        .grid()
        .is_err()
    );
    assert!(
        Meshgrid::beta(Scenario {
            n: -1.0,
            ..Scenario::default()
        })
        .grid()
        .is_err()
    );
    let mut m = Meshgrid::beta(Scenario::default());
    m.levels = 1;
    assert!(m.grid().is_err());
    // DP does not apply to formulation P; brute force refuses huge grids.
    let np = Arc::new(Problem::NullSpace(NullSpace {
        scenario: Scenario::default(),
        xi: Xi::Ones,
        per_stage: true,
        kd_range: [0.0, 1.0],
        levels: 11,
    }));
    assert!(matches!(
        Planner::new(Arc::clone(&np), Method::Dp, &GaParams::default()),
        Err(PlanError::NotApplicable(_))
    ));
    assert!(matches!(
        Planner::new(np, Method::Brute, &GaParams::default()),
        Err(PlanError::TooLarge(_))
    ));
    assert!(
        Planner::new(
            mesh(4, 5, 0.0),
            Method::Ga,
            &GaParams {
                population: 1,
                ..GaParams::default()
            }
        )
        .is_err()
    );
}

#[test]
fn formulation_p_null_space_drifts_the_pose_and_barely_moves_v() {
    let problem = NullSpace {
        scenario: Scenario::default(),
        xi: Xi::Ones,
        per_stage: false,
        kd_range: [0.0, 1.0],
        levels: 21,
    };
    let t0 = problem.simulate(&[0.0]).unwrap();
    // k_d = 0: Euler integration of consistent rates tracks the path.
    assert!(
        t0.tracking_error.iter().all(|e| *e < 1e-3),
        "{:?}",
        t0.tracking_error
    );
    // k_d > 0: the null-space rates are not consistent with any platform
    // motion; forward kinematics (z = d) turns them into a drift of the pose
    // that grows with k_d (docs/PLANNING.md).
    let t2 = problem.simulate(&[0.2]).unwrap();
    assert!(
        t2.tracking_error[0] > 0.015 && t2.tracking_error[0] < 0.025,
        "{:?}",
        t2.tracking_error
    );
    assert!(t2.cost.kinetic > t0.cost.kinetic);
    let t05 = problem.simulate(&[0.05]).unwrap();
    assert!((t05.cost.total() - t0.cost.total()).abs() < 1e-3 * t0.cost.total());
    // ξ = ∇_l m = J_fᵀ ∇_x m lies in range(J), so its projection vanishes:
    // k_d has no effect to first order.
    let grad = NullSpace {
        xi: Xi::Gradient,
        ..problem.clone()
    };
    let g0 = grad.simulate(&[0.0]).unwrap();
    let g1 = grad.simulate(&[1.0]).unwrap();
    assert_relative_eq!(g0.cost.total(), g1.cost.total(), max_relative = 1e-6);
    // The solvers agree on the best constant k_d.
    let p = Arc::new(Problem::NullSpace(problem));
    let bf = solve(&p, Method::Brute, &GaParams::default());
    let ga = solve(&p, Method::Ga, &GaParams::default());
    assert_relative_eq!(ga.cost, bf.cost, max_relative = 1e-12);
    assert_eq!(ga.kd, bf.kd);
}

#[test]
fn gain_variant_runs() {
    let g = Gain {
        scenario: Scenario {
            n: 1.0,
            ..Scenario::default()
        },
        free: vec![2],
        kd_range: [0.0, 0.5],
        levels: 11,
    };
    let p = Arc::new(Problem::Gain(g));
    let bf = solve(&p, Method::Brute, &GaParams::default());
    assert!(bf.cost.is_finite() && bf.kd.len() == 1);
}

#[test]
fn a_plan_whose_cost_is_far_above_any_fixed_penalty_is_still_a_plan() {
    let sc = Scenario {
        stages: 5,
        n: 1000.0,
        part: manipulab_core::robots::pu3rpr::TaskPart::Axial,
        ..Scenario::default()
    };
    let mut m = Meshgrid::beta(sc);
    m.levels = 7;
    let p = Arc::new(Problem::Meshgrid(m.grid().unwrap()));
    let dp = solve(&p, Method::Dp, &GaParams::default());
    assert!(dp.cost > 1000.0, "{}", dp.cost);
    let bf = solve(&p, Method::Brute, &GaParams::default());
    assert_relative_eq!(dp.cost, bf.cost, max_relative = 1e-12);
}

/// A fixed end carries no genes, and DP, brute force and the GA agree.
fn fixed_end() -> Arc<Problem> {
    let mut m = Meshgrid::beta(Scenario {
        stages: 5,
        n: 1.0,
        ..Scenario::default()
    });
    m.levels = 7;
    m.free = vec![(2, [-0.1, 0.1])];
    m.fixed_end = true;
    Arc::new(Problem::Meshgrid(m.grid().unwrap()))
}

#[test]
fn a_fixed_end_carries_no_genes_and_dp_brute_force_and_the_ga_agree() {
    let p = fixed_end();
    assert_eq!(p.genes(), 4);
    let dp = solve(&p, Method::Dp, &GaParams::default());
    let bf = solve(&p, Method::Brute, &GaParams::default());
    let ga = solve(&p, Method::Ga, &GaParams::default());
    assert_relative_eq!(dp.cost, bf.cost, max_relative = 1e-12);
    assert_relative_eq!(dp.cost, ga.cost, max_relative = 1e-12);
    assert_eq!(dp.genome, bf.genome);
    assert_eq!(bf.evaluations, 7u64.pow(4));
    let last = dp.trajectory.poses.last().unwrap();
    assert!(
        last[2].abs() < 1e-12,
        "the end is pinned to the start level β = 0"
    );
}

#[test]
fn short_or_out_of_range_genomes_map_to_a_path_instead_of_panicking() {
    // Missing genes read as level 0, levels beyond the grid are clamped
    // and genes beyond the path are ignored: each genome is the path of a
    // complete one, with its fitness.
    let p = fixed_end();
    assert_eq!(p.genes(), 4);
    assert_eq!(p.evaluate(&[]), p.evaluate(&[0; 4]));
    assert_eq!(p.evaluate(&[u16::MAX; 9]), p.evaluate(&[6; 4]));
    assert_eq!(p.evaluate(&[3]), p.evaluate(&[3, 0, 0, 0]));
    for g in [&[][..], &[u16::MAX; 9], &[3]] {
        assert!(p.evaluate(g).cost.is_finite(), "{g:?}");
    }
    assert_ne!(p.evaluate(&[0; 4]), p.evaluate(&[6; 4]));
}

#[test]
fn too_many_kd_levels_and_a_stall_of_zero_are_refused() {
    let np = NullSpace {
        scenario: Scenario::default(),
        xi: Xi::Ones,
        per_stage: false,
        kd_range: [0.0, 1.0],
        levels: 100_000,
    };
    assert!(np.validate().is_err());
    assert!(
        Planner::new(
            fixed_end(),
            Method::Ga,
            &GaParams {
                stall: 0,
                ..GaParams::default()
            }
        )
        .is_err()
    );
}

#[test]
fn planner_runs_on_a_named_worker_thread_and_progress_serialises() {
    fn assert_send<T: Send + 'static>() {}
    assert_send::<Planner>();
    let p = mesh(6, 7, 1.0);
    let (tx, rx) = std::sync::mpsc::channel();
    let worker = std::thread::Builder::new()
        .name("planner".into())
        .spawn(move || {
            let mut planner = Planner::new(
                p,
                Method::Ga,
                &GaParams {
                    seed: 9,
                    ..GaParams::default()
                },
            )
            .unwrap();
            planner
                .run(&AtomicBool::new(false), |e| {
                    tx.send(serde_json::to_string(e).unwrap()).unwrap();
                })
                .unwrap()
                .cost
        })
        .unwrap();
    let cost = worker.join().unwrap();
    let events: Vec<manipulab_core::planning::Progress> = rx
        .iter()
        .map(|s| serde_json::from_str(&s).unwrap())
        .collect();
    assert!(!events.is_empty());
    assert_eq!(events.last().unwrap().best, cost);
    assert!(events.windows(2).all(|w| w[1].best <= w[0].best));
}

/// A node the optimal plan passes through is made interfering on purpose:
/// with a barrel nearly as wide as the platform, the node where the tilted
/// plate comes lowest over it; the barrel is raised until the plate meets
/// it there. The new plan avoids that node, every node it visits is free,
/// and it costs no less.
#[test]
fn the_planner_avoids_a_node_made_interfering_on_purpose() {
    use manipulab_core::interference::BodySizes;
    use manipulab_core::mechanism::{Mechanism, check_scene};
    let pu3rpr_scene =
        |m: &dyn Mechanism, x: [f64; 3], b: &BodySizes| m.bodies(&x, &b.resolve(m.body_sizes()));
    let check_pu3rpr = |m: &dyn Mechanism, x: [f64; 3], b: &BodySizes| {
        check_scene(&pu3rpr_scene(m, x, b), b.margin())
    };
    let mesh_with = |bodies: BodySizes| {
        let sc = Scenario {
            stages: 8,
            n: 1.0,
            bodies,
            ..Scenario::default()
        };
        let mut m = Meshgrid::beta(sc);
        m.levels = 15;
        Arc::new(Problem::Meshgrid(m.grid().unwrap()))
    };
    let wide = BodySizes::default().with("barrel_radius", 0.19);
    let before = solve(&mesh_with(wide.clone()), Method::Dp, &GaParams::default());
    let robot = manipulab_core::robots::pu3rpr::Pu3rprMechanism::default();
    let gap = |x: [f64; 3], b: &BodySizes| {
        pu3rpr_scene(&robot, x, b)
            .clearances()
            .into_iter()
            .find(|c| c.pair == ["platform", "barrel"])
            .unwrap()
            .distance
    };
    let poses = &before.trajectory.poses;
    let node = *poses
        .iter()
        .min_by(|a, b| gap(**a, &wide).total_cmp(&gap(**b, &wide)))
        .unwrap();
    let start = poses[0];
    assert!(
        gap(start, &wide) > gap(node, &wide) + wide.margin(),
        "the tilt brings no node lower than the start: {node:?}"
    );
    // Raise the barrel until the plate is a quarter margin above it there.
    let mut raised = wide.clone();
    for _ in 0..50 {
        let g = gap(node, &raised);
        if g < 0.5 * wide.margin() {
            break;
        }
        let length = raised.value(&manipulab_core::robots::pu3rpr::BODY_SIZES[2]);
        raised = raised.with("barrel_length", length + g - 0.25 * wide.margin());
    }
    assert!(check_pu3rpr(&robot, node, &raised).is_err());
    assert!(check_pu3rpr(&robot, start, &raised).is_ok());
    let after = solve(&mesh_with(raised.clone()), Method::Dp, &GaParams::default());
    assert!(after.cost.is_finite());
    assert!(after.cost >= before.cost - 1e-12 * before.cost.abs());
    for x in &after.trajectory.poses {
        assert!(
            check_pu3rpr(&robot, *x, &raised).is_ok(),
            "{x:?} interferes"
        );
        assert!(
            (x[0] - node[0]).abs() > 1e-12 || (x[2] - node[2]).abs() > 1e-12,
            "the plan still passes {node:?}"
        );
    }
}
