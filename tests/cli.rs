//! The command line as scripts use it: JSON on stdout, one-line errors.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_manipulab"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// Run the binary with no display (the app's start stops at its display
/// check, after reading its files).
fn run_without_display(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_manipulab"))
        .args(args)
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("WAYLAND_SOCKET")
        .output()
        .unwrap()
}

fn json(args: &[&str]) -> serde_json::Value {
    let out = run(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("valid JSON")
}

/// Each command fails, prints nothing on stdout, and one stderr line that
/// names the bad value.
fn assert_one_line_errors(cases: &[(&[&str], &str)]) {
    for (args, needle) in cases {
        let out = run(args);
        assert!(!out.status.success(), "{args:?} should fail");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(
            err.contains(needle),
            "{args:?}: '{err}' does not name '{needle}'"
        );
        assert!(out.stdout.is_empty(), "{args:?}");
    }
}

#[test]
fn index_json_has_every_field() {
    let v = json(&[
        "index",
        "--robot",
        "rpc3",
        "--actuation",
        "mixed",
        "--pose",
        "0,0,0.5",
        "--json",
    ]);
    for k in [
        "yoshikawa",
        "inv_condition",
        "volume",
        "mu_min",
        "mu_max",
        "dexterity",
        "origin_inside",
        "vertices",
        "facets",
    ] {
        assert!(!v[k].is_null(), "missing {k}");
    }
    let g = &v["group_volumes"];
    assert!(g["prismatic"].as_f64().unwrap() > 0.0 && g["revolute"].as_f64().unwrap() > 0.0);
    assert!(v["volume"].as_f64().unwrap() > g["prismatic"].as_f64().unwrap());
    assert_eq!(v["origin_inside"], true);
    assert_eq!(v["vertices"], 32);
}

#[test]
fn index_matches_the_library() {
    let v = json(&[
        "index",
        "--actuation",
        "prismatic",
        "--pose",
        "0,0,0.4",
        "--limits",
        "1,1,0.25",
        "--json",
    ]);
    let lim: Vec<manipulab::Limit> = [1.0, 1.0, 0.25]
        .iter()
        .map(|&x| manipulab::Limit::symmetric(x).unwrap())
        .collect();
    let i = manipulab::robots::rpc3::Rpc3::default()
        .velocity_model(
            [0.0, 0.0, 0.4],
            manipulab::robots::rpc3::Actuation::Prismatic,
            &lim,
        )
        .unwrap()
        .indices(manipulab::PolytopeKind::Sum)
        .unwrap();
    assert_eq!(v["volume"].as_f64().unwrap(), i.summary.volume);
    assert_eq!(v["yoshikawa"].as_f64().unwrap(), i.yoshikawa);
}

#[test]
fn asymmetric_limits_and_negative_coordinates() {
    let v = json(&[
        "index",
        "--actuation",
        "prismatic",
        "--pose",
        "-0.05,0.02,0.5",
        "--limits",
        "0:0.25,-0.25:0.25,-0.25:0.25",
        "--json",
    ]);
    // Actuator 1 can only extend: the origin lies on the boundary.
    assert_eq!(v["origin_inside"], false);
    assert_eq!(v["mu_min"], 0.0);
    assert_eq!(v["dexterity"], 0.0);
    assert!(v["volume"].as_f64().unwrap() > 0.0);
    let c = json(&[
        "index",
        "--pose",
        "0,0,0.5",
        "--polytope",
        "consistent",
        "--json",
    ]);
    assert_eq!(c["polytope"], "consistent");
    assert!(c["volume"].as_f64().unwrap() < c["group_volumes"]["revolute"].as_f64().unwrap());
}

#[test]
fn gmi_json() {
    let v = json(&[
        "gmi",
        "--robot",
        "rpc3",
        "--actuation",
        "prismatic",
        "--grid",
        "5,5,5",
        "--json",
    ]);
    assert_eq!(v["samples"], 125);
    assert_eq!(v["excluded"], 0);
    let g = v["gmi"].as_f64().unwrap();
    assert!((0.2..0.23).contains(&g), "{g}");
    let w = json(&[
        "gmi",
        "--actuation",
        "prismatic",
        "--grid",
        "3,3,6",
        "--workspace",
        "-0.05,0.05,-0.05,0.05,0.5,1.0",
        "--json",
    ]);
    assert!(w["excluded"].as_u64().unwrap() > 0);
    assert_eq!(
        w["samples"].as_u64().unwrap() + w["excluded"].as_u64().unwrap(),
        54
    );
}

#[test]
fn bad_input_exits_non_zero_with_one_line_naming_the_value() {
    let cases: &[(&[&str], &str)] = &[
        (&["index", "--robot", "scara", "--pose", "0,0,0.5"], "scara"),
        (
            &["index", "--actuation", "hydraulic", "--pose", "0,0,0.5"],
            "hydraulic",
        ),
        (&["index", "--pose", "0,0"], "0,0"),
        (&["index", "--pose", "0,zero,0.5"], "zero"),
        (&["index", "--pose", "0,0,inf"], "inf"),
        (&["index", "--pose", "0,0,NaN"], "NaN"),
        (
            &["index", "--pose", "0,0,0.5", "--limits", "0.25,0.25"],
            "got 2",
        ),
        (
            &[
                "index",
                "--pose",
                "0,0,0.5",
                "--actuation",
                "prismatic",
                "--limits",
                "0.3:0.1,1,1",
            ],
            "0.3:0.1",
        ),
        (
            &[
                "index",
                "--pose",
                "0,0,0.5",
                "--actuation",
                "prismatic",
                "--limits",
                "1,,1",
            ],
            "''",
        ),
        (&["index", "--pose", "0,0,0.95"], "leg 1"),
        (
            &["index", "--pose", "0,0,0.5", "--polytope", "union"],
            "union",
        ),
        (&["gmi", "--grid", "4,0,4"], "at least 1"),
        (&["gmi", "--grid", "4,4"], "4,4"),
        (&["gmi", "--workspace", "0.1,-0.1,0,0,0.4,0.6"], "0.1"),
        (&["index"], "--pose"),
        (&["frobnicate"], "frobnicate"),
    ];
    assert_one_line_errors(cases);
}

#[test]
fn help_lists_the_subcommands() {
    // With no arguments the binary opens the app; `--help` prints the usage.
    let out = run(&["--help"]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("index"));
}

#[test]
fn pu3rpr_index_has_axial_and_angular_parts() {
    let v = json(&[
        "index",
        "--robot",
        "pu3rpr",
        "--pose",
        "0.5,0.1,-0.05",
        "--json",
    ]);
    assert!(v["volume"].as_f64().unwrap() > 0.0);
    assert!(v["axial"]["volume"].as_f64().unwrap() > 0.0);
    assert!(v["angular"]["volume"].as_f64().unwrap() > 0.0);
    assert_eq!(v["units"]["volume"], "m·rad^2/s^3");
    let out = run(&["index", "--robot", "pu3rpr", "--pose", "0.95,0,0"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("cylinder"));
}

#[test]
fn plan_json_matches_the_library_for_a_fixed_seed() {
    let v = json(&[
        "plan",
        "--robot",
        "pu3rpr",
        "--formulation",
        "R",
        "--method",
        "ga",
        "--n",
        "1",
        "--stages",
        "8",
        "--levels",
        "9",
        "--seed",
        "5",
        "--json",
    ]);
    for k in [
        "cost",
        "kinetic_energy",
        "manipulability_term",
        "evaluations",
        "wall_ms",
        "path",
        "tracking_error",
    ] {
        assert!(!v[k].is_null(), "missing {k}");
    }
    assert_eq!(v["path"].as_array().unwrap().len(), 9);
    use manipulab::planning::{GaParams, Meshgrid, Method, Planner, Problem, Scenario};
    let mut m = Meshgrid::beta(Scenario {
        n: 1.0,
        stages: 8,
        ..Scenario::default()
    });
    m.levels = 9;
    let p = std::sync::Arc::new(Problem::Meshgrid(m.grid().unwrap()));
    let plan = Planner::new(
        p,
        Method::Ga,
        &GaParams {
            seed: 5,
            ..GaParams::default()
        },
    )
    .unwrap()
    .run(&std::sync::atomic::AtomicBool::new(false), |_| {})
    .unwrap();
    assert_eq!(v["cost"].as_f64().unwrap(), plan.cost);
    let dp = json(&[
        "plan",
        "--formulation",
        "R",
        "--method",
        "dp",
        "--n",
        "1",
        "--stages",
        "8",
        "--levels",
        "9",
        "--json",
    ]);
    assert!(dp["cost"].as_f64().unwrap() <= plan.cost);
    let p = json(&[
        "plan",
        "--formulation",
        "P",
        "--method",
        "brute",
        "--levels",
        "11",
        "--stages",
        "10",
        "--json",
    ]);
    assert_eq!(p["kd"].as_array().unwrap().len(), 1);
}

#[test]
fn plan_bad_input() {
    let cases: &[(&[&str], &str)] = &[
        (&["plan", "--formulation", "X"], "'X'"),
        (&["plan", "--stages", "0"], "stages"),
        (&["plan", "--levels", "1"], "levels"),
        (&["plan", "--n", "-2"], "-2"),
        (&["plan", "--seed", "x1"], "x1"),
        (&["plan", "--formulation", "P", "--method", "dp"], "DP"),
        (&["plan", "--method", "brute"], "brute force"),
        (&["plan", "--method", "annealing"], "annealing"),
        (&["plan", "--robot", "rpc3"], "rpc3"),
        (
            &[
                "gmi",
                "--robot",
                "pu3rpr",
                "--workspace",
                "2,3,0,0,0,0",
                "--grid",
                "2,1,1",
            ],
            "reachable",
        ),
    ];
    assert_one_line_errors(cases);
}

#[test]
fn absurd_limits_and_grids_are_one_line_errors_not_hangs() {
    // Speed limits the model cannot carry (a hang in the SVD and NaN output
    // before); a grid whose sample count overflows or would take hours.
    let prismatic = |limits: &'static str| -> Vec<&'static str> {
        let pose = ["index", "--actuation", "prismatic", "--pose", "0,0,0.5"];
        pose.into_iter().chain(["--limits", limits]).collect()
    };
    let absurd: Vec<Vec<&str>> = ["1e308,1,1", "-1e308:1e308,1,1", "1e150,1,1", "1e-300,1,1"]
        .into_iter()
        .map(prismatic)
        .collect();
    let cases: Vec<(&[&str], &str)> = absurd
        .iter()
        .map(|a| (a.as_slice(), "supported range"))
        .collect();
    assert_one_line_errors(&cases);
    let cases: &[(&[&str], &str)] = &[
        (
            &[
                "index",
                "--robot",
                "pu3rpr",
                "--pose",
                "0.5,0,0",
                "--limits",
                "1e308,0.5,0.5,0.25",
            ],
            "supported range",
        ),
        (&["gmi", "--grid", "4294967296,4294967296,2"], "at most 1e7"),
        (&["gmi", "--grid", "1000,1000,1000"], "at most 1e7"),
        // A pose far beyond reach: a clear range, not "leg length inf m".
        (&["index", "--pose", "1e300,0,0.5"], "supported range"),
        (
            &["index", "--robot", "pu3rpr", "--pose", "0.5,1e300,0"],
            "supported range",
        ),
        // A negative count names its flag (it read as an unknown argument).
        (&["plan", "--seed", "-1"], "--seed"),
        (&["plan", "--stages", "-3"], "--stages"),
        (&["plan", "--levels", "-41"], "--levels"),
        (&["plan", "--population", "-5"], "--population"),
    ];
    assert_one_line_errors(cases);
}

/// Issue #15: an atlas cell equals `gmi --geometry` on that design, the
/// best cell is reported, CSV has one row per design, and bad atlases
/// are one-line errors.
#[test]
fn atlas_cells_equal_gmi_on_their_design() {
    let a = json(&[
        "atlas",
        "--vary",
        "r_b=0.15:0.25:3",
        "--vary",
        "r_a=0.45:0.55:2",
        "--grid",
        "5,5,5",
        "--json",
    ]);
    let cells = a["cells"].as_array().unwrap();
    assert_eq!(cells.len(), 6);
    for (i, cell) in cells.iter().enumerate() {
        let v = cell["values"].as_array().unwrap();
        let geometry = format!("r_b={},r_a={}", v[0], v[1]);
        let g = json(&["gmi", "--grid", "5,5,5", "--geometry", &geometry, "--json"]);
        assert_eq!(cell["gmi"], g["gmi"], "cell {i}: {geometry}");
        assert_eq!(g["geometry"]["r_b"], v[0]);
    }
    let best = a["best"].as_u64().unwrap() as usize;
    let gmis: Vec<f64> = cells.iter().map(|c| c["gmi"].as_f64().unwrap()).collect();
    assert!(gmis.iter().all(|&g| g <= gmis[best]));
    let csv = run(&[
        "atlas",
        "--vary",
        "r_b=0.15:0.25:3",
        "--vary",
        "r_a=0.45:0.55:2",
        "--grid",
        "5,5,5",
        "--csv",
    ]);
    let text = String::from_utf8(csv.stdout).unwrap();
    assert_eq!(text.lines().count(), 7, "{text}");
    assert!(text.starts_with("r_b,r_a,gmi,worst_dexterity,reachable,interfering,error"));
    assert_one_line_errors(&[
        (&["atlas", "--vary", "r_b=0.1:0.3:3"], "twice"),
        (
            &[
                "atlas",
                "--vary",
                "r_b=0.1:0.3:1000",
                "--vary",
                "r_a=0.4:0.6:1000",
            ],
            "pose evaluations",
        ),
        (
            &["atlas", "--vary", "r_z=0:1:2", "--vary", "r_a=0.4:0.6:2"],
            "unknown parameter",
        ),
        (
            &[
                "atlas",
                "--vary",
                "r_b=0.1:0.3:2",
                "--vary",
                "r_b=0.1:0.3:2",
            ],
            "twice",
        ),
        (
            &["index", "--pose", "0,0,0.5", "--geometry", "leg_min=0.9"],
            "leg_min < leg_max",
        ),
        (
            &["index", "--pose", "0,0,0.5", "--geometry", "r_a=1e300"],
            "length ≤ 1e3",
        ),
        (&["gmi", "--geometry", "r_x=1"], "unknown parameter 'r_x'"),
    ]);
}

/// Issue #15: `index` reports the smallest clearance and any interference;
/// `gmi` counts interfering samples apart; bad body sizes are one line.
#[test]
fn clearance_and_interference_reach_the_json() {
    let free = json(&["index", "--pose", "0,0,0.5", "--json"]);
    let c = free["min_clearance"].as_f64().unwrap();
    assert!(c > 0.005 && c < 0.1, "{c}");
    assert!(free["interference"].is_null());
    assert_eq!(free["bodies"]["margin"], 0.005);
    // A margin above the smallest clearance makes the same pose interfere,
    // naming the pair.
    let margin = format!("margin={}", c + 0.001);
    let hit = json(&["index", "--pose", "0,0,0.5", "--bodies", &margin, "--json"]);
    assert_eq!(hit["interference"], free["clearance_pair"]);
    assert_eq!(hit["min_clearance"], free["min_clearance"]);
    let pu = json(&["index", "--robot", "pu3rpr", "--pose", "0.5,0,0", "--json"]);
    assert!(pu["min_clearance"].as_f64().unwrap() > 0.005);
    // Each report lists the mechanism's own sizes (issue #36), set or at
    // their defaults, in its order.
    let keys =
        |v: &serde_json::Value| -> Vec<String> { v.as_object().unwrap().keys().cloned().collect() };
    assert_eq!(
        keys(&free["bodies"]),
        [
            "leg_radius",
            "base_thickness",
            "platform_thickness",
            "joint_length",
            "margin"
        ]
    );
    let pu_sizes = [
        "cable_radius",
        "barrel_radius",
        "barrel_length",
        "rod_radius",
        "base_thickness",
        "platform_thickness",
        "joint_length",
        "margin",
    ];
    assert_eq!(keys(&pu["bodies"]), pu_sizes);
    let plan = json(&[
        "plan",
        "--stages",
        "4",
        "--bodies",
        "margin=0.004",
        "--json",
    ]);
    assert_eq!(keys(&plan["bodies"]), pu_sizes);
    assert_eq!(plan["bodies"]["margin"], 0.004);
    assert_eq!(plan["bodies"]["rod_radius"], 0.012);
    assert_eq!(plan["spec"]["bodies"], serde_json::json!({"margin": 0.004}));
    // Short joints at the base: low poses bring the legs onto the base plate.
    let g = json(&[
        "gmi",
        "--grid",
        "3,3,8",
        "--workspace",
        "-0.05,0.05,-0.05,0.05,0.27,0.6",
        "--bodies",
        "joint_length=0.03",
        "--json",
    ]);
    let n = |k: &str| g[k].as_u64().unwrap();
    assert!(n("excluded_interference") > 0, "{g}");
    assert!(n("samples") > 0);
    assert_eq!(
        n("samples") + n("excluded") + n("excluded_interference") + n("singular"),
        72
    );
    assert_one_line_errors(&[
        (
            &["index", "--pose", "0,0,0.5", "--bodies", "width=1"],
            "leg_radius",
        ),
        (
            &["index", "--pose", "0,0,0.5", "--bodies", "margin=-1"],
            "margin",
        ),
        (&["gmi", "--bodies", "margin=1e308"], "margin"),
    ]);
}

/// Issue #15: the PU-3RPR's atlas over poses (z, α, β): a cell equals
/// `gmi --robot pu3rpr --geometry` on its design; flags of the other robot
/// are errors.
#[test]
fn pu3rpr_atlas_cells_equal_its_gmi() {
    let a = json(&[
        "atlas",
        "--robot",
        "pu3rpr",
        "--vary",
        "platform_radius=0.15:0.25:2",
        "--vary",
        "base_radius=0.45:0.55:2",
        "--grid",
        "4,4,4",
        "--json",
    ]);
    assert_eq!(a["robot"], "pu3rpr");
    let cells = a["cells"].as_array().unwrap();
    assert_eq!(cells.len(), 4);
    for cell in cells {
        let v = cell["values"].as_array().unwrap();
        let geometry = format!("platform_radius={},base_radius={}", v[0], v[1]);
        let g = json(&[
            "gmi",
            "--robot",
            "pu3rpr",
            "--grid",
            "4,4,4",
            "--geometry",
            &geometry,
            "--json",
        ]);
        assert_eq!(cell["gmi"], g["gmi"], "{geometry}");
        assert!(g["gmi"].as_f64().unwrap() > 0.0);
    }
    assert_one_line_errors(&[
        (
            &["gmi", "--robot", "pu3rpr", "--actuation", "mixed"],
            "--actuation",
        ),
        (&["gmi", "--index", "axial"], "--index"),
        (
            &[
                "atlas",
                "--robot",
                "pu3rpr",
                "--vary",
                "r_b=0.1:0.2:2",
                "--vary",
                "r_a=0.4:0.5:2",
            ],
            "platform_radius",
        ),
    ]);
}

/// Issue #16, item 6: without a display the app says so in one line and
/// points to the command line and the browser build (not winit's error
/// with a source path).
#[test]
fn no_display_is_one_line_with_what_to_use_instead() {
    if !cfg!(target_os = "linux") {
        return;
    }
    let out = Command::new(env!("CARGO_BIN_EXE_manipulab"))
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("WAYLAND_SOCKET")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("no display") && err.contains("manipulab --help"),
        "{err}"
    );
    assert!(!err.contains(".rs:"), "{err}");
}

/// `manipulab app --tour FILE`: a file that is not a tour is one line
/// that names the file and the step, exit 2, before any window opens; a
/// good one passes the check (and then finds no display here); a step
/// number needs a tour and starts from 1.
#[test]
fn a_bad_tour_file_is_one_line_before_any_window() {
    if !cfg!(target_os = "linux") {
        return;
    }
    let dir = std::env::temp_dir().join(format!("manipulab-cli-tour-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.json");
    std::fs::write(
        &bad,
        r#"{"steps": [{"title": "a", "text": "b", "state": {"settings": {"rpc3_pse": [0, 0, 1]}}}]}"#,
    )
    .unwrap();
    let good = dir.join("good.json");
    std::fs::write(&good, r#"{"steps": [{"title": "a", "text": "b"}]}"#).unwrap();
    let run = run_without_display;
    let bad_s = bad.to_str().unwrap();
    let out = run(&["app", "--tour", bad_s]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("bad.json")
            && err.contains("step 1: the state has no field settings.rpc3_pse"),
        "{err}"
    );
    let missing = dir.join("none.json");
    let out = run(&["app", "--tour", missing.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8(out.stderr).unwrap().contains("none.json"));
    // A good tour, and the built-in one, get as far as the display check.
    for args in [
        vec!["app", "--tour", good.to_str().unwrap()],
        vec!["app", "--tour"],
        vec!["app", "--tour", "--tour-step", "4"],
    ] {
        let out = run(&args);
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        assert!(
            String::from_utf8(out.stderr)
                .unwrap()
                .contains("no display")
        );
    }
    for args in [
        vec!["app", "--tour-step", "2"],
        vec!["app", "--tour", "--tour-step", "0"],
        vec!["app", "--tour", "--tour-step", "201"],
    ] {
        let out = run(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert_eq!(String::from_utf8(out.stderr).unwrap().lines().count(), 1);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Issue #22, items 1, 3, 5 and 6: the overlaps the issue found, a
/// negative zero, inputs that would do nothing, and speeds set twice.
#[test]
fn overlaps_negative_zeros_and_inputs_that_would_do_nothing() {
    // The deepest of several overlaps is the one reported.
    let v = json(&[
        "index",
        "--json",
        "--pose",
        "0.03,-0.02,0.45",
        "--geometry",
        "r_b=0",
    ]);
    assert_eq!(
        v["clearance_pair"],
        serde_json::json!(["leg 2", "leg 3"]),
        "{v}"
    );
    assert!(v["min_clearance"].as_f64().unwrap() < -0.0154, "{v}");
    let v = json(&[
        "index",
        "--json",
        "--pose",
        "0,0,0.5",
        "--bodies",
        "base_thickness=1e3,platform_thickness=1e3",
    ]);
    assert_eq!(
        v["clearance_pair"],
        serde_json::json!(["platform", "base"]),
        "{v}"
    );
    assert!(
        (v["min_clearance"].as_f64().unwrap() + 0.7).abs() < 1e-12,
        "{v}"
    );
    // Exact to 1e-9 m (GJK had 0.0362522527).
    let v = json(&[
        "index",
        "--json",
        "--robot",
        "pu3rpr",
        "--pose",
        "0.7175008532424585,-0.13120111124341882,0.6052180888241643",
    ]);
    assert!(
        (v["min_clearance"].as_f64().unwrap() - 0.036_247_651_4).abs() < 1e-9,
        "{v}"
    );
    // A negative zero is zero: a result, as for 0 (it panicked in parry).
    for args in [
        &[
            "index",
            "--pose",
            "0,0,0.5",
            "--bodies",
            "base_thickness=-0",
            "--json",
        ][..],
        &[
            "index",
            "--pose",
            "0,0,0.5",
            "--bodies",
            "base_thickness=-0e-300",
            "--json",
        ],
        &[
            "index",
            "--pose",
            "0,0,0.5",
            "--bodies",
            "platform_thickness=-0.0",
            "--json",
        ],
        &[
            "index",
            "--pose",
            "0,0,0.5",
            "--geometry",
            "r_b=-0",
            "--bodies",
            "leg_radius=0,joint_length=0",
            "--json",
        ],
        &[
            "index",
            "--robot",
            "pu3rpr",
            "--pose",
            "0.5,0,0",
            "--bodies",
            "barrel_radius=-0",
            "--json",
        ],
    ] {
        let out = run(args);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = String::from_utf8(out.stdout).unwrap();
        assert!(
            !text.contains("-0.0,") && !text.contains("-0,"),
            "{args:?}: {text}"
        );
    }
    assert_one_line_errors(&[
        // Sizes of the other robot's bodies do nothing.
        (
            &["index", "--pose", "0,0,0.5", "--bodies", "cable_radius=0.5"],
            "cable_radius is not a body of the 3-RPC",
        ),
        (
            &["gmi", "--robot", "pu3rpr", "--bodies", "leg_radius=0.1"],
            "leg_radius is not a body of the PU-3RPR",
        ),
        (
            &["plan", "--bodies", "leg_radius=0.1"],
            "leg_radius is not a body of the PU-3RPR",
        ),
        // A varied parameter overrides --geometry's.
        (
            &[
                "atlas",
                "--vary",
                "r_b=0.1:0.2:2",
                "--vary",
                "r_a=0.4:0.5:2",
                "--geometry",
                "r_b=0.3",
            ],
            "--geometry r_b and --vary r_b",
        ),
        // A speed in the geometry and --limits set the same limits.
        (
            &[
                "atlas",
                "--robot",
                "pu3rpr",
                "--vary",
                "cable_speed=0.2:1:3",
                "--vary",
                "base_radius=0.4:0.6:2",
                "--grid",
                "3,3,3",
                "--limits",
                "0.5,0.5,0.5,0.25",
            ],
            "--vary cable_speed and --limits",
        ),
        (
            &[
                "gmi",
                "--robot",
                "pu3rpr",
                "--geometry",
                "cable_speed=1.0,base_radius=0.6",
                "--limits",
                "0.5,0.5,0.5,0.25",
            ],
            "--geometry cable_speed and --limits",
        ),
        (
            &[
                "index",
                "--robot",
                "pu3rpr",
                "--pose",
                "0.5,0,0",
                "--geometry",
                "cylinder_speed=1",
                "--limits",
                "1,1,1,1",
            ],
            "--geometry cylinder_speed and --limits",
        ),
    ]);
    // Without --limits, the atlas cell and gmi agree on a varied speed.
    let atlas = json(&[
        "atlas",
        "--robot",
        "pu3rpr",
        "--vary",
        "cable_speed=0.2:1:3",
        "--vary",
        "base_radius=0.4:0.6:2",
        "--grid",
        "3,3,3",
        "--json",
    ]);
    let cell = atlas["cells"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["values"] == serde_json::json!([1.0, 0.6]))
        .unwrap()
        .clone();
    let g = json(&[
        "gmi",
        "--robot",
        "pu3rpr",
        "--geometry",
        "cable_speed=1.0,base_radius=0.6",
        "--grid",
        "3,3,3",
        "--json",
    ]);
    assert_eq!(cell["gmi"], g["gmi"]);
}

/// Issue #22, items 4 and 5: files are read through a bounded reader (a
/// device reports no size and never ends), and a settings file with a key
/// the state has not is an error, not ignored.
#[test]
fn device_files_and_foreign_settings_are_one_line() {
    if !cfg!(target_os = "linux") {
        return;
    }
    let dir = std::env::temp_dir().join(format!("manipulab-cli-files-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let tour = dir.join("tour.json");
    std::fs::write(&tour, r#"{"steps": [{"title": "a", "text": "b"}]}"#).unwrap();
    let typo = dir.join("typo.json");
    std::fs::write(&typo, r#"{"robot": "Rpc3", "rpc3_pse": [0, 0, 0.5]}"#).unwrap();
    let good = dir.join("good.json");
    std::fs::write(
        &good,
        r#"{"settings": {"robot": "Pu3rpr"}, "mode": "Explore"}"#,
    )
    .unwrap();
    let run = run_without_display;
    let (tour_s, typo_s) = (tour.to_str().unwrap(), typo.to_str().unwrap());
    for (args, says) in [
        (
            &["app", "--tour", "/dev/zero"][..],
            "longer than 1000000 bytes",
        ),
        (
            &["app", "--tour", "/dev/urandom"],
            "longer than 1000000 bytes",
        ),
        (
            &["app", "--settings", "/dev/zero"],
            "longer than 1000000 bytes",
        ),
        (
            &["app", "--settings", "/dev/urandom"],
            "longer than 1000000 bytes",
        ),
        (&["app", "--settings", tour_s], "no such field: steps"),
        (&["app", "--settings", typo_s], "no such field: rpc3_pse"),
    ] {
        let out = run(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8(out.stderr).unwrap();
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
    }
    // A good settings file gets as far as the display check.
    let out = run(&["app", "--settings", good.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        String::from_utf8(out.stderr)
            .unwrap()
            .contains("no display")
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Issue #23: `gmi --robot pu3rpr --polytope consistent` averaged the sum
/// polytope's volume and said nothing; through the one per-pose path it
/// averages the consistent polytope's, which lies inside the sum's at every
/// pose, and names it; so do a part's.
#[test]
fn the_pu3rpr_gmi_takes_the_polytope_it_is_given() {
    let base = ["gmi", "--robot", "pu3rpr", "--grid", "5,5,5", "--json"];
    let sum = json(&base);
    let consistent = json(&[&base[..], &["--polytope", "consistent"]].concat());
    assert_eq!(consistent["polytope"], "consistent");
    assert!(sum.get("polytope").is_none(), "{sum}");
    let (s, c) = (
        sum["gmi"].as_f64().unwrap(),
        consistent["gmi"].as_f64().unwrap(),
    );
    assert!(c > 0.0 && c < s, "consistent {c}, sum {s}");
    assert_eq!(consistent["samples"], sum["samples"]);
    // A part of the consistent polytope is its own projection (issue #34,
    // item 11), which lies inside the sum polytope's projection.
    for part in ["axial", "angular"] {
        let sum = json(&[&base[..], &["--index", part]].concat());
        let cons = json(&[&base[..], &["--polytope", "consistent", "--index", part]].concat());
        let (s, c) = (sum["gmi"].as_f64().unwrap(), cons["gmi"].as_f64().unwrap());
        assert!(
            c > 0.0 && c <= s * (1.0 + 1e-12),
            "{part}: consistent {c}, sum {s}"
        );
        assert_eq!(cons["polytope"], "consistent");
    }
}

/// A mechanism file through `index`, `gmi` and `atlas`: the paper's 3-RPC
/// written in the format gives the built-in's numbers, and its atlas
/// varies the file's own parameters.
#[test]
fn a_mechanism_file_runs_through_index_gmi_and_the_atlas() {
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/mechanisms/rpc3.toml");
    let pose = ["--pose", "0.02,-0.03,0.5", "--json"];
    let a = json(&[&["index", "--mechanism", file][..], &pose].concat());
    let b = json(&[&["index", "--robot", "rpc3"][..], &pose].concat());
    assert_eq!(a["robot"], "rpc3-file");
    for k in [
        "volume",
        "mu_min",
        "mu_max",
        "dexterity",
        "yoshikawa",
        "inv_condition",
    ] {
        let (x, y) = (a[k].as_f64().unwrap(), b[k].as_f64().unwrap());
        assert!((x - y).abs() <= 1e-12 * y.abs(), "{k}: {x} vs {y}");
    }
    let g = json(&["gmi", "--mechanism", file, "--grid", "5,5,5", "--json"]);
    let h = json(&["gmi", "--robot", "rpc3", "--grid", "5,5,5", "--json"]);
    let (x, y) = (g["gmi"].as_f64().unwrap(), h["gmi"].as_f64().unwrap());
    assert!((x - y).abs() <= 1e-9 * y, "{x} vs {y}");
    let at = json(&[
        "atlas",
        "--mechanism",
        file,
        "--vary",
        "r_b=0.1:0.3:3",
        "--vary",
        "leg_max=0.7:0.9:2",
        "--grid",
        "3,3,3",
        "--json",
    ]);
    assert_eq!(at["cells"].as_array().map(Vec::len), Some(6), "{at:#}");
    // A file from the literature, with mixed units: its parts.
    let rpr = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/mechanisms/3rpr.toml");
    let v = json(&[
        "index",
        "--mechanism",
        rpr,
        "--pose",
        "0.05,0,0.2",
        "--json",
    ]);
    assert!(v["axial"]["volume"].as_f64().unwrap() > 0.0, "{v:#}");
    assert_eq!(v["units"]["volume"], "m^2·rad/s^3");
}

/// A file whose task rows mix units measures a part with `--index`, as
/// the PU-3RPR does: a one-sample GMI is that part's measure at the pose,
/// and the atlas takes it too.
#[test]
fn a_mechanism_files_part_is_measured_with_index() {
    let rpr = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/mechanisms/3rpr.toml");
    let at = json(&[
        "index",
        "--mechanism",
        rpr,
        "--pose",
        "0.05,0,0.2",
        "--json",
    ]);
    for (part, want) in [
        ("axial", &at["axial"]["volume"]),
        ("angular", &at["angular"]["volume"]),
        ("volume", &at["volume"]),
    ] {
        let g = json(&[
            "gmi",
            "--mechanism",
            rpr,
            "--index",
            part,
            "--workspace=0.05,0.05,0,0,0.2,0.2",
            "--grid",
            "1,1,1",
            "--json",
        ]);
        let (x, y) = (g["gmi"].as_f64().unwrap(), want.as_f64().unwrap());
        assert!((x - y).abs() <= 1e-12 * y, "{part}: {x} vs {y}");
    }
    let a = json(&[
        "atlas",
        "--mechanism",
        rpr,
        "--index",
        "axial",
        "--vary",
        "r_b=0.1:0.2:2",
        "--vary",
        "rho_max=0.7:0.8:2",
        "--grid",
        "2,2,2",
        "--json",
    ]);
    assert_eq!(a["cells"].as_array().map(Vec::len), Some(4), "{a:#}");
    let plain = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/mechanisms/rpc3.toml");
    assert_one_line_errors(&[(
        &["gmi", "--mechanism", plain, "--index", "axial"],
        "--part (--index) applies to mechanisms whose task rows mix units",
    )]);
}

#[test]
fn bad_mechanism_files_are_one_line() {
    let dir = std::env::temp_dir().join(format!("manipulab-cli-mech-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = include_str!("../assets/mechanisms/rpc3.toml");
    let write = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p.display().to_string()
    };
    let syntax = write(
        "syntax.toml",
        &good.replacen("range = [-0.15, 0.15]", "range = [-0.15, 0.15", 1),
    );
    let unknown = write("unknown.toml", &good.replace("norm(leg1)", "norm(leg9)"));
    let cycle = write(
        "cycle.toml",
        &good.replace("p = \"[x, y, z]\"", "p = \"end1\""),
    );
    let big = write("big.toml", &"#".repeat(2 << 20));
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/mechanisms/rpc3.toml");
    assert_one_line_errors(&[
        (
            &["index", "--mechanism", &syntax, "--pose", "0,0,0.5"],
            "syntax.toml:17:1: missing comma",
        ),
        (
            &["index", "--mechanism", &unknown, "--pose", "0,0,0.5"],
            "unknown name 'leg9'",
        ),
        (&["gmi", "--mechanism", &cycle], "cycle"),
        (&["gmi", "--mechanism", &big], "longer than 1048576 bytes"),
        (
            &["gmi", "--mechanism", "/dev/zero"],
            "longer than 1048576 bytes",
        ),
        (
            &["gmi", "--mechanism", "/no/such/file.toml"],
            "/no/such/file.toml",
        ),
        (
            &["gmi", "--mechanism", file, "--robot", "pu3rpr"],
            "--robot",
        ),
        (
            &["gmi", "--mechanism", file, "--actuation", "prismatic"],
            "--actuation",
        ),
        (
            &["gmi", "--mechanism", file, "--geometry", "r_c=1"],
            "unknown parameter 'r_c'",
        ),
        (
            &["gmi", "--mechanism", file, "--geometry", "r_a=1e308"],
            "outside its bounds",
        ),
        (
            &["index", "--mechanism", file, "--pose", "0,0,5"],
            "out of reach",
        ),
    ]);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Issue #36, item 3: the units are the mechanism's. A wrist of three
/// angles prints rad/s and (rad/s)^3 (it printed m/s and (m/s)^3), a file
/// of mixed units without parts prints its volume's unit and no speed
/// unit, and an atlas names each varied parameter's unit (it said m for a
/// speed).
#[test]
fn units_come_from_the_mechanism() {
    let dir = std::env::temp_dir().join(format!("manipulab-cli-units-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let wrist = dir.join("wrist.toml");
    let mut text = String::from("name = \"Wrist\"\nid = \"wrist\"\nsource = \"a test\"\n");
    for t in ["a", "b", "c"] {
        text.push_str(&format!(
            "\n[[task]]\nname = \"{t}\"\nunit = \"rad\"\nkind = \"angular\"\nrange = [-1, 1]\n"
        ));
    }
    text.push_str(
        "\n[[group]]\nname = \"motors\"\nkind = \"revolute\"\nactuator = [\n  { name = \"m1\", coordinate = \"a\", speed = 1 },\n  { name = \"m2\", coordinate = \"b\", speed = 1 },\n  { name = \"m3\", coordinate = \"c\", speed = 1 },\n]\n",
    );
    std::fs::write(&wrist, &text).unwrap();
    let w = wrist.to_str().unwrap();
    let out = run(&["index", "--mechanism", w, "--pose", "0.1,0.2,0.3"]);
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(table.contains("8.000000  (rad/s)^3"), "{table}");
    assert!(table.contains("1.000000  rad/s    distance"), "{table}");
    assert!(!table.contains("m/s"), "{table}");
    let j = json(&["index", "--mechanism", w, "--pose", "0.1,0.2,0.3", "--json"]);
    assert_eq!(j["units"]["mu"], "rad/s");
    assert_eq!(j["units"]["volume"], "(rad/s)^3");
    // pu3rpr.toml has no parts: its volume's unit, and μ's none.
    let out = run(&[
        "index",
        "--mechanism",
        "assets/mechanisms/pu3rpr.toml",
        "--pose",
        "0.5,0,0",
    ]);
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(table.contains("16.624105  m·rad^2/s^3"), "{table}");
    assert!(table.contains("mixed    distance"), "{table}");
    let a = json(&[
        "atlas",
        "--robot",
        "pu3rpr",
        "--vary",
        "base_radius=0.4:0.5:2",
        "--vary",
        "cable_speed=0.4:0.6:2",
        "--grid",
        "3,3,3",
        "--json",
    ]);
    assert_eq!(a["units"]["values"], serde_json::json!(["m", "m/s"]));
}

/// Issue #36, item 3: a variant by `--variant NAME=VALUE`, checked against
/// the mechanism at hand: the same as `--actuation` on the 3-RPC, and one
/// line naming the mechanism and its variants otherwise.
#[test]
fn a_variant_is_named_by_the_mechanism() {
    let by_flag = run(&[
        "index",
        "--actuation",
        "prismatic",
        "--pose",
        "0,0,0.5",
        "--json",
    ]);
    let by_variant = run(&[
        "index",
        "--variant",
        "actuation=prismatic",
        "--pose",
        "0,0,0.5",
        "--json",
    ]);
    assert!(by_flag.status.success() && by_variant.status.success());
    assert_eq!(by_flag.stdout, by_variant.stdout);
    for (args, want) in [
        (
            vec!["index", "--variant", "actuation=foo", "--pose", "0,0,0.5"],
            "--variant actuation=foo: the 3-RPC's actuation is one of prismatic, revolute, mixed",
        ),
        (
            vec![
                "index",
                "--robot",
                "pu3rpr",
                "--variant",
                "actuation=mixed",
                "--pose",
                "0.5,0,0",
            ],
            "--variant actuation: PU-3RPR has no variants",
        ),
        (
            vec!["gmi", "--grid", "2,2,2", "--variant", "speed"],
            "--variant speed: give NAME=VALUE",
        ),
        (
            vec!["index", "--variant", "legs=4", "--pose", "0,0,0.5"],
            "--variant legs: 3-RPC has the variants actuation",
        ),
        (
            vec![
                "index",
                "--actuation",
                "revolute",
                "--variant",
                "actuation=mixed",
                "--pose",
                "0,0,0.5",
            ],
            "--actuation and --variant actuation=… are one choice",
        ),
    ] {
        let out = run(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?}");
        assert!(err.contains(want), "{args:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
    }
}
