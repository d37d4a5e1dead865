//! The executor, its observers and termination reasons, the solvers behind
//! the trait, the bounded genome cache.

use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex};

use super::*;

fn grid(stages: usize, levels: usize, n: f64) -> Arc<Problem> {
    let mut m = Meshgrid::beta(Scenario {
        stages,
        n,
        ..Scenario::default()
    });
    m.levels = levels;
    m.free = vec![(2, [-0.12, 0.12])];
    Arc::new(Problem::Meshgrid(m.grid().unwrap()))
}

fn run(p: &Arc<Problem>, method: Method, ga: &GaParams) -> Plan {
    Planner::new(Arc::clone(p), method, ga)
        .unwrap()
        .run(&AtomicBool::new(false), |_| {})
        .unwrap()
}

#[test]
fn every_run_says_why_it_ended() {
    let p = grid(6, 7, 1.0);
    let dp = run(&p, Method::Dp, &GaParams::default());
    assert_eq!(dp.termination, Some(Termination::Converged));
    let bf = run(&p, Method::Brute, &GaParams::default());
    assert_eq!(bf.termination, Some(Termination::Converged));
    let stalled = run(
        &p,
        Method::Ga,
        &GaParams {
            stall: 5,
            ..GaParams::default()
        },
    );
    assert_eq!(stalled.termination, Some(Termination::Stalled));
    let limited = run(
        &p,
        Method::Ga,
        &GaParams {
            generations: 7,
            stall: 1000,
            ..GaParams::default()
        },
    );
    assert_eq!(limited.termination, Some(Termination::Limit));
    assert_eq!(limited.steps, 7);
    // Cancelled: no plan, and the reason is kept.
    let mut planner = Planner::new(Arc::clone(&p), Method::Ga, &GaParams::default()).unwrap();
    planner.step();
    planner.cancel();
    assert_eq!(planner.termination(), Some(Termination::Cancelled));
    assert_eq!(planner.result(), Err(PlanError::Cancelled));
    // A cancel after the end changes nothing.
    let mut planner = Planner::new(Arc::clone(&p), Method::Dp, &GaParams::default()).unwrap();
    while planner.step().is_some() {}
    planner.cancel();
    assert_eq!(planner.termination(), Some(Termination::Converged));
    assert!(planner.result().is_ok());
}

#[test]
fn an_unreachable_stage_is_infeasible() {
    let mut sc = Scenario {
        stages: 4,
        ..Scenario::default()
    };
    for l in &mut sc.limits {
        l.min = -0.001;
        l.max = 0.001;
    }
    let mut m = Meshgrid::beta(sc);
    m.levels = 5;
    let p = Arc::new(Problem::Meshgrid(m.grid().unwrap()));
    for method in [Method::Dp, Method::Brute] {
        let mut planner = Planner::new(Arc::clone(&p), method, &GaParams::default()).unwrap();
        let mut last = None;
        while let Some(e) = planner.step() {
            last = Some(e);
        }
        assert_eq!(planner.termination(), Some(Termination::Infeasible));
        assert_eq!(last.unwrap().termination, Some(Termination::Infeasible));
        assert!(matches!(planner.result(), Err(PlanError::Infeasible(_))));
    }
}

#[test]
fn observers_hear_as_often_as_their_mode_says() {
    #[derive(Default)]
    struct Log {
        init: Vec<(Method, usize)>,
        steps: Vec<usize>,
        fin: Vec<Termination>,
    }
    struct Shared(Arc<Mutex<Log>>);
    impl Observer for Shared {
        fn observe_init(&mut self, method: Method, steps: usize) {
            self.0.lock().unwrap().init.push((method, steps));
        }
        fn observe_step(&mut self, p: &Progress) {
            self.0.lock().unwrap().steps.push(p.step);
        }
        fn observe_final(&mut self, t: Termination) {
            self.0.lock().unwrap().fin.push(t);
        }
    }
    let p = grid(6, 7, 1.0);
    let ga = GaParams {
        generations: 40,
        stall: 1000,
        ..GaParams::default()
    };
    let every = Arc::new(Mutex::new(Log::default()));
    let always = Arc::new(Mutex::new(Log::default()));
    let best = Arc::new(Mutex::new(Vec::new()));
    let best_in = Arc::clone(&best);
    let mut improving = Vec::new();
    let mut last = f64::INFINITY;
    let plan = Planner::new(Arc::clone(&p), Method::Ga, &ga)
        .unwrap()
        .add_observer(Shared(Arc::clone(&every)), ObserverMode::Every(3))
        .add_observer(Shared(Arc::clone(&always)), ObserverMode::Always)
        .add_observer(
            move |e: &Progress| best_in.lock().unwrap().push(e.step),
            ObserverMode::NewBest,
        )
        .run(&AtomicBool::new(false), |e| {
            if e.best < last {
                improving.push(e.step);
                last = e.best;
            }
        })
        .unwrap();
    let every = every.lock().unwrap();
    assert_eq!(every.init, vec![(Method::Ga, 40)]);
    assert_eq!(every.steps, (1..=13).map(|k| 3 * k).collect::<Vec<_>>());
    assert_eq!(every.fin, vec![Termination::Limit]);
    let always = always.lock().unwrap();
    assert_eq!(always.steps, (1..=40).collect::<Vec<_>>());
    assert_eq!(always.fin, vec![Termination::Limit]);
    // NewBest: exactly the steps where the best cost fell.
    assert_eq!(*best.lock().unwrap(), improving);
    assert_eq!(improving[0], 1);
    assert_eq!(plan.termination, Some(Termination::Limit));
    assert!(ObserverMode::Every(0).wants(5, false));
    assert!(!ObserverMode::NewBest.wants(5, false));
}

#[test]
fn a_bounded_cache_changes_only_the_evaluation_count() {
    let p = grid(10, 15, 1.0);
    let ga = GaParams {
        seed: 4,
        generations: 120,
        stall: 1000,
        ..GaParams::default()
    };
    let drive = |solver: GeneticAlgorithm| {
        let mut planner = Planner::with_solver(Arc::clone(&p), Box::new(solver)).unwrap();
        let events: Vec<Progress> = std::iter::from_fn(|| planner.step()).collect();
        (events, planner.result().unwrap())
    };
    let (wide_events, wide) = drive(GeneticAlgorithm::new(ga.clone()));
    let (tiny_events, tiny) = drive(GeneticAlgorithm::new(ga.clone()).with_cache_capacity(50));
    let by_method = run(&p, Method::Ga, &ga);
    assert_eq!(
        (wide.cost, &wide.genome, wide.evaluations),
        (by_method.cost, &by_method.genome, by_method.evaluations),
        "Planner::new uses the same solver"
    );
    assert_eq!((tiny.cost, &tiny.genome), (wide.cost, &wide.genome));
    assert!(tiny.evaluations > wide.evaluations);
    for (a, b) in tiny_events.iter().zip(&wide_events) {
        assert_eq!(
            (a.best, a.mean, a.worst, &a.best_genome),
            (b.best, b.mean, b.worst, &b.best_genome)
        );
    }
    // The cache holds at most its capacity, and counts its misses.
    let mut cache = GenomeCache::with_capacity(4);
    for g in 0..10u16 {
        cache.fitness(&p, &[g; 10]);
        assert!(cache.len() <= 4);
    }
    assert_eq!(cache.misses(), 10);
    cache.fitness(&p, &[9; 10]);
    assert_eq!(cache.misses(), 10, "a recent genome is held");
    cache.fitness(&p, &[0; 10]);
    assert_eq!(cache.misses(), 11, "an old one was dropped");
    assert_eq!(GenomeCache::for_genes(20).len(), 0);
}

#[test]
fn any_solver_drives_the_same_executor() {
    /// The constant genomes, one per step: a solver from outside.
    struct Constant(u16, u16);
    impl Solver for Constant {
        fn method(&self) -> Method {
            Method::Brute
        }
        fn init(&mut self, problem: &Problem) -> Result<(), PlanError> {
            self.1 = u16::try_from(problem.alleles()).unwrap();
            Ok(())
        }
        fn steps(&self) -> usize {
            usize::from(self.1)
        }
        fn step(&mut self, problem: &Problem, _: &RunState) -> StepReport {
            let genome = vec![self.0; problem.genes()];
            self.0 += 1;
            let fitness = problem.evaluate(&genome);
            StepReport {
                mean: fitness.value(),
                worst: fitness.value(),
                evaluations: 1,
                candidate: Some(Candidate { fitness, genome }),
                partial: None,
            }
        }
        fn terminate(&self, _: &RunState) -> Option<Termination> {
            (self.0 >= self.1).then_some(Termination::Converged)
        }
    }
    let p = grid(5, 7, 0.0);
    let plan = Planner::with_solver(Arc::clone(&p), Box::new(Constant(0, 0)))
        .unwrap()
        .run(&AtomicBool::new(false), |_| {})
        .unwrap();
    assert_eq!((plan.steps, plan.evaluations), (7, 7));
    // n = 0: the straight path at the start level (β = 0, level 3) is best.
    assert_eq!(plan.genome, vec![3; 5]);
    assert_eq!(plan.cost, run(&p, Method::Dp, &GaParams::default()).cost);
}

#[test]
fn plans_and_progress_saved_before_termination_still_load() {
    let p = grid(4, 5, 1.0);
    let plan = run(&p, Method::Dp, &GaParams::default());
    let mut v = serde_json::to_value(&plan).unwrap();
    assert_eq!(v["termination"], "converged");
    v.as_object_mut().unwrap().remove("termination");
    let old: Plan = serde_json::from_value(v).unwrap();
    assert_eq!(old.termination, None);
    assert_eq!(old.cost, plan.cost);
    let e: Progress = serde_json::from_str(
        r#"{"step":1,"steps":2,"best":null,"mean":0.5,"worst":1.0,"best_genome":[1],"evaluations":3,"elapsed_ms":0.1}"#,
    )
    .unwrap();
    assert_eq!((e.best, e.termination), (f64::INFINITY, None));
}

#[test]
fn the_genome_encoding_round_trips_on_the_grid() {
    let mut m = Meshgrid::beta(Scenario {
        stages: 4,
        ..Scenario::default()
    });
    m.free = vec![(1, [-0.1, 0.3]), (2, [-0.2, 0.2])];
    m.levels = 5;
    let g = m.grid().unwrap();
    let genome = vec![0, 4, 1, 3, 2, 2, 4, 0];
    let states = g.states(&genome);
    assert_eq!(states.len(), 5);
    assert_eq!(states[0], g.start);
    // Gene 2k is α's level at node k + 1, gene 2k + 1 β's.
    assert_eq!(states[1], 4 * 5);
    assert_eq!(g.genome(&states), genome);
    assert_eq!(g.start_levels().len(), 2);
    let mut fixed = m.clone();
    fixed.fixed_end = true;
    let gf = fixed.grid().unwrap();
    assert_eq!(gf.genes(), 6);
    let st = gf.states(&genome[..6]);
    assert_eq!(st.last(), Some(&gf.start));
    assert_eq!(gf.genome(&st), genome[..6].to_vec());
}
