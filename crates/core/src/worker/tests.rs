//! The worker's protocol, state machine and thread.

use std::sync::Arc;

use super::*;
use crate::planning::{PlanSpec, Planner, Solvers};
use crate::robots::pu3rpr::Pu3rpr;

fn job(id: u64, spec: PlanSpec) -> Request {
    let robot = Pu3rpr::default();
    let limits = robot.default_limits();
    Request::start(PlanJob {
        id,
        spec,
        robot,
        limits,
    })
}

fn small() -> PlanSpec {
    let mut s = PlanSpec {
        stages: 8,
        levels: 11,
        solvers: Solvers::Both,
        ..PlanSpec::default()
    };
    s.ga.population = 20;
    s.ga.generations = 15;
    s
}

fn drain(core: &mut WorkerCore) -> Vec<Event> {
    let mut out = Vec::new();
    for _ in 0..10_000 {
        if !core.busy() {
            break;
        }
        out.extend(core.step());
    }
    out
}

#[test]
fn messages_round_trip_through_json() {
    let mut core = WorkerCore::new();
    let mut events = core.handle(job(3, small()));
    events.extend(drain(&mut core));
    assert!(
        events
            .iter()
            .any(|e| matches!(e, Event::Started { grids, .. } if grids.len() == 1))
    );
    // GA's first generations may hold an infeasible best (+∞): it
    // must survive JSON (as null) too.
    for e in &events {
        let text = serde_json::to_string(e).unwrap();
        let back: Event = serde_json::from_str(&text).unwrap();
        assert_eq!(&back, e, "{text}");
    }
    for r in [
        job(1, small()),
        Request::Pause,
        Request::Resume,
        Request::Stop,
    ] {
        let text = serde_json::to_string(&r).unwrap();
        assert_eq!(serde_json::from_str::<Request>(&text).unwrap(), r);
    }
}

#[test]
fn a_run_reports_dp_then_ga_and_ends() {
    let mut core = WorkerCore::new();
    let mut events = core.handle(job(1, small()));
    events.extend(drain(&mut core));
    let plans: Vec<&Plan> = events
        .iter()
        .filter_map(|e| match e {
            Event::Finished { plan, .. } => Some(plan.as_ref()),
            _ => None,
        })
        .collect();
    assert_eq!(plans.len(), 2);
    assert_eq!((plans[0].method, plans[1].method), (Method::Dp, Method::Ga));
    // DP is exact: GA-DP cannot beat it on the same grid.
    assert!(plans[1].cost >= plans[0].cost - 1e-12);
    assert!(matches!(events.last(), Some(Event::Done { id: 1 })));
    assert!(!core.active());
    // The same setup outside the worker gives the same plan.
    let spec = small();
    let robot = Pu3rpr::default();
    let problem = Arc::new(spec.problem(robot.clone(), robot.default_limits()).unwrap());
    let never = std::sync::atomic::AtomicBool::new(false);
    let direct = Planner::new(problem, Method::Ga, &spec.ga)
        .unwrap()
        .run(&never, |_| {})
        .unwrap();
    assert_eq!(direct.genome, plans[1].genome);
    assert_eq!(direct.cost, plans[1].cost);
    // GA progress carries the improving best path.
    assert!(events.iter().any(|e| matches!(
        e,
        Event::Progress {
            method: Method::Ga,
            best_path: Some(_),
            ..
        }
    )));
}

#[test]
fn stop_pause_and_restart() {
    let mut core = WorkerCore::new();
    core.handle(job(1, small()));
    core.step();
    assert_eq!(core.handle(Request::Pause), vec![Event::Paused { id: 1 }]);
    assert!(core.step().is_empty(), "a paused worker does no work");
    assert_eq!(core.handle(Request::Resume), vec![Event::Resumed { id: 1 }]);
    assert!(!core.step().is_empty());
    assert_eq!(core.handle(Request::Stop), vec![Event::Stopped { id: 1 }]);
    assert!(core.step().is_empty() && !core.active());
    // A new start while running stops the old job first.
    core.handle(job(2, small()));
    let ev = core.handle(job(3, small()));
    assert!(matches!(ev[0], Event::Stopped { id: 2 }));
    assert!(matches!(ev[1], Event::Started { id: 3, .. }));
    let rest = drain(&mut core);
    assert!(rest.iter().all(|e| e.id() == 3));
    assert!(matches!(rest.last(), Some(Event::Done { id: 3 })));
}

#[test]
fn an_infinite_cost_survives_json_as_null() {
    let p = Progress {
        step: 1,
        steps: 2,
        best: f64::INFINITY,
        mean: f64::INFINITY,
        worst: f64::INFINITY,
        best_genome: vec![3, 4],
        evaluations: 5,
        elapsed_ms: 0.5,
        termination: None,
    };
    let text = serde_json::to_string(&p).unwrap();
    assert!(text.contains(r#""best":null"#), "{text}");
    assert_eq!(serde_json::from_str::<Progress>(&text).unwrap(), p);
}

#[test]
fn bad_settings_fail_without_running() {
    let mut core = WorkerCore::new();
    let ev = core.handle(job(
        5,
        PlanSpec {
            stages: 0,
            ..PlanSpec::default()
        },
    ));
    assert!(
        matches!(&ev[0], Event::Failed { method: None, error, .. } if error.contains("stages"))
    );
    assert!(!core.active());
}

#[test]
fn thread_worker_runs_and_stops_within_a_step() {
    let w = spawn(|| {}).unwrap();
    // DP over α and β on 81 levels: every stage is 81⁴ ≈ 4.3e7
    // transitions before pruning, a step slow enough that no events queue
    // up unseen even on a loaded machine (41 levels, 2.8e6 transitions,
    // became too quick once DP pruned its windows).
    let spec = PlanSpec {
        free: [false, true, true],
        levels: 81,
        solvers: Solvers::Dp,
        ..PlanSpec::default()
    };
    w.send(job(9, spec));
    let timeout = Duration::from_secs(60);
    loop {
        match w.wait(timeout) {
            Some(Event::Progress { .. }) => break,
            Some(_) => {}
            None => panic!("no progress from the worker thread"),
        }
    }
    w.send(Request::Stop);
    // The step under way when the flag went up may still report; no
    // other step may.
    let mut after = 0;
    loop {
        match w.wait(timeout) {
            Some(Event::Stopped { id: 9 }) => break,
            Some(Event::Progress { progress, .. }) => {
                after += 1;
                assert!(progress.step < 20, "DP ran to its end");
            }
            Some(e) => panic!("unexpected {e:?}"),
            None => panic!("the worker did not stop"),
        }
    }
    assert!(after <= 1, "{after} steps after Stop");
    assert!(w.poll().is_empty());
    // Restart on the same thread.
    w.send(job(10, small()));
    loop {
        match w.wait(timeout) {
            Some(Event::Done { id: 10 }) => break,
            Some(_) => {}
            None => panic!("restart did not finish"),
        }
    }
}

#[test]
fn a_start_carries_its_task_tagged_in_json() {
    let text = serde_json::to_string(&job(4, small())).unwrap();
    assert!(text.starts_with(r#"{"Start":{"Plan":{"id":4,"#), "{text}");
    let Request::Start(task) = serde_json::from_str::<Request>(&text).unwrap() else {
        panic!("not a start: {text}");
    };
    assert_eq!(task.id(), 4);
    assert_eq!(serde_json::to_string(&Request::Stop).unwrap(), r#""Stop""#);
}

#[test]
fn a_failed_start_is_done_and_plans_say_why_they_ended() {
    let mut core = WorkerCore::new();
    let ev = core.handle(job(
        6,
        PlanSpec {
            levels: 1,
            ..PlanSpec::default()
        },
    ));
    assert!(matches!(
        ev.as_slice(),
        [Event::Failed { method: None, .. }, Event::Done { id: 6 }]
    ));
    let mut events = core.handle(job(7, small()));
    events.extend(drain(&mut core));
    let ends: Vec<_> = events
        .iter()
        .filter_map(|e| match e {
            Event::Finished { plan, .. } => Some((plan.method, plan.termination)),
            _ => None,
        })
        .collect();
    assert_eq!(
        ends[0],
        (Method::Dp, Some(crate::planning::Termination::Converged))
    );
    assert!(matches!(
        ends[1],
        (
            Method::Ga,
            Some(crate::planning::Termination::Stalled | crate::planning::Termination::Limit)
        )
    ));
    // The last progress event of each solver names the reason too.
    let last_dp = events.iter().rev().find_map(|e| match e {
        Event::Progress {
            method: Method::Dp,
            progress,
            ..
        } => Some(progress),
        _ => None,
    });
    assert_eq!(
        last_dp.and_then(|p| p.termination),
        Some(crate::planning::Termination::Converged)
    );
}

/// Issue #13: a step that panics (a bug in a solver) ends its task with a
/// failure that says so; the worker takes the next task.
#[test]
fn a_panicking_step_fails_its_task_and_the_worker_goes_on() {
    let mut core = WorkerCore::new();
    let mut events = core.handle(job(5, small()));
    events.extend(core.step());
    assert!(
        core.handle(Request::InjectFault { after_steps: 1 })
            .is_empty()
    );
    events.extend(drain(&mut core));
    assert!(!core.active());
    let failed: Vec<&String> = events
        .iter()
        .filter_map(|e| match e {
            Event::Failed { id: 5, error, .. } => Some(error),
            _ => None,
        })
        .collect();
    assert_eq!(failed.len(), 1, "{events:?}");
    assert!(failed[0].contains("panicked") && failed[0].contains("injected fault"));
    assert!(matches!(events.last(), Some(Event::Done { id: 5 })));
    assert!(!events.iter().any(|e| matches!(e, Event::Finished { .. })));
    // The next task runs to its plans.
    let mut next = core.handle(job(6, small()));
    next.extend(drain(&mut core));
    assert_eq!(
        next.iter()
            .filter(|e| matches!(e, Event::Finished { id: 6, .. }))
            .count(),
        2
    );
}

/// The same on the worker thread: the thread survives the panic.
#[test]
fn the_worker_thread_survives_a_panicking_step() {
    let w = spawn(|| {}).unwrap();
    let mut spec = small();
    spec.ga.generations = 2000;
    spec.ga.stall = 2000;
    spec.solvers = Solvers::Ga;
    w.send(job(8, spec));
    w.send(Request::InjectFault { after_steps: 3 });
    let mut events = Vec::new();
    for _ in 0..2000 {
        match w.wait(Duration::from_millis(50)) {
            Some(e @ Event::Done { .. }) => {
                events.push(e);
                break;
            }
            Some(e) => events.push(e),
            None => {}
        }
    }
    assert!(
        events
            .iter()
            .any(|e| matches!(e, Event::Failed { id: 8, error, .. } if error.contains("panicked"))),
        "{events:?}"
    );
    w.send(job(9, small()));
    let mut finished = 0;
    for _ in 0..2000 {
        match w.wait(Duration::from_millis(50)) {
            Some(Event::Finished { id: 9, .. }) => finished += 1,
            Some(Event::Done { id: 9 }) => break,
            _ => {}
        }
    }
    assert_eq!(finished, 2);
}

fn atlas_task(id: u64, counts: [usize; 2], grid: [usize; 3]) -> Request {
    use crate::atlas::{AtlasJob, Vary};
    use crate::mechanism::Mechanism;
    use crate::robots::rpc3::{Actuation, Rpc3Mechanism, WORKSPACE};
    Request::start(AtlasTask::new(
        id,
        AtlasJob {
            design: Rpc3Mechanism::default().design(),
            vary: [
                Vary::parse(&format!("r_b=0.15:0.25:{}", counts[0])).unwrap(),
                Vary::parse(&format!("r_a=0.45:0.55:{}", counts[1])).unwrap(),
            ],
            limits: Actuation::Mixed.default_limits(),
            polytope: crate::PolytopeKind::Sum,
            workspace: WORKSPACE,
            grid: grid.to_vec(),
            bodies: Default::default(),
        },
    ))
}

/// An atlas task (`atlas_task`), its `AtlasTask`, and its atlas computed
/// directly, not through the worker.
fn atlas_and_direct(
    id: u64,
    counts: [usize; 2],
    grid: [usize; 3],
) -> (Box<Task>, AtlasTask, crate::atlas::Atlas) {
    let Request::Start(task) = atlas_task(id, counts, grid) else {
        unreachable!()
    };
    let Task::Atlas(t) = task.as_ref().clone() else {
        unreachable!()
    };
    let direct = t
        .job
        .run(&std::sync::atomic::AtomicBool::new(false), &|_, _| {})
        .unwrap()
        .unwrap();
    (task, t, direct)
}

/// Issue #15: the atlas runs in the worker a bounded batch per step; its
/// streamed cells and its final atlas equal the direct computation, the
/// events survive JSON (the Web Worker's protocol), and a Stop ends it
/// within one step.
#[test]
fn the_atlas_streams_its_cells_and_stops_within_a_step() {
    let (task, _, direct) = atlas_and_direct(11, [3, 4], [10, 10, 10]);
    let mut core = WorkerCore::new();
    let mut events = core.handle(Request::Start(task));
    events.extend(drain(&mut core));
    let mut streamed = vec![None; 12];
    let mut steps = 0;
    for e in &events {
        let text = serde_json::to_string(e).unwrap();
        assert_eq!(&serde_json::from_str::<Event>(&text).unwrap(), e);
        if let Event::AtlasProgress { cells, total, .. } = e {
            assert_eq!(*total, 12);
            steps += usize::from(!cells.is_empty());
            for (i, c) in cells {
                streamed[*i] = Some(c.clone());
            }
        }
    }
    // 20 000 poses per step over 1000-sample grids: 20 cells per step, so
    // the 12 cells come in one step.
    assert_eq!(steps, 1);
    let streamed: Vec<_> = streamed.into_iter().map(Option::unwrap).collect();
    assert_eq!(streamed, direct.cells);
    let Some(Event::AtlasFinished { atlas, .. }) = events
        .iter()
        .find(|e| matches!(e, Event::AtlasFinished { .. }))
    else {
        panic!("no AtlasFinished: {events:?}")
    };
    assert_eq!(**atlas, direct);
    assert!(matches!(events.last(), Some(Event::Done { id: 11 })));
    // A bigger atlas (one cell per step on a 30³ grid) stops within a step.
    let mut core = WorkerCore::new();
    core.handle(atlas_task(12, [5, 5], [30, 30, 30]));
    let first = core.step();
    assert!(
        first
            .iter()
            .any(|e| matches!(e, Event::AtlasProgress { done: 1, .. }))
    );
    let stopped = core.handle(Request::Stop);
    assert_eq!(stopped, vec![Event::Stopped { id: 12 }]);
    assert!(core.step().is_empty());
    // A bad atlas fails at its start.
    let mut core = WorkerCore::new();
    let out = core.handle(atlas_task(13, [1000, 1000], [11, 11, 11]));
    assert!(out.iter().any(
        |e| matches!(e, Event::Failed { id: 13, error, .. } if error.contains("pose evaluations"))
    ));
}

/// Issue #25: an atlas cut into shards (the browser's pool of Web
/// Workers) gives the whole run's cells, to the last bit, and its best; a
/// shard outside the job fails at its start.
#[test]
fn an_atlas_in_shards_is_the_whole_atlas() {
    let (_, t, direct) = atlas_and_direct(20, [5, 3], [6, 6, 6]);
    for n in [1, 2, 4, 7, 15, 16] {
        let mut cells = vec![None; 15];
        let mut covered = 0;
        for k in 0..n {
            let shard = AtlasTask::shard_range(15, k, n);
            covered += shard[1] - shard[0];
            let mut core = WorkerCore::new();
            let mut part = t.clone();
            part.id = 30 + k as u64;
            part.shard = Some(shard);
            let mut events = core.handle(Request::start(part));
            events.extend(drain(&mut core));
            let finished = events.iter().find_map(|e| match e {
                Event::AtlasFinished { atlas, .. } => Some(atlas.clone()),
                _ => None,
            });
            let finished = finished.unwrap();
            assert_eq!(finished.cells.len(), shard[1] - shard[0]);
            for e in &events {
                if let Event::AtlasProgress {
                    cells: c, total, ..
                } = e
                {
                    assert_eq!(*total, shard[1] - shard[0]);
                    for (i, cell) in c {
                        assert!((shard[0]..shard[1]).contains(i));
                        cells[*i] = Some(cell.clone());
                    }
                }
            }
        }
        assert_eq!(covered, 15, "{n} shards");
        let cells: Vec<_> = cells.into_iter().map(Option::unwrap).collect();
        assert_eq!(cells, direct.cells, "{n} shards");
        assert_eq!(crate::atlas::AtlasJob::best_of(&cells), direct.best);
    }
    let mut bad = t.clone();
    bad.shard = Some([10, 16]);
    let out = WorkerCore::new().handle(Request::start(bad));
    assert!(out.iter().any(
        |e| matches!(e, Event::Failed { error, .. } if error.contains("not within its 15 cells"))
    ));
}
