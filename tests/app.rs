//! UI tests of the app, headless (egui_kittest, no GPU): the widgets a user
//! touches change what the readouts say.
#![cfg(feature = "app")]

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable as _};
use manipulab::app::model::{Settings, Shown};

#[allow(clippy::unwrap_used)]
fn rpc3() -> Shown {
    Shown::builtin_named("rpc3").unwrap()
}

#[allow(clippy::unwrap_used)]
fn pu3rpr() -> Shown {
    Shown::builtin_named("pu3rpr").unwrap()
}
use manipulab::app::{ManipulabApp, State};

mod common;

fn harness() -> Harness<'static, ManipulabApp> {
    harness_at(State::default())
}

/// The app started from `state` (as from a settings file or a link).
fn harness_at(state: State) -> Harness<'static, ManipulabApp> {
    let builder = Harness::builder()
        .with_size(egui::vec2(1400.0, 900.0))
        .with_max_steps(64);
    let app = ManipulabApp::with_render_state(state, None);
    let mut h = common::build(builder, app, None);
    h.run();
    h
}

/// A node's text: a label's value, else its label.
fn text(n: &egui_kittest::kittest::AccessKitNode<'_>) -> Option<String> {
    n.value().or_else(|| n.label())
}

/// Text of the label that starts with `prefix` (accesskit may list a label
/// and its text run; they must agree).
fn readout(h: &Harness<'_, ManipulabApp>, prefix: &str) -> String {
    let all: Vec<String> = h
        .get_all_by(|n| text(n).is_some_and(|l| l.starts_with(prefix)))
        .filter_map(|n| text(&n.accesskit_node()))
        .collect();
    assert!(all.windows(2).all(|w| w[0] == w[1]), "{all:?}");
    all[0].clone()
}

/// The core's volume behind the readout (NaN when there is none, which
/// fails every comparison the tests make).
fn volume(h: &Harness<'_, ManipulabApp>) -> f64 {
    let r = h.state().evaluation().readout.as_ref();
    r.map_or(f64::NAN, |r| r.indices.summary.volume)
}

fn slider<'h>(h: &'h Harness<'_, ManipulabApp>, label: &'h str) -> egui_kittest::Node<'h> {
    h.get_by_role_and_label(Role::Slider, label)
}

/// Every text on screen.
fn all_text(h: &Harness<'_, ManipulabApp>) -> Vec<String> {
    h.query_all_by(|n| text(n).is_some())
        .filter_map(|n| text(&n.accesskit_node()))
        .collect()
}

#[test]
fn moving_the_z_slider_changes_the_readouts() {
    let mut h = harness();
    let before = readout(&h, "m = ");
    let w_before = readout(&h, "w = ");
    slider(&h, "z").set_value_accesskit(0.55);
    h.run();
    assert!((h.state().state.settings.pose_of("rpc3")[2] - 0.55).abs() < 1e-9);
    let after = readout(&h, "m = ");
    assert_ne!(before, after, "m readout did not change");
    assert_ne!(w_before, readout(&h, "w = "));
    // The readout is the core's number, formatted.
    let m = volume(&h);
    assert!(
        after.contains(&manipulab::app::format::num(m)),
        "{after} vs {m}"
    );
}

#[test]
fn mixed_actuation_has_a_larger_volume_than_prismatic() {
    let mut h = harness();
    h.get_by_label("prismatic").click();
    h.run();
    let prismatic = volume(&h);
    let text_p = readout(&h, "m = ");
    h.get_by_label("mixed").click();
    h.run();
    let mixed = volume(&h);
    let text_m = readout(&h, "m = ");
    assert!(mixed > prismatic, "{mixed} <= {prismatic}");
    let parse = |t: &str| {
        t.trim_start_matches("m = ")
            .split(' ')
            .next()
            .unwrap()
            .parse::<f64>()
            .unwrap()
    };
    assert!(parse(&text_m) > parse(&text_p), "{text_m} vs {text_p}");
}

#[test]
fn table3_preset_loads_the_paper_values() {
    let mut h = harness();
    h.get_by_label("Table 3 (prismatic, z = 0.4)").click();
    h.run();
    let s = &h.state().state.settings;
    assert_eq!(s.robot, rpc3());
    assert_eq!(&s.pose_of("rpc3")[..], &[0.0, 0.0, 0.4]);
    // Paper Table 3 at z = 0.4: w = 0.334; new manipulability 8.018 = 3 m.
    let w = readout(&h, "w = ");
    assert!(w.starts_with("w = 0.334"), "{w}");
    let m = readout(&h, "m = ");
    assert!(m.starts_with("m = 2.67"), "{m}");
    // And the sec. 8.3 preset switches to the PU-3RPR at the path start.
    h.get_by_label("Sec. 8.3, n = 1 (PU-3RPR)").click();
    h.run();
    assert_eq!(h.state().state.settings.robot, pu3rpr());
    assert!(readout(&h, "m = ").starts_with("m = 16.6"));
    assert!(readout(&h, "m_axial = ").ends_with("m/s"));
}

#[test]
fn an_unreachable_pose_shows_a_message_and_no_nan() {
    let mut h = harness();
    slider(&h, "z").set_value_accesskit(0.8);
    h.run();
    let text = all_text(&h);
    assert!(
        text.iter().any(|t| t.contains("out of reach")),
        "no out-of-reach message in {text:?}"
    );
    assert!(
        text.iter()
            .all(|t| !t.contains("NaN") && !t.contains("inf"))
    );
    assert!(h.state().faults().any());
    // Back in reach, the readouts return.
    slider(&h, "z").set_value_accesskit(0.5);
    h.run();
    assert!(readout(&h, "m = ").ends_with("m³/s³"));
}

#[test]
fn reset_restores_defaults_and_state_round_trips() {
    let mut h = harness();
    h.get_by_label("PU-3RPR").click();
    h.run();
    let p = h.state().state.clone();
    let json = serde_json::to_string(&p).unwrap();
    let back: State = serde_json::from_str(&json).unwrap();
    assert_eq!(back, p);
    assert_eq!(
        ManipulabApp::with_state(back).state.settings.robot,
        pu3rpr()
    );
    h.get_by_label("Reset to defaults").click();
    h.run();
    assert_eq!(h.state().state.settings, Settings::default());
}

#[test]
fn bad_limits_are_a_message() {
    let mut h = harness();
    h.state_mut().state.settings.limits_mut()[0].min = 1.0;
    h.run();
    let text = all_text(&h);
    assert!(
        text.iter().any(|t| t.contains("greater than max")),
        "{text:?}"
    );
}

#[test]
fn hovering_a_vertex_lists_the_actuator_speeds() {
    let mut h = harness();
    let rect = h.state().view_rect(manipulab::app::View::Velocity).unwrap();
    let cam = h.state().state.velocity_camera.unwrap();
    let v = h.state().evaluation().velocity.clone().unwrap();
    // The vertex nearest the camera is not hidden by anything in front.
    let eye = cam.eye();
    let vert = v
        .boundary
        .vertices
        .iter()
        .min_by(|a, b| {
            let d = |p: [f64; 3]| {
                (0..3)
                    .map(|k| (p[k] - f64::from(eye[k])).powi(2))
                    .sum::<f64>()
            };
            d(a.point).total_cmp(&d(b.point))
        })
        .unwrap();
    #[allow(clippy::cast_possible_truncation)]
    let p = cam
        .project(vert.point.map(|x| x as f32), [rect.width(), rect.height()])
        .unwrap();
    h.hover_at(rect.min + egui::vec2(p[0], p[1]));
    h.run();
    let text = all_text(&h);
    let tip = text
        .iter()
        .find(|t| t.starts_with("vertex "))
        .unwrap_or_else(|| panic!("no vertex tooltip in {text:?}"));
    // One line per actuator, each at the limit its sign picks.
    for (k, (a, &sg)) in h
        .state()
        .evaluation()
        .actuators
        .iter()
        .zip(&vert.signs)
        .enumerate()
    {
        let want = if sg > 0 { a.limit.max } else { a.limit.min };
        let line = tip.lines().nth(k + 1).unwrap();
        assert!(
            line.contains(&a.name) && line.contains(&format!("{want:+.4}")),
            "{line}"
        );
    }
}

#[test]
fn a_settings_file_restores_a_setup() {
    let json = r#"{"robot": "Pu3rpr", "pu_pose": [0.6, 0.1, -0.05]}"#;
    let s: Settings = serde_json::from_str(json).unwrap();
    assert_eq!(s.robot, pu3rpr());
    assert_eq!(&s.pose_of("pu3rpr")[..], &[0.6, 0.1, -0.05]);
    assert_eq!(s.pose_of("rpc3"), Settings::default().pose_of("rpc3"));
    // As this version writes it, it reads back the same.
    let again: Settings = serde_json::from_str(&serde_json::to_string(&s).unwrap()).unwrap();
    assert_eq!(again, s);
}

// ---- Planning mode: the worker, live plots, export ----------------------

use manipulab::app::plan::Status;
use manipulab::planning::{Method, PlanSpec, Solvers};
use std::time::{Duration, Instant};

/// The app in planning mode.
fn planning_harness() -> Harness<'static, ManipulabApp> {
    let mut h = harness();
    h.get_by_label("Plan trajectory").click();
    h.run();
    assert_eq!(h.state().state.mode, manipulab::app::Mode::Plan);
    // Plan mode shows its own robot; the settings' stays for Explore.
    assert_eq!(h.state().shown_settings().robot, pu3rpr());
    assert_eq!(h.state().state.settings.robot, rpc3());
    h
}

/// Step frames (the worker runs on its own thread) until `done` or 60 s.
fn step_until(
    h: &mut Harness<'_, ManipulabApp>,
    mut done: impl FnMut(&Harness<'_, ManipulabApp>) -> bool,
) {
    let start = Instant::now();
    while !done(h) {
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "timed out: {}",
            manipulab::app::plan::status_text(h.state().planning())
        );
        std::thread::sleep(Duration::from_millis(5));
        h.step();
    }
}

fn has_text(h: &Harness<'_, ManipulabApp>, prefix: &str) -> bool {
    all_text(h).iter().any(|t| t.starts_with(prefix))
}

#[test]
fn a_plan_streams_progress_and_the_cost_plot_fills() {
    let mut h = planning_harness();
    // Long enough to watch: no stall stop.
    let spec = &mut h.state_mut().state.plan;
    spec.ga.generations = 100_000;
    spec.ga.stall = 100_000;
    h.get_by_label("Run").click();
    h.run();
    step_until(&mut h, |h| h.state().planning().run.ga.points.len() >= 5);
    h.step();
    assert!(
        has_text(&h, "status: running, GA-DP step"),
        "{:?}",
        all_text(&h)
    );
    let n1 = h.state().planning().run.ga.points.len();
    step_until(&mut h, |h| {
        h.state().planning().run.ga.points.len() > n1 + 5
    });
    let run = &h.state().planning().run;
    assert!(run.events as usize >= run.ga.points.len());
    // Best costs never get worse; the live best path is there to plot.
    let best: Vec<f64> = run
        .ga
        .points
        .iter()
        .map(|p| p[1])
        .filter(|v| v.is_finite())
        .collect();
    assert!(!best.is_empty() && best.windows(2).all(|w| w[1] <= w[0]));
    assert!(run.live_path.is_some() && !run.grids.is_empty());
    assert_eq!(h.state().planning().backend_name(), Some("worker thread"));
    h.get_by_label("Stop").click();
    h.run();
    assert_eq!(h.state().planning().run.status, Status::Stopped);
}

#[test]
fn stop_ends_the_worker_within_one_step() {
    let mut h = planning_harness();
    // DP over α and β: each stage is 41⁴ ≈ 2.8 M transitions, a slow step.
    let spec = &mut h.state_mut().state.plan;
    spec.free = [false, true, true];
    spec.solvers = Solvers::Dp;
    h.get_by_label("Run").click();
    h.run();
    step_until(&mut h, |h| !h.state().planning().run.dp.points.is_empty());
    assert!(
        h.state().planning().run.dp.points.len() < 20,
        "DP finished too soon to test Stop"
    );
    h.get_by_label("Stop").click();
    h.run();
    step_until(&mut h, |h| {
        h.state().planning().stop_trace.is_some_and(|t| t.confirmed)
    });
    let trace = h.state().planning().stop_trace.unwrap();
    // Late events: the step in progress when the Stop arrives, and at most
    // one sent before it that was still in the channel when the button was
    // handled (seen once with the whole suite loading both cores). A
    // worker that ignored the Stop would send all 20 stages.
    assert!(trace.late_steps <= 2, "{trace:?}");
    h.step();
    assert!(has_text(&h, "status: stopped"), "{:?}", all_text(&h));
    assert!(h.state().planning().run.plans.is_empty());
    // The worker is free again: a small run finishes.
    h.state_mut().state.plan = PlanSpec {
        stages: 5,
        levels: 7,
        solvers: Solvers::Dp,
        ..PlanSpec::default()
    };
    h.get_by_label("Run").click();
    h.run();
    step_until(&mut h, |h| h.state().planning().run.status == Status::Done);
    assert_eq!(h.state().planning().run.plans.len(), 1);
}

#[test]
fn a_fixed_seed_ga_run_reports_the_clis_cost() {
    let mut h = planning_harness();
    h.get_by_label("Sec. 8.3, n = 1").click();
    h.run();
    h.state_mut().state.plan.ga.seed = 5;
    h.get_by_label("Run").click();
    h.run();
    step_until(&mut h, |h| h.state().planning().run.status == Status::Done);
    h.run();
    let plan = h
        .state()
        .planning()
        .run
        .plan(Method::Ga)
        .expect("a GA-DP plan")
        .clone();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_manipulab"))
        .args([
            "plan", "--method", "ga", "--n", "1", "--seed", "5", "--json",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let cli: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(cli["cost"].as_f64(), Some(plan.cost));
    let genome: Vec<u16> = serde_json::from_value(cli["genome"].clone()).unwrap();
    assert_eq!(genome, plan.genome);
    let label = format!("GA-DP: V = {}", manipulab::app::format::num(plan.cost));
    assert!(has_text(&h, &label), "{label} not in {:?}", all_text(&h));
}

#[test]
fn bad_plan_settings_show_a_message_and_nothing_runs() {
    let mut h = planning_harness();
    type Edit = (fn(&mut PlanSpec), &'static str);
    let edits: [Edit; 3] = [
        (
            |s: &mut PlanSpec| s.stages = 0,
            "⚠ stages must be at least 1",
        ),
        (
            |s: &mut PlanSpec| s.ranges[2] = [0.2, 0.2],
            "⚠ range [0.2, 0.2] of a free coordinate is empty",
        ),
        (
            |s: &mut PlanSpec| s.free = [false; 3],
            "⚠ formulation R needs 1 or 2 free coordinates",
        ),
    ];
    for (edit, message) in edits {
        h.state_mut().state.plan = PlanSpec::default();
        edit(&mut h.state_mut().state.plan);
        h.run();
        assert!(has_text(&h, message), "{message} not in {:?}", all_text(&h));
        h.get_by_label("Run").click();
        h.run();
        let p = h.state().planning();
        assert_eq!(p.run.status, Status::Idle);
        assert!(p.backend_name().is_none(), "a worker was started");
    }
}

#[test]
fn a_finished_plan_plays_back_and_exports() {
    let mut h = planning_harness();
    let dir = std::env::temp_dir().join(format!("manipulab-export-test-{}", std::process::id()));
    h.state_mut()
        .set_host(Box::new(manipulab::app::export::Files { dir: dir.clone() }));
    h.state_mut().state.plan.solvers = Solvers::Both;
    h.get_by_label("Run").click();
    h.run();
    step_until(&mut h, |h| h.state().planning().run.status == Status::Done);
    h.run();
    assert!(has_text(&h, "GA-DP − DP = "));
    // Playback moves the robot along the path.
    let before = h.state().shown_settings().pose();
    slider(&h, "t").set_value_accesskit(0.5);
    h.run();
    let after = h.state().shown_settings().pose();
    assert!(
        (after[0] - 0.55).abs() < 1e-9,
        "z follows the path: {after:?}"
    );
    assert_ne!(before, after);
    // Export the DP plan as CSV: a row per node.
    h.get_by_label("plan-dp.csv").click();
    h.run();
    let csv = std::fs::read_to_string(dir.join("manipulab-plan-dp.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 21);
    let json = std::fs::read_to_string(dir.join("manipulab-plan-ga.json"));
    assert!(json.is_err(), "only what was clicked is written");
    h.get_by_label("plan-ga.json").click();
    h.run();
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("manipulab-plan-ga.json")).unwrap())
            .unwrap();
    assert_eq!(v["plan"]["method"], "ga");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_shared_state_restores_mode_and_plan_setup() {
    let text = r#"{"mode": "Plan", "plan": {"n": 1.0, "free": [false, true, true]}, "settings": {"robot": "Pu3rpr"}}"#;
    let p = manipulab::app::parse_state(text).unwrap();
    assert_eq!(p.mode, manipulab::app::Mode::Plan);
    assert_eq!(p.plan.n, 1.0);
    let mut app = ManipulabApp::with_state(State::default());
    app.apply_state(p.clone());
    assert_eq!(app.state.clone().plan, p.plan);
    // A bare settings object still works.
    let s = manipulab::app::parse_state(r#"{"robot": "Pu3rpr"}"#).unwrap();
    assert_eq!(s.settings.robot, pu3rpr());
    assert!(manipulab::app::parse_state("not json").is_err());
}

#[test]
fn the_concepts_view_shows_the_papers_planar_examples() {
    let mut h = harness();
    h.get_by_label("Concepts").click();
    h.run();
    assert_eq!(h.state().state.mode, manipulab::app::Mode::Concepts);
    // Sec. 3.2: J = I is isotropic by the 2-norm, not by the ∞-norm.
    assert_eq!(readout(&h, "μmin = "), "μmin = 1.000 m/s");
    assert_eq!(readout(&h, "μmax = "), "μmax = 1.414 m/s");
    assert_eq!(readout(&h, "ι = "), "ι = μmin/μmax = 0.7071");
    assert_eq!(readout(&h, "κ⁻¹ = "), "κ⁻¹ = 1.000");
    assert_eq!(readout(&h, "m = "), "m = 4.000 (m/s)² (area)");
    assert!(has_text(&h, "isotropic by the 2-norm"));
    // Eq. 3.4: the mixed polygon, larger than both groups together. The
    // sweep plays (and repaints) until paused.
    h.get_by_label("Mixed actuation (eq. 3.4)").click();
    h.run_steps(3);
    let phase = h.state().animation.concepts_sweep.phase;
    h.run_steps(3);
    assert_ne!(
        phase,
        h.state().animation.concepts_sweep.phase,
        "the sweep does not play"
    );
    h.get_by_label("play").click();
    h.run();
    assert!(!h.state().animation.concepts_sweep.playing);
    let f = h.state_mut().concept_figure().clone().unwrap();
    let m = f.indices.summary.volume;
    let groups: f64 = f.indices.group_volumes.iter().map(|g| g.volume).sum();
    assert!(m > groups, "{m} vs {groups}");
    let label = format!("m = {} (m/s)² (area)", manipulab::app::format::num(m));
    assert_eq!(readout(&h, "m = "), label);
    assert!(readout(&h, "ζ = ").starts_with("ζ = μmin/μmax = "));
    // A singular block: a flat polygon, zeros, no NaN anywhere on screen.
    h.state_mut().state.concepts.jq = [[1.0, 1.0], [1.0, 1.0]];
    h.state_mut().state.concepts.jtheta = [[0.0, 0.0], [0.0, 0.0]];
    h.run();
    assert_eq!(readout(&h, "m = "), "m = 0 (m/s)² (area)");
    assert!(
        all_text(&h)
            .iter()
            .all(|t| !t.contains("NaN") && !t.contains("inf"))
    );
    // min > max is a message, not a figure.
    h.state_mut().state.concepts.q_limits[0].min = 2.0;
    h.run();
    assert!(
        all_text(&h)
            .iter()
            .any(|t| t.starts_with("⚠") && t.contains("min")),
        "{:?}",
        all_text(&h)
    );
    // The setup persists.
    let p = h.state().state.clone();
    let back: State = serde_json::from_str(&serde_json::to_string(&p).unwrap()).unwrap();
    assert_eq!(back.concepts, h.state().state.concepts);
    assert_eq!(back.mode, manipulab::app::Mode::Concepts);
}

#[test]
fn playing_the_sweep_leaves_the_state_and_the_link_unchanged() {
    let mut h = harness();
    h.get_by_label("sweep: slide one zonotope over the other")
        .click();
    h.run_steps(4);
    assert!(h.state().animation.velocity_sweep.playing);
    let state = h.state().state.clone();
    let link = h.state().shared_state().to_owned();
    assert!(!link.is_empty(), "the state was published");
    let phase = h.state().animation.velocity_sweep.phase;
    // 100 frames of 0.25 s: the sweep moves, the link is re-checked 50
    // times (twice a second) and the persisted state never changes.
    for _ in 0..100 {
        h.step();
        assert_eq!(h.state().state, state);
    }
    assert_ne!(h.state().animation.velocity_sweep.phase, phase);
    assert_eq!(h.state().shared_state(), link);
    let back = manipulab::app::parse_state(&link).unwrap();
    assert_eq!(back, state);
}

#[test]
fn a_state_round_trips_through_json_and_the_link() {
    let mut h = harness();
    h.get_by_label("PU-3RPR").click();
    h.run();
    {
        let s = &mut h.state_mut().state;
        s.settings.builtin_mut("pu3rpr").pose = Some(manipulab::pose::Pose::of([0.55, 0.1, -0.05]));
        s.settings.display.ellipsoid = true;
        s.plan.n = 1.0;
        s.plan.free = [false, true, true];
        s.concepts.jtheta = [[0.2, -0.1], [0.1, 0.2]];
        if let Some(c) = s.robot_camera.as_mut() {
            c.rotate([40.0, -10.0]);
        }
        if let Some(c) = s.velocity_camera.as_mut() {
            c.zoom(3.0);
        }
    }
    h.run_steps(4);
    let state = h.state().state.clone();
    // JSON, as eframe saves it and a settings file holds it.
    let json = serde_json::to_string(&state).unwrap();
    let back: State = serde_json::from_str(&json).unwrap();
    assert_eq!(back, state);
    // The link, as the browser puts it in the URL and reads it back.
    let link = h.state().shared_state().to_owned();
    let from_link = manipulab::app::parse_state(&link).unwrap();
    assert_eq!(from_link, state);
    // An app started from it holds the same state, cameras included, after
    // its frames.
    let h2 = harness_at(from_link);
    assert_eq!(h2.state().state, state);
}

#[test]
fn a_settings_file_with_absurd_limits_shows_a_message() {
    // Limits near f64::MAX hung the conventional indices' SVD before: the
    // app never drew its first frame.
    let text = r#"{"rpc3_prismatic": [{"min": -1e308, "max": 1e308}, {"min": -1, "max": 1}, {"min": -1, "max": 1}]}"#;
    let state = manipulab::app::parse_state(text).unwrap();
    let h = harness_at(state);
    let msg = h.state().evaluation().readout.clone().unwrap_err();
    assert!(msg.contains("supported range"), "{msg}");
    assert!(
        all_text(&h)
            .iter()
            .any(|t| t.starts_with('⚠') && t.contains("supported range"))
    );
    assert!(
        all_text(&h)
            .iter()
            .all(|t| !t.contains("NaN") && !t.contains("inf"))
    );
}

#[test]
fn a_shared_state_with_broken_cameras_is_repaired_and_says_so() {
    // Distance 0 and a field of view of 0 blanked both 3D views before,
    // with no message; an infinite distance was written back.
    let text = r#"{"mode": "Explore",
        "robot_camera": {"target": [0, 0, 0.25], "yaw": 0.5, "pitch": 0.35, "distance": 0, "fov_y": 0,
                         "home": {"target": [0, 0, 0.25], "yaw": 0.5, "pitch": 0.35, "distance": 1.9}},
        "velocity_camera": {"target": [0, 0, 0], "yaw": 0.7, "pitch": 0.4, "distance": 1e38, "fov_y": 0.7,
                            "home": {"target": [0, 0, 0], "yaw": 0.7, "pitch": 0.4, "distance": -1}}}"#;
    let state = manipulab::app::parse_state(text).unwrap();
    let mut h = harness_at(state);
    let notice = h.state().notice().unwrap().to_owned();
    assert!(
        notice.contains("robot view distance, field of view")
            && notice.contains("velocity view distance, home view"),
        "{notice}"
    );
    assert!(has_text(&h, "⚠ invalid in the loaded state"));
    for c in [
        h.state().state.robot_camera,
        h.state().state.velocity_camera,
    ] {
        let c = c.unwrap();
        assert!(c.distance.is_finite() && c.distance > 0.0 && c.distance <= 1e4);
        assert!(c.fov_y > 0.05);
        assert_eq!(c.repaired().1, Vec::<&str>::new());
    }
    // What is saved and shared is the repaired state.
    let saved = serde_json::to_string(&h.state().state).unwrap();
    assert!(!saved.contains("1e38") && !saved.contains("inf"), "{saved}");
    // Said once: dismissed, it is gone.
    h.get_by_label("Dismiss").click();
    h.run();
    assert!(h.state().notice().is_none());
    assert!(!has_text(&h, "⚠ invalid in the loaded state"));
}

/// Issue #14: a finished GA-DP run says which variant ran and offers the
/// DP check; the check runs DP beside it and shows the gap (0 for the
/// memetic GA-DP on the paper's n = 1 grid). With α and β free the
/// meshgrid plot lets the user pick the coordinate it shows.
#[test]
fn a_ga_run_offers_the_dp_check_and_the_meshgrid_picks_its_coordinate() {
    let mut h = planning_harness();
    h.state_mut().state.plan = PlanSpec::paper(1.0);
    h.run();
    h.get_by_label("Run").click();
    h.run();
    step_until(&mut h, |h| {
        h.state().planning().run.status == Status::Done
            && !h.state().planning().run.plans.is_empty()
    });
    h.run();
    assert!(has_text(&h, "memetic GA-DP"), "{:?}", all_text(&h));
    assert!(has_text(&h, "note: GA-DP stopped on its stall limit"));
    h.get_by_label("DP: run to check").click();
    h.run();
    step_until(&mut h, |h| {
        h.state().planning().run.status == Status::Done && h.state().planning().run.plans.len() == 2
    });
    h.run();
    assert!(
        has_text(&h, "GA-DP − DP = 0 (0.00 %)"),
        "{:?}",
        all_text(&h)
    );
    assert_eq!(h.state().state.plan.solvers, Solvers::Both);
    assert!(h.query_by_label("DP: run to check").is_none());
    // α and β free: two meshgrid views, and a choice between them.
    h.state_mut().state.plan.free = [false, true, true];
    h.state_mut().state.plan.levels = 11;
    h.get_by_label("Run").click();
    h.run();
    step_until(&mut h, |h| h.state().planning().run.status == Status::Done);
    h.run();
    assert_eq!(h.state().planning().run.grids.len(), 2);
    assert!(
        has_text(&h, "meshgrid: m over t and α"),
        "{:?}",
        all_text(&h)
    );
    h.get_by_label("show β").click();
    h.run();
    assert_eq!(h.state().planning().grid_shown, 1);
    assert!(
        has_text(&h, "meshgrid: m over t and β"),
        "{:?}",
        all_text(&h)
    );
}

/// A primary click at `pos`: press and release in separate frames.
fn click(h: &mut Harness<'_, ManipulabApp>, pos: egui::Pos2) {
    h.hover_at(pos);
    h.run();
    h.drag_at(pos);
    h.run();
    h.event(egui::Event::PointerButton {
        pos,
        button: egui::PointerButton::Primary,
        pressed: false,
        modifiers: egui::Modifiers::NONE,
    });
    h.run();
    h.run();
}

/// Issue #15: hovering a point of the mixed polytope's surface away from
/// its vertices gives the largest speed in that direction, and a click
/// pins it: the state keeps the direction, the status reports its speed
/// (the gauge the core computes), and a click on empty space unpins it.
#[test]
fn clicking_a_polytope_pins_the_direction_and_its_speed() {
    let mut h = harness();
    let rect = h.state().view_rect(manipulab::app::View::Velocity).unwrap();
    let cam = h.state().state.velocity_camera.unwrap();
    let v = h.state().evaluation().velocity.clone().unwrap();
    // A point on a facet, between its vertices: the middle of the face
    // nearest the camera, pulled a little to the centre of the view.
    let eye = cam.eye();
    let f = v
        .boundary
        .facets
        .iter()
        .max_by(|a, b| {
            let s = |n: [f64; 3]| (0..3).map(|k| n[k] * f64::from(eye[k])).sum::<f64>();
            s(a.normal).total_cmp(&s(b.normal))
        })
        .unwrap();
    let mid: Vec<f64> = (0..3).map(|k| f.normal[k] * f.offset).collect();
    #[allow(clippy::cast_possible_truncation)]
    let p = cam
        .project(
            [mid[0] as f32, mid[1] as f32, mid[2] as f32],
            [rect.width(), rect.height()],
        )
        .unwrap();
    let at = rect.min + egui::vec2(p[0], p[1]);
    h.hover_at(at);
    h.run();
    let text = all_text(&h);
    assert!(
        text.iter()
            .any(|t| t.starts_with("û = (") && t.contains("at most")),
        "no pick readout in {text:?}"
    );
    click(&mut h, at);
    let pin = h.state().state.settings.display.pinned.expect("pinned");
    let status: serde_json::Value = serde_json::from_str(&h.state_mut().status_json()).unwrap();
    let speed = status["pinned"]["speed"].as_f64().unwrap();
    let want = v.boundary.ray_exit(pin.direction).unwrap().speed;
    assert!((speed - want).abs() <= 1e-12 * want, "{speed} vs {want}");
    // The ray through the pixel hit the face near its middle: the pinned
    // speed is no more than the face's distance over the cosine bound.
    assert!(speed >= f.offset * (1.0 - 1e-9));
    // A click far off the polytope unpins.
    click(&mut h, rect.min + egui::vec2(4.0, rect.height() - 4.0));
    assert!(h.state().state.settings.display.pinned.is_none());
}

/// Issue #15: the atlas window runs a small atlas in the worker thread,
/// fills its cells as the command line computes them, and loads the best
/// design into the app.
#[test]
fn the_atlas_window_runs_in_the_worker_and_loads_the_best_design() {
    let mut state = State::default();
    state.atlas.open = true;
    state.atlas.vary[0] = manipulab::atlas::Vary::parse("r_b=0.15:0.25:3").unwrap();
    state.atlas.vary[1] = manipulab::atlas::Vary::parse("r_a=0.45:0.55:2").unwrap();
    state.atlas.grid = vec![4, 4, 4];
    let mut h = harness_at(state);
    h.get_by_label("Run atlas").click();
    h.run();
    let t0 = Instant::now();
    while h.state().atlas().is_running() {
        assert!(t0.elapsed().as_secs() < 60, "the atlas did not end");
        std::thread::sleep(Duration::from_millis(20));
        h.run();
    }
    let run = h.state().atlas();
    let job = h.state().state.atlas.job(&h.state().state.settings);
    let direct = job
        .run(&std::sync::atomic::AtomicBool::new(false), &|_, _| {})
        .unwrap()
        .unwrap();
    let cells: Vec<_> = run.cells.iter().map(|c| c.clone().unwrap()).collect();
    assert_eq!(cells, direct.cells);
    let best = direct.best.unwrap();
    h.get_by_label("load it").click();
    h.run();
    let s = &h.state().state.settings;
    assert_eq!(
        [s.param("r_b").unwrap(), s.param("r_a").unwrap()],
        direct.cells[best].values
    );
    let status: serde_json::Value = serde_json::from_str(&h.state_mut().status_json()).unwrap();
    assert_eq!(status["atlas"]["status"], "finished");
    assert_eq!(status["atlas"]["done"], 6);
}

/// Issue #16, item 3 (part): the UI scale is egui's zoom, kept in the
/// state: Ctrl + enlarges it and the state follows; a scale in a loaded
/// state is applied; a broken one is repaired.
#[test]
fn the_ui_scale_follows_ctrl_plus_and_persists() {
    let mut h = harness();
    assert_eq!(h.state().state.ui_scale.0, 1.0);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Plus);
    h.run();
    h.run();
    let z = h.state().state.ui_scale.0;
    assert!(z > 1.0, "Ctrl + left the scale at {z}");
    assert!((h.ctx.zoom_factor() - z).abs() < 1e-6);
    let json = serde_json::to_string(&h.state().state).unwrap();
    let back = manipulab::app::parse_state(&json).unwrap();
    assert_eq!(back.ui_scale.0, z);
    // A state with its own scale applies it; a broken one is the default.
    let mut s = State::default();
    s.ui_scale.0 = 1.75;
    let h2 = harness_at(s);
    assert!((h2.ctx.zoom_factor() - 1.75).abs() < 1e-6);
    // As in the browser, where eframe leaves the keys to the page (issue
    // #35, item 4): the app takes Ctrl =, Ctrl − and Ctrl 0 itself.
    let mut hb = harness();
    hb.ctx.options_mut(|o| o.zoom_with_keyboard = false);
    for (key, grows) in [
        (egui::Key::Equals, true),
        (egui::Key::Minus, false),
        (egui::Key::Num0, false),
    ] {
        let z0 = hb.state().state.ui_scale.0;
        hb.key_press_modifiers(egui::Modifiers::COMMAND, key);
        hb.run();
        hb.run();
        let z = hb.state().state.ui_scale.0;
        if key == egui::Key::Num0 {
            assert_eq!(z, 1.0, "Ctrl 0");
        } else {
            assert_eq!(z > z0, grows, "{key:?}: {z0} → {z}");
            assert_ne!(z, z0, "{key:?}");
        }
    }
    let mut bad = State::default();
    bad.ui_scale.0 = f32::NAN;
    let h3 = harness_at(bad);
    assert_eq!(h3.state().state.ui_scale.0, 1.0);
    assert!((h3.ctx.zoom_factor() - 1.0).abs() < 1e-6);
}

/// The app in a window of `size` points, from the defaults.
fn harness_sized(size: egui::Vec2) -> Harness<'static, ManipulabApp> {
    let builder = Harness::builder().with_size(size).with_max_steps(64);
    let app = ManipulabApp::with_render_state(State::default(), None);
    let mut h = common::build(builder, app, None);
    h.run();
    h
}

fn tour_step(h: &Harness<'_, ManipulabApp>) -> Option<usize> {
    h.state().tour().map(|(_, k)| k)
}

/// Whether the app shows step `k` of its tour: its state, bar the cameras
/// and the presenter's UI scale, and its text.
fn shows_step(h: &Harness<'_, ManipulabApp>, k: usize) {
    assert_eq!(tour_step(h), Some(k));
    let Some((t, _)) = h.state().tour() else {
        return;
    };
    let want = &t.steps[k];
    let s = &h.state().state;
    assert_eq!(s.mode, want.state.mode, "step {}", k + 1);
    assert_eq!(s.settings, want.state.settings, "step {}", k + 1);
    assert_eq!(s.plan, want.state.plan, "step {}", k + 1);
    assert_eq!(s.concepts, want.state.concepts, "step {}", k + 1);
    assert!(
        has_text(h, &want.text),
        "step {}'s text is not shown",
        k + 1
    );
    assert!(has_text(h, &format!("{} / {}", k + 1, t.steps.len())));
}

/// Issue #16, item 1: the Tour menu starts the built-in tour; Next, Back,
/// PageDown/PageUp, the arrows, Home and End step through it; each step
/// shows its text and its state (a plan step starts its plan in the
/// worker); the presenter's UI scale stays; Leave keeps the view.
#[test]
fn the_tour_steps_with_its_buttons_and_the_presenter_keys() {
    let mut h = harness();
    h.state_mut().state.ui_scale.0 = 1.25;
    h.run_steps(3);
    h.get_by_label("Tour").click();
    h.run_steps(3);
    h.get_by_label("Start the guided tour").click();
    h.run_steps(3);
    h.run_steps(3);
    shows_step(&h, 0);
    assert_eq!(h.state().state.mode, manipulab::app::Mode::Concepts);
    h.get_by_label("Next →").click();
    h.run_steps(3);
    h.run_steps(3);
    shows_step(&h, 1);
    assert!(h.state().state.concepts.sweep);
    for (key, want) in [
        (egui::Key::PageDown, 2),
        (egui::Key::ArrowRight, 3),
        (egui::Key::PageUp, 2),
        (egui::Key::ArrowLeft, 1),
        (egui::Key::ArrowDown, 2),
        (egui::Key::ArrowUp, 1),
        (egui::Key::End, 9),
        (egui::Key::Home, 0),
    ] {
        h.key_press(key);
        h.run_steps(3);
        h.run_steps(3);
        shows_step(&h, want);
    }
    // Back does nothing at the first step, Next nothing at the last.
    h.key_press(egui::Key::PageUp);
    h.run_steps(3);
    assert_eq!(tour_step(&h), Some(0));
    // Every step, in order: its state, its text, and a plan where it
    // starts one.
    let n = h.state().tour().unwrap().0.steps.len();
    for k in 0..n {
        h.state_mut().tour_go(k);
        h.run_steps(3);
        h.run_steps(3);
        shows_step(&h, k);
        let plans = h.state().tour().unwrap().0.steps[k].run_plan;
        let started = h.state().planning().run.job.is_some();
        assert_eq!(
            started,
            plans,
            "step {}: {}",
            k + 1,
            manipulab::app::plan::status_text(h.state().planning())
        );
        assert_eq!(h.state().state.ui_scale.0, 1.25);
    }
    h.key_press(egui::Key::PageDown);
    h.run_steps(3);
    assert_eq!(tour_step(&h), Some(n - 1));
    // The Table 3 step's readouts are the paper's conventional values.
    let table3 = (0..n)
        .find(|&k| {
            h.state().tour().unwrap().0.steps[k]
                .title
                .starts_with("Table 3")
        })
        .unwrap();
    h.state_mut().tour_go(table3);
    h.run_steps(3);
    h.run_steps(3);
    assert!(readout(&h, "w = ").starts_with("w = 0.334"));
    let status: serde_json::Value = serde_json::from_str(&h.state_mut().status_json()).unwrap();
    assert_eq!(status["tour"]["step"], table3 + 1);
    assert_eq!(status["tour"]["steps"], n);
    h.get_by_label("Leave the tour").click();
    h.run_steps(3);
    assert_eq!(tour_step(&h), None);
    assert!(
        readout(&h, "w = ").starts_with("w = 0.334"),
        "the view stays"
    );
}

/// The presenter's arrows are a focused slider's own: they do not step
/// the tour while one has the keyboard.
#[test]
fn a_focused_slider_keeps_its_arrow_keys() {
    let mut h = harness();
    h.state_mut()
        .start_tour(manipulab::app::tour::builtin().unwrap(), 2);
    h.run_steps(3);
    h.run_steps(3);
    shows_step(&h, 2);
    slider(&h, "z").focus();
    h.run_steps(3);
    h.key_press(egui::Key::ArrowRight);
    h.run_steps(3);
    assert_eq!(tour_step(&h), Some(2));
    // PageDown still steps.
    h.key_press(egui::Key::PageDown);
    h.run_steps(3);
    h.run_steps(3);
    assert_eq!(tour_step(&h), Some(3));
}

/// A tour of one's own, written with *Save this view as a tour step*,
/// loads back to the same view.
#[test]
fn a_saved_tour_step_loads_back_as_the_view() {
    let dir = std::env::temp_dir().join(format!("manipulab-tour-{}", std::process::id()));
    let mut h = harness();
    h.get_by_label("Table 3 (prismatic, z = 0.4)").click();
    h.run();
    h.state_mut()
        .set_host(Box::new(manipulab::app::export::Files { dir: dir.clone() }));
    h.get_by_label("Tour").click();
    h.run();
    h.get_by_label("Save this view as a tour step").click();
    h.run();
    let step = std::fs::read_to_string(dir.join("tour-step.json")).unwrap();
    let tour = manipulab::app::tour::parse(&format!(r#"{{"steps": [{step}]}}"#)).unwrap();
    assert_eq!(tour.steps[0].state.settings, h.state().state.settings);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Issue #16, item 3: below 1100 points the side panels are drawers that
/// the top bar opens, the views and plots share the width, and nothing
/// lies outside the window or over another main widget.
#[test]
fn a_narrow_window_folds_the_side_panels_into_drawers() {
    for size in [
        egui::vec2(1024.0, 768.0),
        egui::vec2(768.0, 1024.0),
        egui::vec2(390.0, 844.0),
    ] {
        let mut h = harness_sized(size);
        assert!(h.state().is_narrow());
        let marks = h.state().landmarks().clone();
        assert!(
            !marks.contains_key("slider z"),
            "{size:?}: the controls are in a closed drawer"
        );
        let screen = egui::Rect::from_min_size(egui::Pos2::ZERO, size);
        let main = [
            "Concepts",
            "Explore",
            "Plan trajectory",
            "Tour",
            "Controls drawer",
            "Readouts drawer",
            "UI scale",
            "heat map",
        ];
        for name in main {
            let r = marks[name];
            assert!(screen.contains_rect(r), "{size:?}: {name} at {r:?}");
        }
        let views = [
            h.state().view_rect(manipulab::app::View::Robot).unwrap(),
            h.state().view_rect(manipulab::app::View::Velocity).unwrap(),
        ];
        for (k, v) in views.iter().enumerate() {
            assert!(
                v.width() > 0.4 * size.x.min(size.y) && v.height() > 100.0,
                "{size:?}: view {k} {v:?}"
            );
            assert!(
                screen.expand(1.0).contains_rect(*v),
                "{size:?}: view {k} {v:?}"
            );
        }
        let mut rects: Vec<(&str, egui::Rect)> = main.iter().map(|&n| (n, marks[n])).collect();
        rects.push(("robot view", views[0]));
        rects.push(("velocity view", views[1]));
        for (i, a) in rects.iter().enumerate() {
            for b in &rects[i + 1..] {
                assert!(
                    a.1.intersect(b.1).area() < 1.0,
                    "{size:?}: {} {:?} overlaps {} {:?}",
                    a.0,
                    a.1,
                    b.0,
                    b.1
                );
            }
        }
        h.get_by_label("Controls").click();
        h.run();
        h.run();
        let drawer = h.state().landmarks()["controls drawer"];
        assert!(
            screen.expand(1.0).contains_rect(drawer),
            "{size:?}: {drawer:?}"
        );
        // Down over the plots, to the window's bottom or the controls' end
        // (about 670 points of them): not cut at the central panel.
        assert!(
            drawer.bottom() > (size.y - 60.0).min(700.0),
            "{size:?}: {drawer:?}"
        );
        let z = h.state().landmarks()["slider z"];
        assert!(
            drawer.contains_rect(z),
            "{size:?}: slider z {z:?} in {drawer:?}"
        );
        // The drawer's sliders work as the panel's.
        let before = h.state().state.settings.pose_of("rpc3")[2];
        slider(&h, "z").focus();
        h.key_press(egui::Key::ArrowRight);
        h.run();
        assert!(h.state().state.settings.pose_of("rpc3")[2] > before);
    }
    let h = harness_sized(egui::vec2(1280.0, 800.0));
    assert!(!h.state().is_narrow());
    assert!(h.state().landmarks().contains_key("slider z"));
}

/// The theme button sets the state's theme, which persists and travels
/// in links; a tour step that names none keeps the presenter's.
#[test]
fn the_theme_is_kept_in_the_state() {
    let mut h = harness();
    let dark = h.ctx.theme() == egui::Theme::Dark;
    let (label, want) = if dark {
        ("Light theme", manipulab::app::Theme::Light)
    } else {
        ("Dark theme", manipulab::app::Theme::Dark)
    };
    h.get_by_label(label).click();
    h.run();
    assert_eq!(h.state().state.theme, want);
    assert_eq!((h.ctx.theme() == egui::Theme::Dark), !dark);
    let json = serde_json::to_string(&h.state().state).unwrap();
    let back = manipulab::app::parse_state(&json).unwrap();
    assert_eq!(back.theme, want);
    let h2 = harness_at(back);
    assert_eq!((h2.ctx.theme() == egui::Theme::Dark), !dark);
    h.state_mut()
        .start_tour(manipulab::app::tour::builtin().unwrap(), 3);
    h.run_steps(3);
    assert_eq!(h.state().state.theme, want);
}

/// A mechanism file opened in the app: the selector lists it beside the
/// built-ins, the readouts show its indices (the core's, through the same
/// evaluation), its sliders move it, and the editor marks an error's line
/// and re-evaluates as the text changes.
#[test]
fn a_mechanism_file_opens_shows_its_indices_and_edits() {
    let mut h = harness();
    let (name, text) = manipulab::app::mechanism_file::EXAMPLES[0];
    h.state_mut().open_mechanism(name, text).unwrap();
    h.run();
    let s = &h.state().state.settings;
    assert_eq!(s.robot, Shown::File(0));
    // Its title in the selector, its pose sliders, its indices.
    assert!(
        h.query_by_label("Planar 3-RPR, legs and base joints actuated")
            .is_some()
    );
    let file = manipulab::described::Described::from_text(text, name).unwrap();
    let limits = manipulab::mechanism::Mechanism::default_limits(&file);
    let pose = s.pose();
    let want = manipulab::mechanism::Mechanism::velocity_model(&file, &pose, &limits)
        .unwrap()
        .indices(manipulab::PolytopeKind::Sum)
        .unwrap();
    assert_eq!(volume(&h), want.summary.volume);
    let m = readout(&h, "m = ");
    assert!(
        m.contains(&manipulab::app::format::num(want.summary.volume)),
        "{m}"
    );
    slider(&h, "φ").set_value_accesskit(0.3);
    h.run();
    assert!((h.state().state.settings.pose()[2] - 0.3).abs() < 1e-12);
    assert_ne!(readout(&h, "m = "), m);
    // The editor: a typo is marked with its line, the views keep the last
    // text that compiled; fixing it applies it.
    h.get_by_label("Edit the file").click();
    h.run();
    let editor = h.get_by_role(Role::MultilineTextInput);
    editor.focus();
    h.run();
    let before = h
        .state()
        .state
        .settings
        .current_file()
        .unwrap()
        .text
        .to_string();
    // Typed into the editor: the error and its line, over the text.
    h.get_by_role(Role::MultilineTextInput).type_text("x = [");
    h.run();
    let shown = all_text(&h);
    let at = format!("⚠ 3rpr.toml:{}:", before.matches('\n').count() + 1);
    assert!(shown.iter().any(|t| t.starts_with(&at)), "{at}");
    assert_eq!(
        h.state().state.settings.current_file().unwrap().text,
        before
    );
    let typo = before.replace("rho1 = \"norm(w1)\"", "rho1 = \"norm(w9)\"");
    let e = h.state_mut().state.settings.edit_file(&typo).unwrap_err();
    assert!(
        e.starts_with("3rpr.toml:") && e.contains("unknown name 'w9'"),
        "{e}"
    );
    assert_eq!(
        h.state().state.settings.current_file().unwrap().text,
        before
    );
    let bigger = before.replace(
        "default = 0.15\nbounds = [0, 1e3]\n\n[[parameter]]\nname = \"rho_min\"",
        "default = 0.18\nbounds = [0, 1e3]\n\n[[parameter]]\nname = \"rho_min\"",
    );
    assert_ne!(bigger, before);
    h.state_mut().state.settings.edit_file(&bigger).unwrap();
    h.run();
    assert_eq!(h.state().state.settings.param("r_b"), Some(0.18));
    // The state (and so the link) carries the file; a broken file in a
    // state is left out with a notice.
    let json = serde_json::to_string(&h.state().state).unwrap();
    let back: State = serde_json::from_str(&json).unwrap();
    assert_eq!(back.settings.files.len(), 1);
    let mut broken = back.clone();
    broken.settings.files[0].text = format!("{}\n[[[", broken.settings.files[0].text).into();
    let h2 = harness_at(broken);
    assert_eq!(h2.state().state.settings.robot, rpc3());
    assert!(
        all_text(&h2).iter().any(|t| t.contains("does not compile")),
        "{:?}",
        all_text(&h2)
    );
}

/// WCAG 2.1 AA: every text colour of both themes against what it is drawn
/// on, at 4.5:1 or more; the focus ring at 3:1 (src/app/a11y.rs,
/// `text_pairs`). Read from the style the app installed.
#[test]
fn every_text_colour_meets_wcag_aa_on_both_themes() {
    use manipulab::app::a11y;
    let h = harness();
    let mut fails = Vec::new();
    let mut n = 0;
    for (theme, dark) in [(egui::Theme::Dark, true), (egui::Theme::Light, false)] {
        let v = h.ctx.style_of(theme).visuals.clone();
        assert_eq!(v.dark_mode, dark);
        let [r, g, b] = manipulab::app::VIEW_BACKGROUND[usize::from(!dark)];
        #[allow(clippy::cast_possible_truncation)]
        let view = egui::Color32::from(egui::Rgba::from_rgb(r as f32, g as f32, b as f32));
        for (name, fg, ground, min) in a11y::text_pairs(&v, view) {
            n += 1;
            let c = a11y::contrast(fg, ground);
            if c < min {
                fails.push(format!("{theme:?}: {name}: {c:.2}:1, under {min}:1"));
            }
        }
    }
    assert!(n >= 60, "only {n} pairs measured");
    assert!(fails.is_empty(), "below WCAG AA:\n{}", fails.join("\n"));
}

/// The top bar's right-hand group (UI scale, theme, the frame time) sits
/// at the window's right edge, inside it, and Tab reaches it after the modes (its widgets
/// are laid out left to right: egui's focus order is the order of layout).
#[test]
fn the_top_bars_right_group_is_at_the_right_edge_in_reading_order() {
    let mut h = harness();
    for _ in 0..3 {
        h.run();
    }
    let marks = h.state().landmarks().clone();
    let (scale, theme, keys) = (marks["UI scale"], marks["theme"], marks["Keys"]);
    // After the theme only the frame time's label (about 170 points).
    assert!(
        theme.max.x <= 1400.0 && theme.max.x > 1400.0 - 200.0,
        "theme at {theme:?}"
    );
    assert!(
        scale.max.x < theme.min.x,
        "UI scale {scale:?} left of the theme {theme:?}"
    );
    assert!(
        keys.max.x < scale.min.x,
        "Keys {keys:?} left of UI scale {scale:?}"
    );
}

/// A screen reader's view of the pictures: each 3D view and plot is an
/// image in the accessibility tree with a name and a description in words
/// (src/app/a11y.rs, `describe`), in Explore, Concepts and Plan.
#[test]
fn the_views_and_plots_are_described_in_words() {
    let mut h = harness();
    for _ in 0..20 {
        h.run();
    }
    let described = |h: &Harness<'_, ManipulabApp>, label: &str| {
        let n = h.get_by_role_and_label(Role::Image, label);
        n.accesskit_node()
            .description()
            .map(|d| d.to_string())
            .unwrap_or_default()
    };
    let v = described(&h, "Velocity space");
    assert!(v.contains("vertices") && v.contains("m = "), "{v}");
    let r = described(&h, "3-RPC at (x, y, z) = (0.0, 0.0, 0.5)");
    assert!(r.contains("interference"), "{r}");
    let z = described(&h, "plot of m (manipulability) along z");
    assert!(z.contains("points") && z.contains("from"), "{z}");
    let m = described(&h, "heat map of m (manipulability) over x and y");
    assert!(m.contains("poses"), "{m}");
    h.get_by_label("Concepts").click();
    h.run();
    let c = described(&h, "plot of the planar velocity polygon");
    assert!(c.contains("μmin"), "{c}");
    h.get_by_label("Plan trajectory").click();
    h.run();
    for label in [
        "plot of the cost V per generation",
        "plot of the joints along the best path",
        "plot of the cumulative cost V along the path",
        "plot of m along the best path",
    ] {
        assert!(
            !described(&h, label).is_empty(),
            "{label} has no description"
        );
    }
}

/// A bundled mechanism file padded with comment lines to about 900 KB (a
/// valid file of that size, as one written by a generator would be).
fn big_file(k: usize) -> (String, String) {
    let (name, text) = manipulab::app::mechanism_file::EXAMPLES[k];
    let mut t = text.to_owned();
    let mut n = 0;
    while t.len() < 900_000 {
        t.push_str(&format!("# padding line {n:06}: {}\n", "x".repeat(60)));
        n += 1;
    }
    (format!("big-{name}"), t)
}

/// The app with the mechanism file `(name, text)` open, its plots done.
fn harness_with_file(name: &str, text: &str) -> Harness<'static, ManipulabApp> {
    let mut h = harness();
    let opened = h.state_mut().open_mechanism(name, text);
    assert!(opened.is_ok(), "{opened:?}");
    h.state_mut().finish_plot_jobs();
    for _ in 0..5 {
        h.step();
    }
    h
}

/// The lines saying that the link leaves a big file out take their place
/// in the frame after the file opens, not at the link's next publication
/// (half a second on): the z slider a drag aims at after that frame stays
/// where it was drawn (a browser run dragged the line above it instead).
#[test]
fn a_big_file_moves_no_control_after_its_first_frame() {
    let mut h = harness_with_file("small.toml", manipulab::app::mechanism_file::EXAMPLES[1].1);
    let saved = std::rc::Rc::new(std::cell::RefCell::new(Vec::new()));
    h.state_mut().set_host(Box::new(LinkHost(saved)));
    h.run_steps(3);
    let (name, big) = big_file(1);
    h.state_mut().open_mechanism(&name, &big).unwrap();
    h.step();
    h.step();
    assert_eq!(
        h.state().link_leaves_out().len(),
        1,
        "not said in the frame after"
    );
    let z = slider(&h, "z").rect();
    for _ in 0..8 {
        h.step();
    }
    assert!(has_text(&h, "⚠ The link names"), "the line is not shown");
    assert_eq!(slider(&h, "z").rect(), z, "the z slider moved");
}

/// An eframe storage in memory.
#[derive(Default)]
struct Memory(std::collections::HashMap<String, String>);

impl eframe::Storage for Memory {
    fn get_string(&self, key: &str) -> Option<String> {
        self.0.get(key).cloned()
    }
    fn set_string(&mut self, key: &str, value: String) {
        self.0.insert(key.to_owned(), value);
    }
    fn remove_string(&mut self, key: &str) {
        self.0.remove(key);
    }
    fn flush(&mut self) {}
}

/// The app with two 900 KB files opened (a pose set in each), the dark
/// theme, its files' texts kept in `store`.
fn app_with_two_big_files(store: Option<Box<dyn TextStore>>) -> ManipulabApp {
    let mut app = ManipulabApp::with_saved_in(None, store, None);
    app.state.theme = manipulab::app::Theme::Dark;
    let (n1, t1) = big_file(0);
    let (n2, t2) = big_file(3);
    for (name, text, z) in [(n1, t1, 0.3), (n2, t2, 0.42)] {
        let opened = app.open_mechanism(&name, &text);
        assert!(opened.is_ok(), "{opened:?}");
        app.state.settings.pose_mut()[2] = z;
    }
    app
}

use manipulab::app::persist::{DirStore, TextStore};

/// Issue #34, item 9: two 900 KB files opened, the app closed and started
/// again from what it saved: the state, the pose, the theme and both
/// files are back, without a notice. (Before, the saved state was 1.8 MB,
/// over its 1 MB bound, and the app started from the defaults.) Without a
/// store the saved state carries the texts, within its bound for that.
#[test]
fn two_big_files_survive_a_restart() {
    let mut app = app_with_two_big_files(None);
    let mut storage = Memory::default();
    eframe::App::save(&mut app, &mut storage);
    let saved = eframe::Storage::get_string(&storage, manipulab::app::STORAGE_KEY);
    let back = ManipulabApp::with_saved(saved.as_deref(), None);
    assert_eq!(back.notice(), None);
    assert_eq!(back.state, app.state);
    assert_eq!(back.state.settings.files.len(), 2);
    assert_eq!(back.state.settings.robot, Shown::File(1));
    assert_eq!(back.state.settings.files[0].pose[2], 0.3);
}

/// Issue #34, item 9, with the desktop's store: the saved state is small
/// and names the texts, stored once each beside it (saving again writes
/// no new file); a start with the store brings everything back, one
/// without it leaves the files out and says so.
#[test]
fn a_saved_state_names_its_files_stored_once_beside_it() {
    let dir = std::env::temp_dir().join(format!("manipulab-store-{}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    let mut app = app_with_two_big_files(Some(Box::new(DirStore::new(&dir))));
    let mut storage = Memory::default();
    eframe::App::save(&mut app, &mut storage);
    eframe::App::save(&mut app, &mut storage);
    let saved = eframe::Storage::get_string(&storage, manipulab::app::STORAGE_KEY).unwrap();
    assert!(
        saved.len() < 20_000,
        "the saved state is {} bytes",
        saved.len()
    );
    let stored: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
    assert_eq!(stored.len(), 2, "{stored:?}");
    let back = ManipulabApp::with_saved_in(Some(&saved), Some(Box::new(DirStore::new(&dir))), None);
    assert_eq!(back.notice(), None);
    assert_eq!(back.state, app.state);
    // A stored text changed on disk no longer matches its id: that file
    // is left out, the other comes back.
    let id = app.state.settings.files[0].text.id();
    std::fs::write(dir.join(format!("{id}.toml")), "name = \"x\"\n").unwrap();
    let changed =
        ManipulabApp::with_saved_in(Some(&saved), Some(Box::new(DirStore::new(&dir))), None);
    assert_eq!(changed.state.settings.files.len(), 1);
    assert_eq!(changed.state.settings.robot, Shown::File(0));
    let n = changed.notice().unwrap_or_default();
    assert!(
        n.contains("big-3rpr.toml was left out") && n.contains(&id),
        "{n}"
    );
    let without = ManipulabApp::with_saved(Some(&saved), None);
    assert!(without.state.settings.files.is_empty());
    assert_eq!(without.state.settings.robot, rpc3());
    assert_eq!(without.state.theme, manipulab::app::Theme::Dark);
    assert!(
        without
            .notice()
            .is_some_and(|n| n.contains("open the file again"))
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// Issue #34, item 9: a saved state that cannot be read is renamed aside
/// before eframe reads it, and the notice says where; one that reads (an
/// older version's, with 1.8 MB of files in it) stays where it is.
#[test]
fn an_unreadable_saved_state_is_renamed_aside() {
    use manipulab::app::persist::keep_unreadable_aside;
    let dir = std::env::temp_dir().join(format!("manipulab-aside-app-{}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    std::fs::create_dir_all(&dir).unwrap();
    let ron_file = dir.join("app.ron");
    assert_eq!(keep_unreadable_aside(&ron_file), None);
    let kv = |state: &str| {
        let kv: std::collections::HashMap<&str, &str> =
            [(manipulab::app::STORAGE_KEY, state)].into();
        ron::to_string(&kv).unwrap()
    };
    let legacy = serde_json::to_string(&app_with_two_big_files(None).state).unwrap();
    assert!(legacy.len() > 1_800_000);
    for (text, readable) in [
        (kv(&legacy), true),
        (kv("{\"settings\": {\"robot\": 3}}"), false),
        ("{ \"manipulab-v2\": ".to_owned(), false),
        (
            kv(&format!("{{\"x\": \"{}\"}}", "y".repeat(40_000_000))),
            false,
        ),
    ] {
        std::fs::write(&ron_file, &text).unwrap();
        let notice = keep_unreadable_aside(&ron_file);
        assert_eq!(ron_file.exists(), readable);
        if readable {
            assert_eq!(notice, None);
            continue;
        }
        let notice = notice.unwrap();
        let aside = notice
            .split("it is kept as ")
            .nth(1)
            .and_then(|r| r.split("; ").next())
            .unwrap_or_else(|| panic!("{notice}"));
        assert_eq!(std::fs::read_to_string(aside).unwrap(), text, "{notice}");
        assert!(notice.len() < 400, "{notice}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// Issue #34, item 9, the browser's link: a file too big for an address is
/// named by its id in the link, not carried, and the app lists it to be
/// offered; a small one is carried. The browser that stored it opens the
/// link with both files.
#[test]
fn a_link_names_a_big_file_and_carries_a_small_one() {
    let mut h = harness_with_file("small.toml", manipulab::app::mechanism_file::EXAMPLES[0].1);
    let (name, big) = big_file(3);
    h.state_mut().open_mechanism(&name, &big).unwrap();
    h.run();
    let link = h.state().shared_state().to_owned();
    assert!(
        link.len() < manipulab::app::persist::MAX_LINK_CHARS,
        "{}",
        link.len()
    );
    assert_eq!(h.state().link_leaves_out().len(), 1);
    assert_eq!(h.state().link_leaves_out()[0].0, 1);
    let state = manipulab::app::parse_state(&link).unwrap();
    assert_eq!(
        state.settings.files[0].text,
        h.state().state.settings.files[0].text
    );
    assert!(state.settings.files[1].text.is_empty());
    let mut store = manipulab::app::persist::MemoryStore::default();
    let file = &h.state().state.settings.files[1];
    store.put(&file.text.id(), &file.text).unwrap();
    let mut app = ManipulabApp::with_saved_in(None, Some(Box::new(store)), None);
    app.apply_state(state);
    assert_eq!(app.state.settings, h.state().state.settings);
    // Where the host puts the setup in a link (the browser), the robot
    // panel says so and offers the file itself.
    let saved = std::rc::Rc::new(std::cell::RefCell::new(Vec::new()));
    h.state_mut().set_host(Box::new(LinkHost(saved.clone())));
    h.run();
    let offer = format!("Save {name}");
    assert!(
        all_text(&h)
            .iter()
            .any(|t| t.contains("names big-rpc3.toml without its text")),
        "{:?}",
        all_text(&h)
    );
    h.get_by_label(&offer).click();
    h.run();
    assert_eq!(*saved.borrow(), vec![(name.clone(), big.len())]);
}

/// A host that puts the setup in a link, as the browser's, and keeps what
/// it was given to save (name, bytes).
struct LinkHost(std::rc::Rc<std::cell::RefCell<Vec<(String, usize)>>>);

impl manipulab::app::export::Host for LinkHost {
    fn save(&self, name: &str, _mime: &str, bytes: &[u8]) -> Result<String, String> {
        self.0.borrow_mut().push((name.to_owned(), bytes.len()));
        Ok(format!("downloaded {name}"))
    }
    fn shares_links(&self) -> bool {
        true
    }
}

/// Issue #34, item 10: with a 900 KB file open, a drag of z (each frame a
/// new pose, a new evaluation, the plots restarted and sampled), the
/// plots' samples and idle frames read no text at all: the settings, the
/// derived state and the plot jobs share the one text, and the compiled
/// mechanism is looked up by its identity, not by comparing contents. So
/// the file's size costs nothing per frame or per sample.
#[test]
fn a_big_files_frames_and_samples_read_no_text() {
    let (name, big) = big_file(0);
    let mut h = harness_with_file(&name, &big);
    // The link's measure of the text, once.
    for _ in 0..3 {
        h.step();
    }
    let reads = manipulab::app::model::FileText::reads_on_this_thread();
    let z0 = h.state().state.settings.pose()[2];
    for k in 0..10 {
        h.state_mut().state.settings.pose_mut()[2] = z0 + 0.01 * f64::from(k);
        h.step();
    }
    h.state_mut().finish_plot_jobs();
    for _ in 0..10 {
        h.step();
    }
    assert_eq!(
        manipulab::app::model::FileText::reads_on_this_thread(),
        reads,
        "reads of a whole text during the frames and the samples"
    );
    // The saved state, with the text in the store already: named, not
    // read (the browser makes it twice a second while the state changes).
    let mut store = manipulab::app::persist::MemoryStore::default();
    let text = h.state().state.settings.files[0].text.clone();
    store.put(&text.id(), "").unwrap();
    let mut app = ManipulabApp::with_saved_in(None, Some(Box::new(store)), None);
    let reads = manipulab::app::model::FileText::reads_on_this_thread();
    app.apply_state(h.state().state.clone());
    let saved = app.saved_state_json();
    assert!(saved.len() < 20_000 && saved.contains(&text.id()));
    assert_eq!(
        manipulab::app::model::FileText::reads_on_this_thread(),
        reads,
        "reads of a whole text for the saved state"
    );
    let shown = &h.state().shown_settings().files[0].text;
    assert!(shown.same(&h.state().state.settings.files[0].text));
    let job = h.state().plot_jobs().map.as_ref().unwrap();
    assert!(job.is_done() && job.cells.iter().any(Result::is_ok));
}

/// Not a test: frame times with a 900 KB file against a small one and the
/// built-in 3-RPC (`cargo test --release --test app -- --ignored
/// --nocapture frame_times`), for docs/PERFORMANCE.md and issue #34.
#[test]
#[ignore = "a measurement, not a test"]
fn frame_times_with_a_big_file() {
    let time = |h: &mut Harness<'static, ManipulabApp>, drag: bool| {
        let z0 = h.state().state.settings.pose()[2];
        let mut t = Vec::new();
        for k in 0..60 {
            if drag {
                #[allow(clippy::cast_precision_loss)]
                let dz = 1e-3 * (k % 20 + 1) as f64;
                h.state_mut().state.settings.pose_mut()[2] = z0 + dz;
            }
            let t0 = Instant::now();
            h.step();
            t.push(t0.elapsed().as_secs_f64() * 1e3);
        }
        t.sort_by(f64::total_cmp);
        (t[t.len() / 2], t.iter().sum::<f64>() / t.len() as f64)
    };
    let (name, small) = manipulab::app::mechanism_file::EXAMPLES[0];
    let (big_name, big) = big_file(0);
    let (big2_name, big2) = big_file(3);
    let mut cases: Vec<(&str, Harness<'static, ManipulabApp>)> = vec![
        ("3-RPC built-in", harness()),
        ("3rpr.toml (4 KB)", harness_with_file(name, small)),
        ("big 3rpr.toml (900 KB)", harness_with_file(&big_name, &big)),
    ];
    let mut two = harness_with_file(&big2_name, &big2);
    two.state_mut().open_mechanism(&big_name, &big).unwrap();
    cases.push(("two 900 KB files", two));
    for (label, h) in &mut cases {
        h.state_mut().finish_plot_jobs();
        let (idle_med, _) = time(h, false);
        let (drag_med, drag_mean) = time(h, true);
        println!(
            "{label}: idle frame median {idle_med:.2} ms; dragging z: median {drag_med:.2} ms, mean {drag_mean:.2} ms"
        );
    }
}

/// The numbers painted beside each plot's frame: (value, text, its rect),
/// the y axis's (left of the frame, within its height) and the x axis's
/// (below it, within its width), read from the frame's shapes.
fn tick_labels(
    h: &Harness<'_, ManipulabApp>,
    frame: egui::Rect,
) -> [Vec<(f64, String, egui::Rect)>; 2] {
    let mut axes = [Vec::new(), Vec::new()];
    let mut visit = |shape: &egui::Shape| {
        let egui::Shape::Text(t) = shape else {
            return;
        };
        let text = t.galley.text().trim().to_owned();
        let Ok(value) = text.replace('−', "-").parse::<f64>() else {
            return;
        };
        let r = t.visual_bounding_rect();
        let c = r.center();
        if r.right() <= frame.left() + 2.0
            && r.right() > frame.left() - 90.0
            && c.y >= frame.top() - 2.0
            && c.y <= frame.bottom() + 2.0
        {
            axes[0].push((value, text, r));
        } else if r.top() >= frame.bottom() - 2.0
            && r.top() < frame.bottom() + 30.0
            && c.x >= frame.left() - 2.0
            && c.x <= frame.right() + 2.0
        {
            axes[1].push((value, text, r));
        }
    };
    for clipped in &h.output().shapes {
        match &clipped.shape {
            egui::Shape::Vec(v) => v.iter().for_each(&mut visit),
            s => visit(s),
        }
    }
    axes
}

/// Issue #35, item 1: on every plot shown, each axis's tick labels are
/// distinct numbers in the order of their places and where the grid puts
/// them: a straight line through the first and the last label meets every
/// other at its value (to a tenth of a step). "0.1" on the 0.05 line, "0"
/// and "-0" for ±0.5, "0.01" three times each break it.
fn assert_ticks_match_their_grid(h: &Harness<'_, ManipulabApp>, when: &str) -> usize {
    let plots: Vec<(String, egui::Rect)> = h
        .query_all_by_role(Role::Image)
        .filter_map(|n| {
            let label = n.accesskit_node().label()?;
            (label.starts_with("plot of") || label.starts_with("heat map"))
                .then(|| (label, n.rect()))
        })
        .collect();
    assert!(!plots.is_empty(), "{when}: no plot");
    let mut checked = 0;
    for (label, frame) in plots {
        for (axis, mut ticks) in tick_labels(h, frame).into_iter().enumerate() {
            let at = |r: &egui::Rect| {
                f64::from(if axis == 0 {
                    r.center().y
                } else {
                    r.center().x
                })
            };
            ticks.sort_by(|a, b| at(&a.2).total_cmp(&at(&b.2)));
            let texts: Vec<&str> = ticks.iter().map(|t| t.1.as_str()).collect();
            assert!(
                !texts
                    .iter()
                    .any(|t| t.starts_with('-') && t[1..].chars().all(|c| c == '0' || c == '.')),
                "{when}, {label}: a negative zero among {texts:?}"
            );
            if ticks.len() < 2 {
                continue;
            }
            let (first, last) = (&ticks[0], &ticks[ticks.len() - 1]);
            let (p0, p1) = (at(&first.2), at(&last.2));
            assert!(
                first.0 != last.0 && p1 > p0,
                "{when}, {label}: the axis's ends read the same: {texts:?}"
            );
            let slope = (last.0 - first.0) / (p1 - p0);
            let step = ticks
                .windows(2)
                .map(|w| (w[1].0 - w[0].0).abs())
                .fold(f64::INFINITY, f64::min);
            assert!(step > 0.0, "{when}, {label}: a label repeats: {texts:?}");
            for t in &ticks {
                let want = first.0 + slope * (at(&t.2) - p0);
                assert!(
                    (t.0 - want).abs() <= 0.1 * step + 1e-12,
                    "{when}, {label}: \"{}\" stands where the grid has {want:.4}: {texts:?}",
                    t.1
                );
            }
            checked += 1;
        }
    }
    checked
}

#[test]
fn every_plots_tick_labels_match_their_grid() {
    let mut checked = 0;
    for size in [egui::vec2(1400.0, 900.0), egui::vec2(1280.0, 720.0)] {
        let mut h = harness_sized(size);
        h.run_steps(20);
        checked += assert_ticks_match_their_grid(&h, "Explore");
        h.get_by_label("Concepts").click();
        h.run_steps(3);
        checked += assert_ticks_match_their_grid(&h, "Concepts");
        h.get_by_label("Plan trajectory").click();
        h.run_steps(3);
        checked += assert_ticks_match_their_grid(&h, "an empty Plan");
        // The tour's plan steps, their plans run to the end.
        let tour = manipulab::app::tour::builtin().unwrap();
        let plans: Vec<usize> = (0..tour.steps.len())
            .filter(|&k| tour.steps[k].run_plan)
            .collect();
        assert!(!plans.is_empty());
        h.state_mut().start_tour(tour, 0);
        for k in plans {
            h.state_mut().tour_go(k);
            h.run_steps(3);
            step_until(&mut h, |h| h.state().planning().run.status == Status::Done);
            h.run_steps(3);
            assert!(!h.state().planning().run.plans.is_empty(), "step {}", k + 1);
            checked += assert_ticks_match_their_grid(&h, &format!("tour step {}", k + 1));
        }
    }
    eprintln!("{checked} axes checked");
    assert!(checked >= 20, "only {checked} axes with two labels or more");
}

/// Issue #35, item 5: Plan mode's five plots, with their frames and their
/// tick labels, inside the window at the common laptop and desktop sizes,
/// with a finished plan and its meshgrid shown.
#[test]
fn the_plan_plots_fit_the_window() {
    for size in [
        egui::vec2(1280.0, 720.0),
        egui::vec2(1366.0, 768.0),
        egui::vec2(1920.0, 1080.0),
    ] {
        let mut h = harness_sized(size);
        let tour = manipulab::app::tour::builtin().unwrap();
        let k = (0..tour.steps.len())
            .rev()
            .find(|&k| tour.steps[k].run_plan)
            .unwrap();
        h.state_mut().start_tour(tour, k);
        h.run_steps(3);
        step_until(&mut h, |h| h.state().planning().run.status == Status::Done);
        h.run_steps(3);
        let plots: Vec<(String, egui::Rect)> = h
            .query_all_by_role(Role::Image)
            .filter_map(|n| {
                let label = n.accesskit_node().label()?;
                label.starts_with("plot of").then(|| (label, n.rect()))
            })
            .collect();
        assert!(plots.len() >= 5, "{size:?}: {plots:?}");
        let screen = egui::Rect::from_min_size(egui::Pos2::ZERO, size);
        for (label, frame) in &plots {
            assert!(
                screen.contains_rect(*frame),
                "{size:?}: {label} at {frame:?} is not inside the window"
            );
            for (_, text, r) in tick_labels(&h, *frame).iter().flatten() {
                assert!(
                    screen.contains_rect(*r),
                    "{size:?}: {label}'s tick \"{text}\" at {r:?} is not inside the window"
                );
            }
        }
    }
}

/// The focused widget's role, name and value, as a screen reader reads it.
fn focused_node(h: &Harness<'_, ManipulabApp>) -> Option<(Role, String, String)> {
    #[allow(clippy::redundant_closure_for_method_calls)]
    // the method's lifetime is not general enough
    let n = h.query_by(|n| n.is_focused())?;
    let a = n.accesskit_node();
    Some((
        a.role(),
        a.label().unwrap_or_default(),
        a.value().unwrap_or_default(),
    ))
}

/// Issue #35, item 3: every Tab stop of Explore's controls has a name, a
/// number field its value with its unit, and no two fields the same name
/// (the limits were "min" and "max", twice each; UI scale, the pose values
/// and the limits "textbox ''" while edited).
#[test]
fn every_tab_stop_is_named_and_numbers_carry_their_units() {
    let mut h = harness();
    h.run_steps(5);
    let mut stops = Vec::new();
    for _ in 0..40 {
        h.key_press(egui::Key::Tab);
        h.run_steps(2);
        stops.push(focused_node(&h).expect("a Tab stop has the focus"));
    }
    let numeric = |r: Role| matches!(r, Role::Slider | Role::SpinButton | Role::TextInput);
    for (role, name, value) in &stops {
        assert!(!name.trim().is_empty(), "an unnamed stop: {stops:#?}");
        if *role == Role::Slider {
            assert!(value.ends_with(" m"), "slider {name} reads {value:?}");
        }
    }
    for want in ["x (m)", "y (m)", "z (m)"] {
        assert!(
            stops
                .iter()
                .any(|(r, n, _)| *r == Role::SpinButton && n == want),
            "no field {want:?}: {stops:#?}"
        );
    }
    assert!(
        stops.iter().any(|(_, n, _)| n.ends_with("min (m/s)")),
        "the prismatic limits' unit: {stops:#?}"
    );
    let mut names: Vec<&str> = stops
        .iter()
        .filter(|s| numeric(s.0))
        .map(|s| s.1.as_str())
        .collect();
    let n = names.len();
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), n, "two number fields share a name: {stops:#?}");
}

/// Issue #35, item 6: a notice (as a lost GPU's) moves no control from
/// under the pointer, a drag aimed at the z slider right after it moves z,
/// and the same line twice is one line.
#[test]
fn a_notice_moves_nothing_and_says_a_line_once() {
    let mut h = harness();
    h.run_steps(5);
    let z_slider = |h: &Harness<'_, ManipulabApp>| slider(h, "z").rect();
    let before = z_slider(&h);
    let line = "the browser took the GPU away and gave it back: the setup, the tour and the plans are as they were";
    h.state_mut().add_notice(line);
    h.run_steps(3);
    assert!(
        has_text(&h, "the browser took the GPU away"),
        "no notice shown"
    );
    assert_eq!(z_slider(&h), before, "the notice moved the z slider");
    h.state_mut().add_notice(line);
    h.run_steps(2);
    assert_eq!(h.state().notice(), Some(line), "a line said twice");
    // A drag along the z slider's rail, where it was drawn before.
    let (z0, y0) = (
        h.state().state.settings.pose()[2],
        h.state().state.settings.pose()[1],
    );
    let r = before;
    let (from, to) = (
        egui::pos2(r.left() + 0.2 * r.width(), r.center().y),
        egui::pos2(r.left() + 0.5 * r.width(), r.center().y),
    );
    h.hover_at(from);
    h.run();
    h.drag_at(from);
    h.run();
    h.hover_at(to);
    h.run();
    h.drop_at(to);
    h.run_steps(3);
    let pose = h.state().state.settings.pose();
    assert!(pose[2] != z0, "the drag did not move z: {pose:?}");
    assert_eq!(pose[1], y0, "the drag moved y");
}

/// A file of one group and no bodies, whose m spans e⁸ over x and y
/// (`q = exp(4x), exp(4y), z`).
const NO_BODIES: &str = r#"
name = "Exponential axes"
id = "exp-axes"
source = "a test"

[[task]]
name = "x"
unit = "m"
kind = "axial"
range = [0, 1]

[[task]]
name = "y"
unit = "m"
kind = "axial"
range = [0, 1]

[[task]]
name = "z"
unit = "m"
kind = "axial"
range = [0, 1]

[quantities]
p = "[exp(4 * x), exp(4 * y), z]"

[[group]]
name = "axes"
kind = "prismatic"
actuator = [
    { name = "a", coordinate = "p.x", speed = 1 },
    { name = "b", coordinate = "p.y", speed = 1 },
    { name = "c", coordinate = "p.z", speed = 1 },
]
"#;

/// Issue #35, item 7: a file without bodies says so plainly (not as an
/// error), its heat map of a span of e⁸ is on a log colour scale, and its
/// one group's dexterity is ι, as the command line prints it.
#[test]
fn a_file_without_bodies_reads_plainly_with_a_log_map_and_its_iota() {
    let mut h = harness_with_file("exp.toml", NO_BODIES);
    *h.state_mut().state.settings.pose_mut() = manipulab::pose::Pose::of([0.5, 0.5, 0.5]);
    h.state_mut().finish_plot_jobs();
    h.run_steps(5);
    assert!(
        has_text(&h, "this mechanism declares no bodies"),
        "{:?}",
        all_text(&h)
            .into_iter()
            .filter(|t| t.contains("bodies"))
            .collect::<Vec<_>>()
    );
    assert!(!has_text(&h, "no bodies at this pose"));
    let map = h
        .query_all_by_role(Role::Image)
        .find(|n| {
            n.accesskit_node()
                .label()
                .is_some_and(|l| l.starts_with("heat map"))
        })
        .expect("a heat map");
    let d = map
        .accesskit_node()
        .description()
        .unwrap_or_default()
        .to_string();
    assert!(d.contains("(log colour scale)"), "{d}");
    h.state_mut().state.settings.display.plot_index = manipulab::app::model::PlotIndex::Dexterity;
    h.state_mut().finish_plot_jobs();
    h.run_steps(5);
    assert!(
        h.query_all_by_role(Role::Image).any(|n| n
            .accesskit_node()
            .label()
            .is_some_and(|l| l.starts_with("heat map of ι (dexterity)"))),
        "no heat map of ι"
    );
}

/// Issue #35, item 8: at 200 % every plot's y-axis label stays beside its
/// frame, below the plot's title (the rotated label of a short plot ran up
/// into the title).
#[test]
fn at_200_percent_the_y_labels_stay_beside_their_plots() {
    for mode in ["Explore", "Plan trajectory", "Concepts"] {
        // 1280 × 800 at 200 %: 640 × 400 points.
        let mut h = harness_sized(egui::vec2(640.0, 400.0));
        h.run_steps(5);
        if mode != "Explore" {
            h.get_by_label(mode).click();
            h.run_steps(5);
        }
        // Short windows show the plots in the views' place, one toggle away.
        if let Some(n) = h.query_by_label("Plots") {
            n.click();
            h.run_steps(5);
        }
        let frames: Vec<(String, egui::Rect)> = h
            .query_all_by_role(Role::Image)
            .filter_map(|n| {
                let label = n.accesskit_node().label()?;
                label.starts_with("plot of").then(|| (label, n.rect()))
            })
            .collect();
        for clipped in &h.output().shapes {
            let mut check = |shape: &egui::Shape| {
                let egui::Shape::Text(t) = shape else { return };
                if t.angle.abs() < 1.0 {
                    return;
                }
                let r = t.visual_bounding_rect();
                // The frame this label stands beside: left of it, overlapping it.
                if let Some((label, f)) = frames.iter().find(|(_, f)| {
                    r.right() <= f.left() + 2.0
                        && r.right() > f.left() - 80.0
                        && r.bottom() > f.top()
                        && r.top() < f.bottom()
                }) {
                    assert!(
                        r.top() >= f.top() && r.bottom() <= f.bottom(),
                        "{mode}: {label}'s y label \"{}\" at {r:?} runs past its frame {f:?}",
                        t.galley.text()
                    );
                }
            };
            match &clipped.shape {
                egui::Shape::Vec(v) => v.iter().for_each(&mut check),
                s => check(s),
            }
        }
    }
}

/// Issue #35, item 8: the editor's error names its line and a button
/// brings that line into view (an error at the end of a long file, the
/// view at its top).
#[test]
fn the_editor_scrolls_to_its_errors_line() {
    let (name, text) = manipulab::app::mechanism_file::EXAMPLES[0];
    let mut long = text.to_owned();
    for n in 0..300 {
        long.push_str(&format!("# comment line {n}\n"));
    }
    let last = long.matches('\n').count() + 1;
    let mut h = harness_with_file(name, &long);
    h.get_by_label("Edit the file").click();
    h.run();
    h.get_by_role(Role::MultilineTextInput).focus();
    h.run();
    let editor_top = |h: &mut Harness<'_, ManipulabApp>| {
        let q: serde_json::Value = serde_json::from_str(&h.state_mut().status_json()).unwrap();
        q["widgets"]["mechanism editor"][1].as_f64().unwrap()
    };
    // A typo at the end, where the cursor is.
    h.get_by_role(Role::MultilineTextInput).type_text("x = [");
    h.run_steps(2);
    assert!(
        has_text(&h, &format!("⚠ {name}:{last}:")),
        "no error at line {last}"
    );
    // The view stays at the text's top (the line typed at is 300 lines
    // below it).
    let at_top = editor_top(&mut h);
    h.get_by_label(&format!("Go to line {last}")).click();
    h.run_steps(3);
    let shown = editor_top(&mut h);
    assert!(
        shown < at_top - 1000.0,
        "the text's top went from {at_top} to {shown}: line {last} not brought into view"
    );
}

/// Issue #36: 10 000 different task ranges typed into the editor keep
/// nothing for the program's life (a range was kept in each distinct
/// mechanism's names, found again by a linear scan): the first edit's
/// names are held by no one but this test once the others replace it.
#[test]
fn ten_thousand_ranges_typed_keep_memory_flat() {
    let (name, text) = manipulab::app::mechanism_file::EXAMPLES[0];
    let mut h = harness_with_file(name, text);
    let anchor = "range = [";
    let at = text.find(anchor).expect("a task range") + anchor.len();
    let with_range = |k: usize| {
        let end = text[at..].find(']').unwrap() + at;
        format!("{}-0.3{k:05}, 0.3]{}", &text[..at], &text[end + 1..])
    };
    h.state_mut()
        .state
        .settings
        .edit_file(&with_range(0))
        .unwrap();
    let first = h.state().state.settings.kind().task()[0].name.clone();
    assert!(first.holders().is_some(), "a file's name is its own");
    for k in 1..10_000 {
        h.state_mut()
            .state
            .settings
            .edit_file(&with_range(k))
            .unwrap();
    }
    assert_eq!(
        first.holders(),
        Some(1),
        "the first edit's names are still held after 10 000 others"
    );
    let range = h.state().state.settings.kind().task()[0].range;
    assert!((range.0 + 0.309_999).abs() < 1e-12, "{range:?}");
}

/// A file singular on the plane x = 0 (`p.x = x³`) whose two rods meet
/// wherever |y| < 0.2.
const CUBIC: &str = r#"name = "Cubic"
id = "cubic"
source = "a test"

[[task]]
name = "x"
unit = "m"
kind = "axial"
range = [-1, 1]

[[task]]
name = "y"
unit = "m"
kind = "axial"
range = [-1, 1]

[[task]]
name = "z"
unit = "m"
kind = "axial"
range = [-1, 1]

[quantities]
p = "[x * x * x, y, z]"

[[group]]
name = "axes"
kind = "prismatic"
actuator = [
    { name = "a", coordinate = "p.x", speed = 1 },
    { name = "b", coordinate = "p.y", speed = 1 },
    { name = "c", coordinate = "p.z", speed = 1 },
]

[[body]]
name = "rod a"
capsule = ["[0, 0, 0]", "[0, 0, 1]"]
radius = "0.1"

[[body]]
name = "rod b"
capsule = ["[0, y, 0]", "[1, y, 0]"]
radius = "0.1"

[interference]
pairs = [["rod a", "rod b"]]
"#;

/// Issue #36: one classification everywhere. The same poses of a file —
/// one both singular and interfering among them — are classified alike by
/// the app's plot and heat-map samples, `index` and `gmi`: out of reach,
/// then interference, then singular (the plots called a singular and
/// interfering pose out of reach, the GMI interfering).
#[test]
fn a_pose_is_classified_alike_by_the_plots_index_and_gmi() {
    use manipulab::app::model::Excluded;
    let mut h = harness_with_file("cubic.toml", CUBIC);
    let cases: [([f64; 3], Result<(), Excluded>); 4] = [
        ([0.0, 0.0, 0.3], Err(Excluded::Interference)),
        ([0.0, 0.5, 0.3], Err(Excluded::Unreachable)),
        ([0.5, 0.0, 0.3], Err(Excluded::Interference)),
        ([0.5, 0.5, 0.3], Ok(())),
    ];
    let dir = std::env::temp_dir().join(format!("manipulab-classes-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("cubic.toml");
    std::fs::write(&file, CUBIC).unwrap();
    let bin = env!("CARGO_BIN_EXE_manipulab");
    for (pose, want) in cases {
        *h.state_mut().state.settings.pose_mut() = manipulab::pose::Pose::from(pose);
        let got = h.state().state.settings.sample().map(|_| ());
        assert_eq!(got, want, "the plots' sample at {pose:?}");
        let p = format!("{},{},{}", pose[0], pose[1], pose[2]);
        let out = std::process::Command::new(bin)
            .args(["index", "--mechanism", file.to_str().unwrap(), "--pose", &p])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        let table = String::from_utf8_lossy(&out.stdout);
        // An interfering pose that has indices prints them and says so.
        let said = match want {
            Ok(()) => out.status.success() && !table.contains("INTERFERENCE"),
            Err(Excluded::Interference) => {
                err.contains("interference") || table.contains("INTERFERENCE")
            }
            Err(Excluded::Unreachable) => err.contains("singular"),
        };
        assert!(said, "index at {p} ({want:?}): {err}");
    }
    // The GMI over those four and two more: x ∈ {-0.5, 0, 0.5}, y ∈ {0, 0.5}.
    let out = std::process::Command::new(bin)
        .args([
            "gmi",
            "--mechanism",
            file.to_str().unwrap(),
            "--grid",
            "3,2,1",
            "--workspace=-0.5,0.5,0,0.5,0.2,0.4",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let g: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        (
            g["excluded_interference"].as_u64(),
            g["singular"].as_u64(),
            g["samples"].as_u64()
        ),
        (Some(3), Some(1), Some(2)),
        "{g}"
    );
    // The heat map's cells at z = 0.3 are the samples: (0, 0) interferes.
    *h.state_mut().state.settings.pose_mut() = manipulab::pose::Pose::of([0.0, 0.0, 0.3]);
    h.state_mut().finish_plot_jobs();
    h.run_steps(3);
    let map = h
        .query_all_by_role(Role::Image)
        .find(|n| {
            n.accesskit_node()
                .label()
                .is_some_and(|l| l.starts_with("heat map"))
        })
        .expect("a heat map");
    let d = map
        .accesskit_node()
        .description()
        .unwrap_or_default()
        .to_string();
    assert!(d.contains("interfere"), "{d}");
}

/// Two legs from (±0.1, 0, 0) to a point at y ≈ 0.25: no bodies, no
/// `[[draw]]`, a fifth of the size the default robot camera frames.
const POINTS_ONLY: &str = r#"name = "Points only"
id = "points-only"
source = "a test: a planar two-leg linkage, no bodies, no [[draw]]"

[[task]]
name = "x"
unit = "m"
kind = "axial"
range = [-0.15, 0.15]

[[task]]
name = "y"
unit = "m"
kind = "axial"
range = [0.15, 0.35]

[[task]]
name = "z"
unit = "m"
kind = "axial"
range = [0, 0.2]

[[parameter]]
name = "d"
default = 0.1
bounds = [0.01, 1]

[quantities]
a1 = "[-d, 0, 0]"
a2 = "[d, 0, 0]"
p = "[x, y, z]"
l1 = "norm(p - a1)"
l2 = "norm(p - a2)"

[[group]]
name = "legs"
kind = "prismatic"
actuator = [
    { name = "l1", coordinate = "l1", speed = 0.2 },
    { name = "l2", coordinate = "l2", speed = 0.2 },
    { name = "lz", coordinate = "z", speed = 0.2 },
]
"#;

/// Issue #35, item 7: a file drawn by its points is framed in the robot
/// view (its drawing's sphere, 0.2 m, sat in a fifth of the default view);
/// a built-in keeps the default camera.
#[test]
fn a_small_files_points_are_framed_in_the_robot_view() {
    let h = harness();
    let default = manipulab::app::camera::OrbitCamera::default();
    let cam = h.state().state.robot_camera.unwrap();
    assert_eq!(
        (cam.target, cam.distance),
        (default.target, default.distance)
    );
    let h = harness_with_file("points.toml", POINTS_ONLY);
    let cam = h.state().state.robot_camera.unwrap();
    assert!(
        cam.distance < 0.6 * default.distance,
        "distance {}",
        cam.distance
    );
    // The points' centre: x 0, y from 0 to 0.25, z from 0 to 0.1.
    assert!(
        (cam.target[1] - 0.125).abs() < 0.02 && cam.target[0].abs() < 0.02,
        "{:?}",
        cam.target
    );
}

/// Issue #36: a saved state and a link written before each mechanism had
/// its own settings (the robots' flat fields, recorded from that version
/// in tests/fixtures/) open with every value where it was.
#[test]
fn states_and_links_written_before_still_open() {
    use manipulab::limits::Limit;
    let lim = |a: f64, b: f64| Limit { min: a, max: b };
    let text = include_str!("fixtures/state-before-36.json");
    let mut s = manipulab::app::parse_state(text).unwrap().settings;
    assert_eq!(s.robot, pu3rpr());
    assert_eq!(&s.pose()[..], &[0.55, 0.1, -0.05]);
    assert_eq!(s.param("cable_min"), Some(0.25));
    assert_eq!(
        s.limits(),
        [
            lim(-0.3, 0.3),
            lim(-0.5, 0.5),
            lim(-0.5, 0.5),
            lim(-0.2, 0.2)
        ]
    );
    assert!(s.display.ellipsoid);
    s.show_builtin("rpc3");
    assert_eq!(&s.pose()[..], &[0.01, 0.02, 0.45]);
    assert_eq!(s.variant("actuation").as_deref(), Some("prismatic"));
    assert_eq!(s.param("r_a"), Some(0.55));
    assert_eq!(
        s.limits(),
        [lim(-1.0, 1.0), lim(-1.0, 1.0), lim(-0.25, 0.25)]
    );
    // The revolute limits wait for their variant.
    s.set_variant("actuation", "revolute");
    assert_eq!(s.limits()[0], lim(-0.4, 0.6));
    assert!(s.evaluate().readout.is_ok());
    // Written back, it is in today's form and reads back the same.
    let json = serde_json::to_value(&s).unwrap();
    assert!(json.get("rpc3_pose").is_none(), "{json}");
    let again: Settings = serde_json::from_value(json).unwrap();
    assert_eq!(again, s);

    let link = include_str!("fixtures/link-before-36.json");
    let l = manipulab::app::parse_state(link).unwrap();
    assert_eq!(l.settings.robot, rpc3());
    assert_eq!(l.settings.variant("actuation").as_deref(), Some("revolute"));
    assert_eq!(&l.settings.pose()[..], &[0.01, 0.02, 0.45]);
    // A settings file in that form is read strictly: its keys are known.
    assert!(manipulab::app::parse_state_strict(link).is_ok());
}

/// Issue #36: a built-in added to the registry (the tests' Cartesian 3-P,
/// the core's `cartesian` feature, on for the app's tests) is in the robot
/// menu, with its pose sliders, readouts and plots, and nothing else
/// edited; what the user sets for it is its own.
#[test]
fn a_new_builtin_is_in_the_robot_menu_with_its_sliders_readouts_and_plots() {
    let mut h = harness();
    h.get_by_label("Cartesian 3-P").click();
    h.run();
    let cartesian = Shown::builtin_named("cartesian").expect("the tests' built-in");
    assert_eq!(h.state().state.settings.robot, cartesian);
    // J = I and ±0.5 m/s on each axis: m = 1 m³/s³, μmin = 0.5, μmax = √3/2.
    assert!(
        readout(&h, "m = ").starts_with("m = 1.000"),
        "{}",
        readout(&h, "m = ")
    );
    assert!(readout(&h, "m = ").ends_with("m³/s³"));
    slider(&h, "x").set_value_accesskit(0.25);
    h.run();
    assert_eq!(&h.state().state.settings.pose()[..], &[0.25, 0.5, 0.5]);
    h.state_mut().finish_plot_jobs();
    h.run_steps(3);
    for label in [
        "plot of m (manipulability) along z",
        "heat map of m (manipulability) over x and y",
    ] {
        let n = h.get_by_role_and_label(Role::Image, label);
        let d = n
            .accesskit_node()
            .description()
            .map(|d| d.to_string())
            .unwrap_or_default();
        assert!(d.contains("points") || d.contains("poses"), "{label}: {d}");
    }
    // Its pose is its own: the 3-RPC's is where it was.
    h.get_by_label("3-RPC").click();
    h.run();
    assert_eq!(h.state().state.settings.pose(), Settings::default().pose());
    h.get_by_label("Cartesian 3-P").click();
    h.run();
    assert_eq!(&h.state().state.settings.pose()[..], &[0.25, 0.5, 0.5]);
}

/// Hand-edited per-mechanism settings (issue #36): absurd parameters,
/// poses and limits, an unknown variant value, an unknown built-in's entry,
/// a pose of -0 — the app runs, says what is wrong, and shows no NaN; an
/// unknown robot is one error of the state.
#[test]
fn hand_edited_mechanism_settings_run_the_app() {
    for settings in [
        r#"{"builtins": {"rpc3": {"params": {"r_a": 1e308}, "pose": [1e308, -1e-300, 0.5]}}}"#,
        r#"{"builtins": {"rpc3": {"limits": {"ḋ1": {"min": -1e308, "max": 1e308}, "nobody": {"min": 0, "max": 1}}}}}"#,
        r#"{"builtins": {"rpc3": {"variants": {"actuation": "bogus", "colour": "red"}}}}"#,
        r#"{"robot": "pu3rpr", "builtins": {"pu3rpr": {"params": {"cable_speed": -0.0}, "pose": [-0.0, -0.0, -0.0]}, "delta": {"pose": [1, 2, 3]}}}"#,
        r#"{"robot": {"File": 200}}"#,
    ] {
        let state =
            manipulab::app::parse_state(settings).unwrap_or_else(|e| panic!("{settings}: {e}"));
        let mut h = harness_at(state);
        h.run_steps(3);
        let text = all_text(&h);
        assert!(
            text.iter()
                .all(|t| !t.contains("NaN") && !t.contains("inf ")),
            "{settings}: {text:?}"
        );
    }
    let e = manipulab::app::parse_state(r#"{"robot": "delta"}"#).unwrap_err();
    assert!(e.contains("no built-in mechanism 'delta'"), "{e}");
}

/// Body sizes per mechanism (issue #36): the Bodies panel offers the sizes
/// the shown mechanism declares, at their defaults; a size set for one is
/// kept while another is shown, and "default sizes" resets the shown
/// one's only.
#[test]
fn the_bodies_panel_offers_the_mechanisms_own_sizes() {
    let mut h = harness();
    h.get_by_label("Bodies (interference)").click();
    h.run();
    let has = |h: &Harness<'_, ManipulabApp>, l: &str| all_text(h).iter().any(|t| t == l);
    for l in ["leg radius", "base thickness", "joint length", "margin"] {
        assert!(has(&h, l), "the 3-RPC's {l}");
    }
    assert!(!has(&h, "cable radius") && !has(&h, "rod radius"));
    h.get_by_label("leg radius (m)").set_value_accesskit(0.02);
    h.run();
    let bodies = |h: &Harness<'_, ManipulabApp>| h.state().state.settings.bodies.clone();
    assert_eq!(bodies(&h).get("leg_radius"), Some(0.02));
    assert_eq!(bodies(&h).iter().count(), 1, "only the size changed is set");
    h.get_by_label("PU-3RPR").click();
    h.run();
    for l in [
        "cable radius",
        "barrel radius",
        "barrel length",
        "rod radius",
    ] {
        assert!(has(&h, l), "the PU-3RPR's {l}");
    }
    assert!(!has(&h, "leg radius"));
    h.get_by_label("cable radius (m)")
        .set_value_accesskit(0.004);
    h.run();
    assert_eq!(bodies(&h).get("cable_radius"), Some(0.004));
    h.get_by_label("default sizes").click();
    h.run();
    assert_eq!(bodies(&h).get("cable_radius"), None);
    assert_eq!(bodies(&h).get("leg_radius"), Some(0.02), "the 3-RPC's kept");
    h.get_by_label("3-RPC").click();
    h.run();
    h.get_by_label("default sizes").click();
    h.run();
    assert_eq!(bodies(&h).iter().count(), 0);
}

/// A state or link may hold any body sizes by name (issue #36): a bad size
/// of the shown mechanism's is named on screen and nothing is checked for
/// interference; a bad size no shown mechanism declares changes nothing.
#[test]
fn a_bad_body_size_in_a_state_is_named_and_anothers_is_ignored() {
    let bad = manipulab::app::parse_state(r#"{"settings": {"bodies": {"margin": -1}}}"#).unwrap();
    let h = harness_at(bad);
    assert!(
        all_text(&h)
            .iter()
            .any(|t| t.starts_with("⚠ body sizes: margin -1 is outside")),
        "{:?}",
        all_text(&h)
            .iter()
            .filter(|t| t.contains("bod"))
            .collect::<Vec<_>>()
    );
    assert!(
        h.state().evaluation().readout.is_ok(),
        "the indices still show"
    );
    let other =
        manipulab::app::parse_state(r#"{"settings": {"bodies": {"elsewhere": -1}}}"#).unwrap();
    let h = harness_at(other);
    assert!(
        all_text(&h).iter().any(|t| t.starts_with("min clearance")),
        "the 3-RPC's bodies are checked"
    );
    assert!(all_text(&h).iter().all(|t| !t.contains("body sizes")));
}
