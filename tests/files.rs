//! Mechanism files you can trust (issue #34): each of the campaign's
//! reproducers gives one line or a correct number, through the binary as a
//! user runs it.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::Duration;

const BIN: &str = env!("CARGO_BIN_EXE_manipulab");
const ASSETS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/mechanisms");

fn asset(name: &str) -> String {
    format!("{ASSETS}/{name}")
}

/// Run the binary; fail the test (not hang it) after a minute.
fn run_with(args: &[&str], stdin: Option<&[u8]>) -> Output {
    let mut child = Command::new(BIN)
        .args(args)
        .stdin(if stdin.is_some() {
            Stdio::piped()
        } else {
            Stdio::null()
        })
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    if let Some(bytes) = stdin {
        child.stdin.take().unwrap().write_all(bytes).unwrap();
    }
    // Its output read while it runs (a report beyond the pipe's buffer
    // would otherwise block it), within a minute.
    let pid = child.id();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::Builder::new()
        .name("child output".into())
        .spawn(move || {
            let _ = tx.send(child.wait_with_output());
        })
        .unwrap();
    match rx.recv_timeout(Duration::from_secs(60)) {
        Ok(out) => out.unwrap(),
        Err(_) => {
            let _ = Command::new("kill").arg("-9").arg(pid.to_string()).status();
            panic!("{args:?} still runs after 60 s");
        }
    }
}

fn run(args: &[&str]) -> Output {
    run_with(args, None)
}

fn stdout(out: &Output) -> String {
    String::from_utf8(out.stdout.clone()).unwrap()
}

fn stderr(out: &Output) -> String {
    String::from_utf8(out.stderr.clone()).unwrap()
}

fn json(args: &[&str]) -> serde_json::Value {
    let out = run(args);
    assert!(out.status.success(), "{args:?}: {}", stderr(&out));
    serde_json::from_slice(&out.stdout).unwrap()
}

/// One error line containing `needle`, nothing on stdout.
fn one_line(args: &[&str], needle: &str) -> String {
    let out = run(args);
    let err = stderr(&out);
    assert!(
        !out.status.success(),
        "{args:?} should fail: {}",
        stdout(&out)
    );
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: '{err}' lacks '{needle}'");
    assert!(out.stdout.is_empty());
    err
}

struct Dir(PathBuf);
impl Dir {
    fn new(tag: &str) -> Self {
        let d = std::env::temp_dir().join(format!("manipulab-files-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        Self(d)
    }
    fn write(&self, name: &str, text: &str) -> String {
        let p = self.0.join(name);
        std::fs::write(&p, text).unwrap();
        p.display().to_string()
    }
}
impl Drop for Dir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn read(name: &str) -> String {
    std::fs::read_to_string(asset(name)).unwrap()
}

/// Item 1: a FIFO and a pipe are read once: the same numbers as the file.
#[cfg(unix)]
#[test]
fn a_fifo_and_a_pipe_are_read_once() {
    let dir = Dir::new("fifo");
    let file = asset("3rpr.toml");
    let args =
        |m: &str| ["index", "--mechanism", m, "--pose", "0.05,0,0.2", "--json"].map(str::to_owned);
    let want = run(&args(&file).each_ref().map(String::as_str));
    assert!(want.status.success(), "{}", stderr(&want));
    let fifo = dir.0.join("f");
    let made = Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(made.success());
    let text = read("3rpr.toml");
    let writer = {
        let (fifo, text) = (fifo.clone(), text.clone());
        std::thread::Builder::new()
            .name("fifo writer".into())
            .spawn(move || {
                // Blocks until the reader opens it, then writes the file
                // once.
                let mut f = std::fs::OpenOptions::new().write(true).open(&fifo).unwrap();
                f.write_all(text.as_bytes()).unwrap();
            })
            .unwrap()
    };
    let got = run(&args(fifo.to_str().unwrap()).each_ref().map(String::as_str));
    writer.join().unwrap();
    assert_eq!(stderr(&got), "");
    assert_eq!(stdout(&got), stdout(&want));
    // The same file on standard input.
    let got = run_with(
        &args("/dev/stdin").each_ref().map(String::as_str),
        Some(text.as_bytes()),
    );
    assert_eq!(stderr(&got), "");
    assert_eq!(stdout(&got), stdout(&want));
}

/// Item 2: a file of 95 000 one-line quantities within the 1 MB bound
/// compiles (it took minutes; the compile was quadratic in the size), and
/// its unused quantities change nothing; a chain of quantities deeper
/// than the bound is one line, not a stack overflow.
#[test]
fn many_quantities_compile_and_change_nothing() {
    let dir = Dir::new("many");
    let base = read("3rpr.toml");
    let extra: String = (0..95_000).map(|i| format!("k{i}=\"x\"\n")).collect();
    let big = base.replacen("[quantities]\n", &format!("[quantities]\n{extra}"), 1);
    assert!(big.len() <= 1 << 20, "{}", big.len());
    let path = dir.write("big.toml", &big);
    let pose = ["--pose", "0.05,0,0.2", "--json"];
    let a = json(&[&["index", "--mechanism", &path][..], &pose].concat());
    let b = json(&[&["index", "--mechanism", &asset("3rpr.toml")][..], &pose].concat());
    assert_eq!(a["volume"], b["volume"]);
    assert_eq!(a["axial"], b["axial"]);
    let chain: String = (0..5000)
        .map(|i| format!("c{i} = \"c{} + 1\"\n", i + 1))
        .chain(std::iter::once("c5000 = \"x\"\n".to_owned()))
        .collect();
    let deep = base.replacen("[quantities]\n", &format!("[quantities]\n{chain}"), 1);
    let path = dir.write("deep.toml", &deep);
    one_line(
        &["index", "--mechanism", &path, "--pose", "0.05,0,0.2"],
        "quantities in a chain",
    );
}

/// A minimal Cartesian mechanism whose three actuators are `a·x`, `b·y`,
/// `c·z`, per group or stacked.
fn cartesian(a: &str, b: &str, c: &str, forward: &str) -> String {
    format!(
        r#"name = "Scaled Cartesian"
id = "scaled"
source = "a test"
forward = "{forward}"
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
[[group]]
name = "sliders"
kind = "prismatic"
actuator = [
  {{ name = "a", coordinate = "{a}*x", speed = 0.25 }},
  {{ name = "b", coordinate = "{b}*y", speed = 0.25 }},
  {{ name = "c", coordinate = "{c}*z", speed = 0.25 }},
]
"#
    )
}

/// Item 3: coordinates of 1e-300·x beside 1e300·y: index and gmi both call
/// the pose singular (it printed m 0, "μmax inf" and a null μmax, gmi
/// 0.125), per group and stacked alike; scales the polytope can carry
/// (task speeds within 1e-60…1e60 a row) give the closed form,
/// (2·0.25)³/(a·b·c).
#[test]
fn an_overflowing_forward_map_is_singular_in_index_and_gmi() {
    let dir = Dir::new("scale");
    for forward in ["per-group", "stacked"] {
        let path = dir.write("s.toml", &cartesian("1e-300", "1e300", "1", forward));
        one_line(
            &["index", "--mechanism", &path, "--pose", "0.1,0.1,0.1"],
            "singular pose",
        );
        let out = run(&["gmi", "--mechanism", &path, "--grid", "3,3,3", "--json"]);
        assert_eq!(out.status.code(), Some(1), "{forward}: {}", stdout(&out));
        assert!(stderr(&out).contains("no pose"), "{}", stderr(&out));
        for (a, b, c) in [
            ("1e-30", "1e30", "1"),
            ("1e-50", "1", "1e50"),
            ("2", "4", "8"),
        ] {
            let path = dir.write("t.toml", &cartesian(a, b, c, forward));
            let v = json(&[
                "index",
                "--mechanism",
                &path,
                "--pose",
                "0.1,0.1,0.1",
                "--json",
            ]);
            let abc: f64 = [a, b, c]
                .iter()
                .map(|s| s.parse::<f64>().unwrap())
                .product();
            let want = 0.125 / abc;
            let got = v["volume"].as_f64().unwrap();
            assert!(
                (got - want).abs() <= 1e-12 * want,
                "{forward} {a} {b} {c}: {got} vs {want}"
            );
            assert!(v["mu_max"].as_f64().unwrap().is_finite());
        }
    }
}

fn with_body(body: &str, pairs: &str) -> String {
    read("3rpr.toml").replace(
        "pairs = [[\"leg *\", \"leg *\"]]",
        &format!("pairs = {pairs}"),
    ) + body
}

/// Items 4 and 5: a body without a finite value at a pose, or with a
/// degenerate shape, is one line with its line in the file; an axis's
/// length does not change the clearance.
#[test]
fn degenerate_bodies_are_errors_at_their_line() {
    let dir = Dir::new("bodies");
    let pose = ["--pose", "0.05,0,0.2"];
    let leg1 = read("3rpr.toml");
    // A capsule end without a value at this pose: out of reach, as gmi
    // counts it.
    let sqrt = dir.write(
        "sqrt.toml",
        &leg1.replacen(
            "capsule = [\"a1\", \"b1\"]",
            "capsule = [\"[sqrt(x - 0.5), 0, 0]\", \"b1\"]",
            1,
        ),
    );
    let e = one_line(
        &[&["index", "--mechanism", &sqrt][..], &pose].concat(),
        "pose out of reach: sqrt of a negative number",
    );
    assert!(e.contains("body 'leg 1' (line"), "{e}");
    // A negative radius, a far end: the file's error at its line.
    let neg = dir.write(
        "neg.toml",
        &leg1.replacen("radius = \"leg_radius\"", "radius = -0.1", 1),
    );
    one_line(
        &[&["index", "--mechanism", &neg][..], &pose].concat(),
        "body 'leg 1' has a negative radius (-0.1)",
    );
    let far = dir.write(
        "far.toml",
        &leg1.replacen(
            "capsule = [\"a1\", \"b1\"]",
            "capsule = [\"[1e300, 0, 0]\", \"b1\"]",
            1,
        ),
    );
    one_line(
        &[&["index", "--mechanism", &far][..], &pose].concat(),
        "an end at 1e300 m",
    );
    // A negative radius that depends on the pose: that pose out of reach.
    let neg_x = dir.write(
        "negx.toml",
        &leg1.replacen("radius = \"leg_radius\"", "radius = \"x - 0.1\"", 1),
    );
    one_line(
        &[&["index", "--mechanism", &neg_x][..], &pose].concat(),
        "pose out of reach: a negative radius (-0.05) in body 'leg 1'",
    );
    // Disc axes: zero is an error; any length of one direction gives the
    // same clearance.
    let disc = |axis: &str| {
        with_body(
            &format!(
                "\n[[body]]\nname = \"plate\"\ncenter = \"[0, 0, 0.1]\"\naxis = \"{axis}\"\nthickness = 0.01\nradius = 0.3\n"
            ),
            "[[\"leg *\", \"leg *\"], [\"leg *\", \"plate\"]]",
        )
    };
    let zero = dir.write("zero.toml", &disc("[0, 0, 0]"));
    one_line(
        &[&["index", "--mechanism", &zero][..], &pose].concat(),
        "a disc axis of length zero",
    );
    let clearance = |axis: &str| {
        let p = dir.write("axis.toml", &disc(axis));
        json(&[&["index", "--mechanism", &p][..], &pose, &["--json"]].concat())["min_clearance"]
            .as_f64()
            .unwrap()
    };
    let one = clearance("[1, 1, 0]");
    for axis in ["[1e-200, 1e-200, 0]", "[1e200, 1e200, 0]", "[3, 3, 0]"] {
        let c = clearance(axis);
        assert!((c - one).abs() <= 1e-12, "{axis}: {c} vs {one}");
    }
    let x = clearance("[1e-200, 0, 0]");
    let x1 = clearance("[1, 0, 0]");
    assert!((x - x1).abs() <= 1e-12, "{x} vs {x1}");
    let z = clearance("[0, 0, 1]");
    assert!(
        (x - z).abs() > 1e-3,
        "[1e-200, 0, 0] was taken as z: {x} vs {z}"
    );
}

/// No byte of `text` is a control character but a line break, nor a
/// bidirectional or separator character.
fn printable(text: &str) -> bool {
    text.chars()
        .all(|c| c == '\n' || !manipulab::error::is_unprintable(c))
}

/// Item 6: names holding control or bidirectional characters are refused
/// when the file is read, and what an error echoes is escaped.
#[test]
fn control_characters_never_reach_the_terminal() {
    let dir = Dir::new("ctl");
    let base = read("3rpr.toml");
    let pose = ["--pose", "0.05,0,0.2"];
    let cases = [
        (
            base.replacen(
                "name = \"Planar 3-RPR, legs and base joints actuated\"",
                "name = \"clear \\u001b[2J the screen\"",
                1,
            ),
            "\\u{1b}",
        ),
        (
            base.replacen("name = \"axial\"", "name = \"ax\\u202eial\"", 1),
            "\\u{202e}",
        ),
        (
            base.replacen("rho1 = \"norm(w1)\"", "rho1 = \"norm(w1)\\u001b\"", 1),
            "unexpected character '\\u{1b}'",
        ),
        (
            base.replacen(
                "rho1 = \"norm(w1)\"",
                "rho1 = \"norm(w1)\u{202e}\u{2028}\"",
                1,
            ),
            "'\\u{202e}'",
        ),
    ];
    for (text, needle) in cases {
        let p = dir.write("c.toml", &text);
        let e = one_line(&[&["index", "--mechanism", &p][..], &pose].concat(), needle);
        assert!(printable(&e), "{e:?}");
    }
    // A comment may hold anything; a JSON report that carries the file's
    // text escapes it (serde_json leaves U+202E raw), and reads back as
    // the same text.
    let text = format!(
        "# {} a comment {} {}\n{}",
        '\u{202e}',
        '\u{85}',
        '\u{2028}',
        read("rpc3.toml")
    );
    let p = dir.write("comment.toml", &text);
    let out = run(&["gmi", "--mechanism", &p, "--grid", "2,2,2", "--json"]);
    let report = stdout(&out);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(printable(&report), "{report:?}");
    let v: serde_json::Value = serde_json::from_str(&report).unwrap();
    assert_eq!(v["text"].as_str().unwrap(), text);
    // A path with an escape in it, and arguments that echo.
    let p = dir.write("a\u{1b}[2Jb.toml", "name = 1");
    let e = one_line(&["index", "--mechanism", &p, "--pose", "0,0,0"], "\\u{1b}");
    assert!(printable(&e), "{e:?}");
    let e = one_line(
        &[
            "gmi",
            "--mechanism",
            &asset("3rpr.toml"),
            "--geometry",
            "r\u{202e}b=1",
        ],
        "\\u{202e}",
    );
    assert!(printable(&e), "{e:?}");
}

/// Item 7: `--vary` takes what the parameter's own bounds take (a speed
/// to 1e9, a file parameter to its bounds), and a job is refused when it
/// would run past a minute for this mechanism, with one line.
#[test]
fn caps_fit_what_the_job_costs() {
    let dir = Dir::new("caps");
    let v = json(&[
        "atlas",
        "--robot",
        "pu3rpr",
        "--vary",
        "cable_speed=999:1001:2",
        "--vary",
        "base_radius=0.3:0.4:2",
        "--grid",
        "2,2,2",
        "--json",
    ]);
    assert!(
        v["cells"]
            .as_array()
            .unwrap()
            .iter()
            .all(|c| c["error"].is_null()),
        "{v}"
    );
    let wide = read("3rpr.toml").replacen("bounds = [0, 1e3]", "bounds = [-1e308, 1e308]", 1);
    let wide = dir.write("wide.toml", &wide);
    let v = json(&[
        "atlas",
        "--mechanism",
        &wide,
        "--vary",
        "r_b=1e300:1e300:1",
        "--vary",
        "rho_max=0.7:0.8:2",
        "--grid",
        "2,2,2",
        "--json",
    ]);
    assert_eq!(v["cells"].as_array().unwrap().len(), 2, "{v}");
    // A range wider than the largest float: finite values.
    let v = json(&[
        "atlas",
        "--mechanism",
        &wide,
        "--vary",
        "r_b=-1e308:1e308:3",
        "--vary",
        "rho_max=0.7:0.8:2",
        "--grid",
        "1,1,1",
        "--json",
    ]);
    assert_eq!(v["vary"][0]["count"], 3, "{v}");
    one_line(
        &[
            "gmi",
            "--mechanism",
            &asset("pu3rpr.toml"),
            "--grid",
            "10000000,1,1",
            "--polytope",
            "consistent",
        ],
        "the GMI would take about",
    );
    // A 1 MB file compiles once per job, not once per design: its
    // 10 000 designs give the small file's cells.
    let extra: String = (0..95_000).map(|i| format!("k{i}=\"x\"\n")).collect();
    let big = read("3rpr.toml").replacen("[quantities]\n", &format!("[quantities]\n{extra}"), 1);
    let big = dir.write("big.toml", &big);
    let atlas = |file: &str| {
        json(&[
            "atlas",
            "--mechanism",
            file,
            "--vary",
            "r_b=0.1:0.2:100",
            "--vary",
            "rho_max=0.7:0.8:100",
            "--grid",
            "1,1,1",
            "--json",
        ])["cells"]
            .clone()
    };
    assert_eq!(atlas(&big), atlas(&asset("3rpr.toml")));
    // Its poses are what a cap weighs now: a grid too fine is refused.
    one_line(
        &[
            "atlas",
            "--mechanism",
            &big,
            "--vary",
            "r_b=0.1:0.2:1000",
            "--vary",
            "rho_max=0.7:0.8:1000",
            "--grid",
            "40,1,1",
        ],
        "the atlas would take about",
    );
}

/// Item 11: under the consistent polytope, `index` prints the consistent
/// polytope's own parts (its projections), which lie inside the sum's.
#[test]
fn the_consistent_polytope_has_its_own_parts() {
    for (file, pose) in [
        ("3rpr.toml", "0.05,0,0.2"),
        ("3rps.toml", "0.5,0.1,-0.1"),
        ("3prs.toml", "0.45,0.1,0.1"),
    ] {
        let args = [
            "index",
            "--mechanism",
            &asset(file),
            "--pose",
            pose,
            "--json",
        ];
        let sum = json(&args);
        let cons = json(&[&args[..], &["--polytope", "consistent"]].concat());
        for part in ["axial", "angular"] {
            let (s, c) = (&sum[part], &cons[part]);
            let (sv, cv) = (s["volume"].as_f64().unwrap(), c["volume"].as_f64().unwrap());
            assert!(cv <= sv * (1.0 + 1e-12), "{file} {part}: {cv} > {sv}");
            assert!(
                c["mu_max"].as_f64().unwrap() <= s["mu_max"].as_f64().unwrap() * (1.0 + 1e-12),
                "{file} {part}"
            );
            assert_ne!(
                s, c,
                "{file} {part}: the sum polytope's numbers under the consistent's name"
            );
        }
    }
}

/// Item 12: the stacked forward map does not depend on the unit of an
/// actuator: the 3-PRS's knee in degrees (its limit with it), or its
/// sliders in millimetres, give the same polytopes.
#[test]
fn the_stacked_map_is_invariant_to_an_actuators_unit() {
    let dir = Dir::new("units");
    let base = read("3prs.toml");
    let knee =
        "{ name = \"θ̇1\", joint = \"knee 1\", coordinate = \"atan2(h1, b1.z - q1)\", speed = 0.5 }";
    assert!(base.contains(knee));
    let degrees = base.replacen(
        knee,
        "{ name = \"θ̇1\", joint = \"knee 1\", coordinate = \"180/pi*atan2(h1, b1.z - q1)\", speed = 28.64788975654116 }",
        1,
    );
    let mut mm = base.clone();
    for k in 1..=3 {
        mm = mm.replacen(
            &format!("coordinate = \"q{k}\", range = [0, \"rail\"], speed = 0.25"),
            &format!("coordinate = \"1000*q{k}\", range = [0, \"1000*rail\"], speed = 250"),
            1,
        );
    }
    assert_ne!(mm, base);
    let files = [
        asset("3prs.toml"),
        dir.write("deg.toml", &degrees),
        dir.write("mm.toml", &mm),
    ];
    for polytope in ["sum", "consistent"] {
        let v: Vec<serde_json::Value> = files
            .iter()
            .map(|f| {
                json(&[
                    "index",
                    "--mechanism",
                    f,
                    "--pose",
                    "0.45,0.1,0.1",
                    "--polytope",
                    polytope,
                    "--json",
                ])
            })
            .collect();
        for w in &v[1..] {
            for (a, b) in [
                (&v[0]["volume"], &w["volume"]),
                (&v[0]["axial"]["volume"], &w["axial"]["volume"]),
                (&v[0]["angular"]["volume"], &w["angular"]["volume"]),
            ] {
                let (a, b) = (a.as_f64().unwrap(), b.as_f64().unwrap());
                assert!((a - b).abs() <= 1e-12 * a.abs(), "{polytope}: {a} vs {b}");
            }
        }
    }
}

/// A part is the mechanism's: any name it declares is measured by
/// `--part` (`--index` its alias), another is refused with the parts it
/// has; a name that is a report's key, two parts of one name and a row
/// kept twice are errors of the file at their line (issue #36, item 3).
#[test]
fn parts_are_named_by_the_mechanism() {
    let dir = Dir::new("parts");
    let base = read("3rpr.toml");
    let plane = dir.write(
        "plane.toml",
        &base.replacen("name = \"axial\"", "name = \"plane\"", 1),
    );
    for flag in ["--part", "--index"] {
        let v = json(&[
            "gmi",
            "--mechanism",
            &plane,
            flag,
            "plane",
            "--grid",
            "3,3,3",
            "--json",
        ]);
        assert_eq!(v["index"], "plane", "{v}");
    }
    let a = json(&[
        "gmi",
        "--mechanism",
        &plane,
        "--part",
        "plane",
        "--grid",
        "3,3,3",
        "--json",
    ]);
    let b = json(&[
        "gmi",
        "--mechanism",
        &asset("3rpr.toml"),
        "--part",
        "axial",
        "--grid",
        "3,3,3",
        "--json",
    ]);
    assert_eq!(a["gmi"], b["gmi"]);
    one_line(
        &[
            "gmi",
            "--mechanism",
            &plane,
            "--part",
            "axial",
            "--grid",
            "3,3,3",
        ],
        "--part axial: not a part of Planar 3-RPR, legs and base joints actuated (its parts: volume, plane, angular)",
    );
    one_line(
        &["gmi", "--mechanism", &asset("rpc3.toml"), "--part", "axial"],
        "3-RPC (file) has none",
    );
    one_line(
        &[
            "gmi",
            "--mechanism",
            &asset("rpc3.toml"),
            "--actuation",
            "prismatic",
        ],
        "3-RPC (file) has one actuation",
    );
    for (from, to, needle) in [
        (
            "name = \"axial\"",
            "name = \"pose\"",
            ":104:8: a part may not be named 'pose'",
        ),
        (
            "name = \"axial\"",
            "name = \"volume\"",
            ":104:8: a part may not be named 'volume'",
        ),
        (
            "name = \"angular\"",
            "name = \"axial\"",
            ":108:8: two parts are named 'axial'",
        ),
        (
            "rows = [\"x\", \"y\"]",
            "rows = [\"x\", \"x\"]",
            ":105:8: part 'axial' keeps row 'x' twice",
        ),
    ] {
        let p = dir.write("bad.toml", &base.replacen(from, to, 1));
        one_line(&["index", "--mechanism", &p, "--pose", "0,0,0"], needle);
    }
}

/// The bundled files, for the properties.
pub fn bundled() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(Path::new(ASSETS))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    v.sort();
    v
}

mod properties {
    //! The fuzz suite's properties of issue #34 that need the binary: a
    //! file through a pipe, and a file grown by quantities it does not use.

    use super::*;
    use proptest::prelude::*;

    fn config() -> ProptestConfig {
        let cases = std::env::var("MANIPULAB_FUZZ_CASES")
            .ok()
            .and_then(|v| v.parse::<u32>().ok())
            .map_or(12, |n| n.clamp(1, 1000));
        ProptestConfig {
            cases,
            failure_persistence: None,
            ..ProptestConfig::default()
        }
    }

    /// A command over a bundled file, from two indices.
    fn command(file: &str, k: usize) -> Vec<String> {
        let pose = if file.contains("rpc3") {
            "0.02,-0.01,0.5"
        } else if file.contains("3rpr") {
            "0.05,0,0.2"
        } else {
            "0.5,0.1,-0.1"
        };
        match k % 3 {
            0 => vec!["index".into(), "--pose".into(), pose.into()],
            1 => vec![
                "index".into(),
                "--pose".into(),
                pose.into(),
                "--json".into(),
            ],
            _ => vec![
                "gmi".into(),
                "--grid".into(),
                "3,3,3".into(),
                "--json".into(),
            ],
        }
    }

    fn without_wall_time(s: &str) -> String {
        s.lines()
            .filter(|l| !l.contains("wall"))
            .collect::<Vec<_>>()
            .join("\n")
    }

    proptest! {
        #![proptest_config(config())]

        /// A bundled file through standard input (a pipe, read once) gives
        /// what the file gives.
        #[test]
        fn a_file_through_a_pipe_is_the_file(f in any::<prop::sample::Index>(), k in 0usize..3) {
            let files = bundled();
            let file = f.get(&files);
            let text = std::fs::read(file).unwrap();
            let cmd = command(&file.display().to_string(), k);
            let with = |m: &str| {
                let mut a: Vec<&str> = vec![cmd[0].as_str(), "--mechanism", m];
                a.extend(cmd[1..].iter().map(String::as_str));
                a.iter().map(|s| (*s).to_owned()).collect::<Vec<String>>()
            };
            let a = with(file.to_str().unwrap());
            let b = with("/dev/stdin");
            let x = run(&a.iter().map(String::as_str).collect::<Vec<_>>());
            let y = run_with(&b.iter().map(String::as_str).collect::<Vec<_>>(), Some(&text));
            prop_assert_eq!(x.status.code(), y.status.code());
            // The file's name is in a JSON report's design.
            let name = file.display().to_string();
            prop_assert_eq!(
                without_wall_time(&stdout(&x).replace(&name, "F")),
                without_wall_time(&stdout(&y).replace("/dev/stdin", "F"))
            );
        }

        /// Quantities a file does not use change none of its numbers,
        /// however many (to the 1 MB bound) and however they chain (to
        /// the bound of 100).
        #[test]
        fn unused_quantities_change_nothing(
            f in any::<prop::sample::Index>(),
            n in 0usize..60_000,
            chain in 0usize..100,
            k in 0usize..3,
        ) {
            let files = bundled();
            let file = f.get(&files);
            let base = std::fs::read_to_string(file).unwrap();
            let mut extra: String = (0..n).map(|i| format!("k{i}=\"x0 + {i}\"\n")).collect();
            extra.push_str("x0 = \"1\"\n");
            for i in 0..chain {
                extra.push_str(&format!("ch{i} = \"ch{} * 2\"\n", i + 1));
            }
            extra.push_str(&format!("ch{chain} = \"1\"\n"));
            let grown = base.replacen("[quantities]\n", &format!("[quantities]\n{extra}"), 1);
            prop_assume!(grown != base && grown.len() <= 1 << 20);
            let dir = Dir::new(&format!("grow-{n}-{chain}"));
            let path = dir.write("g.toml", &grown);
            let cmd = command(&file.display().to_string(), k);
            let args = |m: &str| {
                let mut a: Vec<String> = vec![cmd[0].clone(), "--mechanism".into(), m.to_owned()];
                a.extend(cmd[1..].iter().cloned());
                a
            };
            let (a, b) = (args(file.to_str().unwrap()), args(&path));
            let x = run(&a.iter().map(String::as_str).collect::<Vec<_>>());
            let y = run(&b.iter().map(String::as_str).collect::<Vec<_>>());
            prop_assert_eq!(x.status.code(), y.status.code(), "{}", stderr(&y));
            if !x.status.success() {
                // The same reason (its line is another in the grown file).
                let head = |o: &Output| stderr(o).chars().take(24).collect::<String>();
                prop_assert_eq!(head(&x), head(&y));
            } else if k == 1 {
                let (u, v): (serde_json::Value, serde_json::Value) = (
                    serde_json::from_slice(&x.stdout).unwrap(),
                    serde_json::from_slice(&y.stdout).unwrap(),
                );
                for key in ["volume", "mu_min", "mu_max", "yoshikawa", "min_clearance"] {
                    prop_assert_eq!(&u[key], &v[key], "{}", key);
                }
            }
        }
    }
}

/// Item 11 against a closed form: the consistent polytope of a square of
/// side 0.6 (x, y within ±0.3) and a diamond |x ± y| ≤ 0.5 is the square
/// with its corners cut, an octagon of area 0.36 − 4·0.005 = 0.34, μmin
/// 0.3 (the square's sides are nearer than the diamond's, 0.5/√2), μmax
/// |(0.3, 0.2)|; its angle φ within ±0.25 (2φ within ±0.5), a length 0.5.
#[test]
fn the_consistent_polytopes_parts_have_their_closed_form() {
    let dir = Dir::new("octagon");
    let mut text = String::from("name = \"Octagon\"\nid = \"octagon\"\nsource = \"a test\"\n");
    for (t, unit, kind) in [
        ("x", "m", "axial"),
        ("y", "m", "axial"),
        ("phi", "rad", "angular"),
    ] {
        text += &format!(
            "[[task]]\nname = \"{t}\"\nunit = \"{unit}\"\nkind = \"{kind}\"\nrange = [-1, 1]\n"
        );
    }
    text += "[[group]]\nname = \"square\"\nkind = \"prismatic\"\nactuator = [\n  { name = \"a\", coordinate = \"x\", speed = 0.3 },\n  { name = \"b\", coordinate = \"y\", speed = 0.3 },\n  { name = \"c\", coordinate = \"phi\", speed = 0.3 },\n]\n";
    text += "[[group]]\nname = \"diamond\"\nkind = \"revolute\"\nactuator = [\n  { name = \"d\", coordinate = \"x + y\", speed = 0.5 },\n  { name = \"e\", coordinate = \"x - y\", speed = 0.5 },\n  { name = \"f\", coordinate = \"2*phi\", speed = 0.5 },\n]\n";
    text += "[[part]]\nname = \"axial\"\nrows = [\"x\", \"y\"]\n[[part]]\nname = \"angular\"\nrows = [\"phi\"]\n";
    let path = dir.write("octagon.toml", &text);
    let v = json(&[
        "index",
        "--mechanism",
        &path,
        "--pose",
        "0,0,0",
        "--polytope",
        "consistent",
        "--json",
    ]);
    let close = |got: &serde_json::Value, want: f64| {
        let g = got.as_f64().unwrap();
        assert!((g - want).abs() <= 1e-12 * want, "{g} vs {want}");
    };
    close(&v["axial"]["volume"], 0.34);
    close(&v["axial"]["mu_min"], 0.3);
    close(&v["axial"]["mu_max"], 0.3_f64.hypot(0.2));
    close(&v["angular"]["volume"], 0.5);
    close(&v["angular"]["mu_min"], 0.25);
    close(&v["volume"], 0.34 * 0.5);
}
