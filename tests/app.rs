//! UI tests of the app, headless (egui_kittest, no GPU): the widgets a user
//! touches change what the readouts say.
#![cfg(feature = "app")]

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable as _};
use manipulab::app::model::{RobotKind, Settings};
use manipulab::app::{ManipulabApp, Persisted};

fn harness() -> Harness<'static, ManipulabApp> {
    let mut h = Harness::builder()
        .with_size(egui::vec2(1400.0, 900.0))
        .with_max_steps(64)
        .build_eframe(|cc| ManipulabApp::new(cc));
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
    let r = h.state().evaluation.readout.as_ref();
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
    assert!((h.state().settings.rpc3_pose[2] - 0.55).abs() < 1e-9);
    let after = readout(&h, "m = ");
    assert_ne!(before, after, "m readout did not change");
    assert_ne!(w_before, readout(&h, "w = "));
    // The readout is the core's number, formatted.
    let m = volume(&h);
    assert!(
        after.contains(&manipulab::app::panels::num(m)),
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
    let s = &h.state().settings;
    assert_eq!(s.robot, RobotKind::Rpc3);
    assert_eq!(s.rpc3_pose, [0.0, 0.0, 0.4]);
    // Paper Table 3 at z = 0.4: w = 0.334; new manipulability 8.018 = 3 m.
    let w = readout(&h, "w = ");
    assert!(w.starts_with("w = 0.334"), "{w}");
    let m = readout(&h, "m = ");
    assert!(m.starts_with("m = 2.67"), "{m}");
    // And the sec. 8.3 preset switches to the PU-3RPR at the path start.
    h.get_by_label("Sec. 8.3, n = 1 (PU-3RPR)").click();
    h.run();
    assert_eq!(h.state().settings.robot, RobotKind::Pu3rpr);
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
    assert!(h.state().faults.any());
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
    let p = h.state().persisted();
    let json = serde_json::to_string(&p).unwrap();
    let back: Persisted = serde_json::from_str(&json).unwrap();
    assert_eq!(back, p);
    assert_eq!(
        ManipulabApp::with_state(back).settings.robot,
        RobotKind::Pu3rpr
    );
    h.get_by_label("Reset to defaults").click();
    h.run();
    assert_eq!(h.state().settings, Settings::default());
}

#[test]
fn bad_limits_are_a_message() {
    let mut h = harness();
    h.state_mut().settings.rpc3_prismatic[0].min = 1.0;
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
    let rect = h.state().velocity_rect.unwrap();
    let cam = h.state().velocity_camera;
    let v = h.state().evaluation.velocity.clone().unwrap();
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
        .evaluation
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
    assert_eq!(s.robot, RobotKind::Pu3rpr);
    assert_eq!(s.pu_pose, [0.6, 0.1, -0.05]);
    assert_eq!(s.rpc3_pose, Settings::default().rpc3_pose);
}
