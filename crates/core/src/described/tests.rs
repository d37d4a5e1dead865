//! The described mechanisms against the built-ins, finite differences,
//! their closure equations, and bad files.

use super::*;
use crate::analysis::gmi;
use crate::robots::pu3rpr::Pu3rprMechanism;
use crate::robots::rpc3::Rpc3Mechanism;

/// Every file of assets/mechanisms/, by name.
pub(crate) const ASSETS: [(&str, &str); 11] = [
    (
        "rpc3.toml",
        include_str!("../../../../assets/mechanisms/rpc3.toml"),
    ),
    (
        "pu3rpr.toml",
        include_str!("../../../../assets/mechanisms/pu3rpr.toml"),
    ),
    (
        "3rpr.toml",
        include_str!("../../../../assets/mechanisms/3rpr.toml"),
    ),
    (
        "3rps.toml",
        include_str!("../../../../assets/mechanisms/3rps.toml"),
    ),
    (
        "3prs.toml",
        include_str!("../../../../assets/mechanisms/3prs.toml"),
    ),
    (
        "fivebar-pr.toml",
        include_str!("../../../../assets/mechanisms/fivebar-pr.toml"),
    ),
    (
        "fivebar-rr.toml",
        include_str!("../../../../assets/mechanisms/fivebar-rr.toml"),
    ),
    (
        "delta-4.toml",
        include_str!("../../../../assets/mechanisms/delta-4.toml"),
    ),
    (
        "gough-stewart.toml",
        include_str!("../../../../assets/mechanisms/gough-stewart.toml"),
    ),
    (
        "hexapod-rus.toml",
        include_str!("../../../../assets/mechanisms/hexapod-rus.toml"),
    ),
    (
        "hexapod-mixed.toml",
        include_str!("../../../../assets/mechanisms/hexapod-mixed.toml"),
    ),
];

fn asset(name: &str) -> Described {
    let text = ASSETS.iter().find(|(n, _)| *n == name).unwrap().1;
    Described::from_text(text, name).unwrap_or_else(|e| panic!("{e}"))
}

/// A small deterministic generator (xorshift64*).
struct Rng(u64);
impl Rng {
    fn unit(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let v = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (v >> 11) as f64 / (1u64 << 53) as f64
    }
    fn pose(&mut self, w: Workspace) -> crate::pose::Pose {
        crate::pose::Pose::from_fn(w.dim(), |k| w.min[k] + (w.max[k] - w.min[k]) * self.unit())
    }
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()) || (a - b).abs() <= 1e-300
}

fn same_indices(file: &dyn Mechanism, builtin: &dyn Mechanism, poses: usize, seed: u64) {
    let limits = builtin.default_limits();
    assert_eq!(file.default_limits(), limits);
    let mut rng = Rng(seed);
    let mut reached = 0;
    let mut tries = 0;
    while reached < poses {
        tries += 1;
        assert!(tries < 100 * poses, "too few reachable poses");
        let p = rng.pose(builtin.workspace());
        let (a, b) = (
            file.velocity_model(&p, &limits),
            builtin.velocity_model(&p, &limits),
        );
        let (a, b) = match (a, b) {
            (Ok(a), Ok(b)) => (a, b),
            (Err(_), Err(_)) => continue,
            (a, b) => panic!("{p:?}: the file gives {a:?}, the built-in {b:?}"),
        };
        reached += 1;
        for kind in [PolytopeKind::Sum, PolytopeKind::Consistent] {
            let (x, y) = (a.indices(kind).unwrap(), b.indices(kind).unwrap());
            for (what, u, v) in [
                ("volume", x.summary.volume, y.summary.volume),
                ("mu_min", x.summary.mu_min, y.summary.mu_min),
                ("mu_max", x.summary.mu_max, y.summary.mu_max),
                ("dexterity", x.summary.dexterity, y.summary.dexterity),
                ("yoshikawa", x.yoshikawa, y.yoshikawa),
                ("inv_condition", x.inv_condition, y.inv_condition),
            ] {
                assert!(close(u, v, 1e-12), "{p:?} {kind} {what}: {u} vs {v}");
            }
            for (g, h) in x.group_volumes.iter().zip(&y.group_volumes) {
                assert!(
                    close(g.volume, h.volume, 1e-12),
                    "{p:?} {}: {} vs {}",
                    g.name,
                    g.volume,
                    h.volume
                );
            }
        }
    }
}

#[test]
fn the_rpc3_file_is_the_built_in() {
    let file = asset("rpc3.toml");
    same_indices(&file, &Rpc3Mechanism::default(), 1000, 7);
}

#[test]
fn the_pu3rpr_file_is_the_built_in() {
    let file = asset("pu3rpr.toml");
    same_indices(&file, &Pu3rprMechanism::default(), 1000, 11);
}

/// The GMI over 21³ with the interference check, as `gmi` computes it.
#[test]
fn the_files_gmi_equal_the_built_ins() {
    let sizes = crate::interference::BodySizes::default();
    for (file, builtin) in [
        (
            asset("rpc3.toml"),
            Box::<dyn Mechanism>::from(Box::new(Rpc3Mechanism::default())),
        ),
        (asset("pu3rpr.toml"), Box::new(Pu3rprMechanism::default())),
    ] {
        let limits = builtin.default_limits();
        let ma = Measure::new(&file, &limits, PolytopeKind::Sum, Some(&sizes)).unwrap();
        let mb = Measure::new(builtin.as_ref(), &limits, PolytopeKind::Sum, Some(&sizes)).unwrap();
        let a = gmi(&file, &ma, builtin.workspace(), &[21; 3], &|_, _| {}).unwrap();
        let b = gmi(
            builtin.as_ref(),
            &mb,
            builtin.workspace(),
            &[21; 3],
            &|_, _| {},
        )
        .unwrap();
        assert_eq!(
            (a.samples, a.excluded, a.singular, a.excluded_interference),
            (b.samples, b.excluded, b.singular, b.excluded_interference),
            "{}",
            file.id()
        );
        assert!(
            close(a.gmi, b.gmi, 1e-9),
            "{}: {} vs {}",
            file.id(),
            a.gmi,
            b.gmi
        );
        assert!(a.samples > 0);
    }
}

/// The exact rows `∂q/∂x` agree with central differences of the
/// coordinates (step 1e-6, relative 1e-7 of the row's scale).
#[test]
fn derivatives_agree_with_central_differences() {
    for (name, _) in ASSETS {
        let m = asset(name);
        let mut rng = Rng(3);
        let mut checked = 0;
        for _ in 0..2000 {
            let p = rng.pose(m.workspace());
            let Ok(rows) = m.inverse_jacobian(&p) else {
                continue;
            };
            let h = 1e-6;
            for k in 0..p.len() {
                let mut hi = p;
                let mut lo = p;
                hi[k] += h;
                lo[k] -= h;
                let (Some(a), Some(b)) = (m.coordinates(&hi), m.coordinates(&lo)) else {
                    continue;
                };
                for (i, row) in rows.iter().enumerate() {
                    let fd = (a[i] - b[i]) / (2.0 * h);
                    let scale = row.iter().fold(1e-3f64, |s, v| s.max(v.abs()));
                    assert!(
                        (fd - row[k]).abs() <= 1e-7 * scale,
                        "{name} {p:?} ∂q{i}/∂x{k}: {} vs {fd}",
                        row[k]
                    );
                }
            }
            checked += 1;
            if checked == 200 {
                break;
            }
        }
        assert_eq!(checked, 200, "{name}");
    }
}

/// Every file's loop-closure residuals vanish where its kinematics
/// solves.
#[test]
fn closure_residuals_vanish() {
    for (name, _) in ASSETS {
        let m = asset(name);
        assert!(
            !m.compiled.closure.is_empty(),
            "{name} has no closure equations"
        );
        let mut rng = Rng(5);
        let mut checked = 0;
        for _ in 0..5000 {
            let p = rng.pose(m.workspace());
            if m.solve(&mut Buffers::default(), &p).is_err() {
                continue;
            }
            let residuals = m
                .closure_residuals(&p)
                .unwrap_or_else(|| panic!("{name} {p:?}: a residual without a value"));
            for (k, r) in residuals.iter().enumerate() {
                assert!(r.abs() <= 1e-12, "{name} {p:?} residual {}: {r}", k + 1);
            }
            checked += 1;
        }
        assert!(checked > 100, "{name}: {checked}");
    }
}

/// Each file's GMI over its workspace is a finite mean over many reached
/// poses (and says what it excluded).
#[test]
fn every_asset_has_a_workspace_it_reaches() {
    let sizes = crate::interference::BodySizes::default();
    for (name, _) in ASSETS {
        let m = asset(name);
        let limits = m.default_limits();
        let measure = Measure::new(&m, &limits, PolytopeKind::Sum, Some(&sizes)).unwrap();
        let n = m.task().len();
        let grid = vec![if n > 3 { 4 } else { 11 }; n];
        let total: usize = grid.iter().product();
        let g = gmi(&m, &measure, m.workspace(), &grid, &|_, _| {}).unwrap();
        eprintln!(
            "{name}: gmi {} over {} samples ({} out, {} singular, {} interfering)",
            g.gmi, g.samples, g.excluded, g.singular, g.excluded_interference
        );
        assert!(g.gmi.is_finite() && g.gmi > 0.0, "{name}");
        assert!(
            g.samples * 2 > total,
            "{name}: {} of {total} reached",
            g.samples
        );
    }
}

/// A small file to break in the tests below.
const SMALL: &str = r#"
name = "Cartesian"
id = "cartesian-file"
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

[[parameter]]
name = "k"
default = 1.0
bounds = [0.5, 2]

[quantities]
q = "k * [x, y, z]"

[[group]]
name = "axes"
kind = "prismatic"
actuator = [
    { name = "a", coordinate = "q.x", speed = 0.5 },
    { name = "b", coordinate = "q.y", speed = 0.5 },
    { name = "c", coordinate = "q.z", range = [0, 1], speed = 0.5 },
]
"#;

fn error(text: &str) -> String {
    match Described::from_text(text, "m.toml") {
        Ok(_) => panic!("no error for:\n{text}"),
        Err(e) => {
            let s = e.to_string();
            assert!(!s.contains('\n'), "one line: {s}");
            assert!(s.starts_with("m.toml"), "names the file: {s}");
            s
        }
    }
}

/// Issue #35, item 7: a file without bodies or `[[draw]]` is drawn by its
/// points, a ball at each vector quantity where it stands at the pose (2 %
/// of the widest axial range); a file that draws is drawn as it says.
#[test]
fn a_file_that_draws_nothing_is_drawn_by_its_points() {
    use crate::mechanism::Stroke;
    let m = Described::from_text(SMALL, "m.toml").unwrap();
    let d = m.drawing(
        &[0.2, 0.3, 0.4],
        &crate::interference::BodySizes::default().resolve(m.body_sizes()),
    );
    assert_eq!(d.strokes.len(), 1, "{:?}", d.strokes);
    let Stroke::Sphere { center, radius, .. } = &d.strokes[0] else {
        panic!("{:?}", d.strokes[0]);
    };
    // q = k · (x, y, z), k = 1.
    assert!(
        center
            .iter()
            .zip([0.2, 0.3, 0.4])
            .all(|(a, b)| (a - b).abs() < 1e-15),
        "{center:?}"
    );
    assert!((radius - 0.02).abs() < 1e-6, "{radius}");
    let m2 = m.with_params(&[("k", 2.0)]).unwrap();
    let d2 = m2.drawing(
        &[0.2, 0.3, 0.4],
        &crate::interference::BodySizes::default().resolve(m2.body_sizes()),
    );
    assert!(
        matches!(&d2.strokes[0], Stroke::Sphere { center, .. } if (center[2] - 0.8).abs() < 1e-15)
    );
    // One that draws: its own shapes only.
    let own = format!("{SMALL}\n[[draw]]\nsphere = \"[0, 0, 0]\"\nsize = 0.05\n");
    let m3 = Described::from_text(&own, "m.toml").unwrap();
    let d3 = m3.drawing(
        &[0.2, 0.3, 0.4],
        &crate::interference::BodySizes::default().resolve(m3.body_sizes()),
    );
    assert_eq!(d3.strokes.len(), 1);
    assert!(matches!(&d3.strokes[0], Stroke::Sphere { center, .. } if *center == [0.0; 3]));
}

/// The Cartesian robot's closed form: `J = k I`, so m = (2 · 0.5 / k)³.
#[test]
fn a_small_file_has_its_closed_form() {
    let m = Described::from_text(SMALL, "m.toml").unwrap();
    let limits = m.default_limits();
    let measure = Measure::new(&m, &limits, PolytopeKind::Sum, None).unwrap();
    assert!(close(
        m.volume(
            &mut crate::mechanism::Data::new(),
            &[0.2, 0.3, 0.4],
            &measure
        )
        .unwrap(),
        1.0,
        1e-15
    ));
    let m2 = m.with_params(&[("k", 2.0)]).unwrap();
    assert!(close(
        m2.volume(
            &mut crate::mechanism::Data::new(),
            &[0.2, 0.3, 0.4],
            &measure
        )
        .unwrap(),
        1.0 / 8.0,
        1e-15
    ));
    // z beyond its range: out of reach, with its name and limits.
    let e = m
        .volume(
            &mut crate::mechanism::Data::new(),
            &[0.2, 0.3, 1.5],
            &measure,
        )
        .unwrap_err()
        .to_string();
    assert!(e.contains("out of reach") && e.contains('c'), "{e}");
    // Its design rebuilds it, with the parameter.
    let d = m2.design();
    assert_eq!(d.id, DESIGN_ID);
    let back = serde_json::from_str::<Design>(&serde_json::to_string(&d).unwrap())
        .unwrap()
        .build()
        .unwrap();
    assert_eq!(back.param("k"), Some(2.0));
    assert!(
        m.with_params(&[("k", 9.0)])
            .unwrap_err()
            .to_string()
            .contains("outside its bounds")
    );
    assert!(
        m.with_params(&[("kk", 1.0)])
            .unwrap_err()
            .to_string()
            .contains("unknown parameter")
    );
}

#[test]
fn bad_files_are_one_named_line() {
    let cases: Vec<(String, &str)> = vec![
        // Malformed TOML: the line and column.
        (
            SMALL.replace(
                "range = [0, 1]\n\n[[task]]\nname = \"y\"",
                "range = [0, 1\n\n[[task]]\nname = \"y\"",
            ),
            "m.toml:",
        ),
        ("name = 3".into(), "m.toml:1:"),
        (
            SMALL.replace(
                "kind = \"axial\"\nrange = [0, 1]\n\n[[task]]\nname = \"y\"",
                "kind = \"sideways\"\nrange = [0, 1]\n\n[[task]]\nname = \"y\"",
            ),
            "sideways",
        ),
        (
            SMALL.replace("source = \"a test\"", "source = \"a test\"\ncolour = 1"),
            "colour",
        ),
        // An unknown name, at its place.
        (
            SMALL.replace("k * [x, y, z]", "k * [x, y, w]"),
            "unknown name 'w'",
        ),
        (
            SMALL.replace("k * [x, y, z]", "kk(x)"),
            "unknown function 'kk'",
        ),
        (SMALL.replace("k * [x, y, z]", "k * [x, y, z"), "expected"),
        // A cycle.
        (
            SMALL.replace(
                "q = \"k * [x, y, z]\"",
                "q = \"k * r\"\nr = \"q + [x, y, z]\"",
            ),
            "cycle: q → r → q",
        ),
        // Types.
        (
            SMALL.replace("coordinate = \"q.x\"", "coordinate = \"q\""),
            "must be a number",
        ),
        (
            SMALL.replace("k * [x, y, z]", "[x, y, z] * [x, y, z]"),
            "'*' of a vector and a vector",
        ),
        (
            SMALL.replace("k * [x, y, z]", "sqrt([x, y, z])"),
            "takes a number",
        ),
        // A group of the wrong size for its forward map.
        (
            SMALL
                .replace(
                    "    { name = \"c\", coordinate = \"q.z\", range = [0, 1], speed = 0.5 },\n",
                    "",
                )
                .replace(
                    "name = \"Cartesian\"",
                    "forward = \"per-group\"\nname = \"Cartesian\"",
                ),
            "forward",
        ),
        (
            SMALL.replace(
                "    { name = \"c\", coordinate = \"q.z\", range = [0, 1], speed = 0.5 },\n",
                "",
            ),
            "2 actuators cannot drive 3",
        ),
        // A body naming a missing point, and a pair naming a missing body.
        (
            format!(
                "{SMALL}\n[[body]]\nname = \"rod\"\ncapsule = [\"q\", \"tip\"]\nradius = 0.01\n"
            ),
            "unknown name 'tip'",
        ),
        (
            format!(
                "{SMALL}\n[[body]]\nname = \"rod\"\ncapsule = [\"q\", \"q * 2\"]\nradius = 0.01\n[interference]\npairs = [[\"rod\", \"arm\"]]\n"
            ),
            "no body is named 'arm'",
        ),
        (
            format!(
                "{SMALL}\n[[body]]\nname = \"rod\"\ncapsule = [\"q\", \"q * 2\"]\nradius = 0.01\nmount = [\"base\", \"\"]\n"
            ),
            "no body is named 'base'",
        ),
        // Body sizes only in bodies; the pose not in a range.
        (
            SMALL.replace("k * [x, y, z]", "leg_radius * [x, y, z]"),
            "body size",
        ),
        (
            SMALL.replace("range = [0, 1], speed", "range = [0, \"x\"], speed"),
            "pose coordinate",
        ),
        // Parameters: out of bounds, undefined for these values.
        (
            SMALL.replace("default = 1.0", "default = 1e308"),
            "outside its bounds",
        ),
        (
            SMALL.replace("k * [x, y, z]", "sqrt(0 - k) * [x, y, z]"),
            "no finite value for these parameters (sqrt of a negative number (-1))",
        ),
        (
            SMALL.replace("name = \"k\"", "name = \"x\""),
            "'x' is already defined",
        ),
        (
            SMALL.replace("name = \"k\"", "name = \"sqrt\""),
            "function's name",
        ),
        (SMALL.replace("name = \"k\"", "name = \"pi\""), "constant"),
        // 1 to 6 task coordinates, in their units; a pose of two
        // coordinates does not know z.
        (
            SMALL.replace(
                "[[task]]\nname = \"z\"\nunit = \"m\"\nkind = \"axial\"\nrange = [0, 1]\n",
                "",
            ),
            "unknown name 'z'",
        ),
        (
            SMALL.replace(
                "[[task]]\nname = \"z\"",
                &format!(
                    "{}[[task]]\nname = \"z\"",
                    (1..=4)
                        .map(|k| format!("[[task]]\nname = \"w{k}\"\nunit = \"m\"\nkind = \"axial\"\nrange = [0, 1]\n\n"))
                        .collect::<String>()
                ),
            ),
            "1 to 6 task coordinates ([[task]] tables), the file gives 7",
        ),
        (
            SMALL.replace("range = [0, 1]\n\n[[parameter]]", "range = [0, 1]\n\n[workspace]\nmin = [0, 0]\nmax = [1, 1]\n\n[[parameter]]"),
            "min and max need 3 values each, one per task coordinate, not 2 and 2",
        ),
        (
            SMALL.replace("range = [0, 1]\n\n[[parameter]]", "range = [0, 1]\n\n[workspace]\nmin = [0, 0, 0, 0, 0, 0, 0]\nmax = [1, 1]\n\n[[parameter]]"),
            "must have 1 to 6 numbers (one per task coordinate), not 7",
        ),
        (
            SMALL
                .replace(
                    "[[task]]\nname = \"z\"\nunit = \"m\"\nkind = \"axial\"\nrange = [0, 1]\n",
                    "",
                )
                .replace("k * [x, y, z]", "k * [x, y, x + y]")
                .replace("name = \"Cartesian\"", "forward = \"per-group\"\nname = \"Cartesian\""),
            "each group needs 2, one per task coordinate",
        ),
        (
            SMALL.replace(
                "unit = \"m\"\nkind = \"axial\"\nrange = [0, 1]\n\n[[task]]\nname = \"y\"",
                "unit = \"rad\"\nkind = \"axial\"\nrange = [0, 1]\n\n[[task]]\nname = \"y\"",
            ),
            "axial coordinate is in m",
        ),
        // Bounds on size and nesting.
        (
            SMALL.replace(
                "k * [x, y, z]",
                &format!("{}k{} * [x, y, z]", "(".repeat(200), ")".repeat(200)),
            ),
            "nested more than 64",
        ),
        (
            format!("{SMALL}\n# {}\n", "x".repeat(MAX_FILE)),
            "at most 1048576",
        ),
    ];
    for (text, want) in cases {
        let e = error(&text);
        assert!(e.contains(want), "want {want:?}, got: {e}");
    }
}

/// An expression without a value at a pose makes that pose out of reach,
/// with the reason and the line; the GMI counts it as excluded and its
/// numbers stay finite.
#[test]
fn undefined_poses_are_out_of_reach_with_their_reason() {
    for (expr, reason, x) in [
        ("sqrt(x - 0.5)", "sqrt of a negative number", 0.25),
        ("1 / (x - 0.5)", "division by zero", 0.5),
        ("acos(2 * x)", "acos of", 0.75),
        ("ln(x - 0.5)", "ln of", 0.25),
    ] {
        let text = SMALL.replace("coordinate = \"q.x\"", &format!("coordinate = \"{expr}\""));
        let m = Described::from_text(&text, "m.toml").unwrap();
        let limits = m.default_limits();
        let measure = Measure::new(&m, &limits, PolytopeKind::Sum, None).unwrap();
        let at = [x, 0.5, 0.5];
        let e = m
            .volume(&mut crate::mechanism::Data::new(), &at, &measure)
            .unwrap_err();
        let s = e.to_string();
        assert!(
            matches!(e, KinematicsError::Undefined { .. }),
            "{expr}: {s}"
        );
        assert!(
            s.contains(reason) && s.contains("actuator 'a'") && s.contains("line"),
            "{expr}: {s}"
        );
        let g = gmi(&m, &measure, m.workspace(), &[5, 5, 5], &|_, _| {}).unwrap();
        assert!(g.gmi.is_finite() && g.excluded > 0, "{expr}: {g:?}");
        // The readouts of such a pose: no NaN.
        assert!(m.joints(&at).iter().all(|v| v.is_finite()));
    }
}

/// A part of a file's task space measured, as the PU-3RPR's `--index`:
/// its design carries it, and an unknown part names the known ones.
#[test]
fn a_part_is_measured_and_carried_by_the_design() {
    let m = asset("3rpr.toml").with_part("axial").unwrap();
    assert_eq!(m.measured_part().map(|p| p.name.as_str()), Some("axial"));
    let d = m.design();
    assert_eq!(d.value["part"], "axial");
    let back = d.build().unwrap();
    assert_eq!(
        back.measured_part().map(|p| &p.rows[..]),
        Some(&[0usize, 1][..])
    );
    let e = asset("3rpr.toml")
        .with_part("radial")
        .unwrap_err()
        .to_string();
    assert!(e.contains("volume, axial, angular"), "{e}");
    // Without parts, the design names none.
    assert!(asset("rpc3.toml").design().value.get("part").is_none());
}

/// The condition number (2-norm) of a matrix, from its singular values.
fn cond(m: &DMatrix<f64>) -> f64 {
    let s = m.clone().svd(false, false).singular_values;
    let (hi, lo) = s
        .iter()
        .fold((0.0_f64, f64::INFINITY), |(h, l), &v| (h.max(v), l.min(v)));
    hi / lo
}

/// Issue #34, item 8: the domain of the 1e-12 promise. The file and the
/// built-in compute the same model with different roundings (the file's
/// tape and LU against the built-in's closed forms), so they agree to
/// about κ·ε with κ = κ_A · κ_J: κ_A how much forming the forward map
/// amplifies a rounding (the largest condition number of a group's
/// inverse Jacobian `A_g` per group; `cond(A)²` for the stacked
/// pseudo-inverse, formed by the normal equations), κ_J how much the
/// indices amplify an error of the map (the largest condition number of
/// the limit-scaled forward Jacobian, whole or a group's, and for the
/// consistent polytope of its slabs' normals, the inverse rows over their
/// half-widths). To 1e-12 where κ ≤ 1e3, within 2κε beyond. Tested across the geometry's bounds (r_a = 1e-9,
/// r_b = 1e-9, legs 0…1e3 m) with speeds log-uniform in [1e-6, 1e9]
/// (6·10¹⁴ apart), both polytopes and the conventional indices. Measured
/// (seed 29): the largest difference is 0.33 κε.
#[test]
fn the_files_agree_with_the_built_ins_within_their_conditioning() {
    let geometries: [&[(&str, f64)]; 6] = [
        &[],
        &[("r_a", 1e-9)],
        &[("r_b", 1e-9)],
        &[("r_a", 1e-3)],
        &[("r_a", 1e-9), ("r_b", 1e-9)],
        &[("leg_min", 0.0), ("leg_max", 1e3)],
    ];
    type Case<'a> = (Described, Box<dyn Mechanism>, &'a [&'a [(&'a str, f64)]]);
    let cases: [Case<'_>; 2] = [
        (
            asset("rpc3.toml"),
            Box::new(Rpc3Mechanism::default()),
            &geometries,
        ),
        (
            asset("pu3rpr.toml"),
            Box::new(Pu3rprMechanism::default()),
            &[&[]],
        ),
    ];
    let mut rng = Rng(29);
    let (mut edge, mut beyond, mut within) = (0, 0, 0);
    for (file, builtin, geometries) in &cases {
        for geometry in *geometries {
            let f = file.with_params(geometry).unwrap();
            let b = builtin.with_params(geometry).unwrap();
            for _ in 0..400 {
                // The default speeds, speeds within 1e-1…1e1 of them, or
                // within 1e-6…1e9 (log-uniform).
                let (lo, hi): (f64, f64) = match rng.unit() {
                    u if u < 0.25 => (1.0, 1.0),
                    u if u < 0.5 => (1e-1, 1e1),
                    _ => (1e-6, 1e9),
                };
                let limits: Vec<Limit> = b
                    .default_limits()
                    .iter()
                    .map(|l| {
                        let v = (lo.ln() + (hi.ln() - lo.ln()) * rng.unit()).exp();
                        let v = if lo == 1.0 {
                            l.max
                        } else if lo == 1e-1 {
                            v * l.max
                        } else {
                            v
                        };
                        Limit::symmetric(v).unwrap()
                    })
                    .collect();
                let p = rng.pose(b.workspace());
                let (Ok(x), Ok(y)) = (f.velocity_model(&p, &limits), b.velocity_model(&p, &limits))
                else {
                    continue;
                };
                let kind = if rng.unit() < 0.5 {
                    PolytopeKind::Sum
                } else {
                    PolytopeKind::Consistent
                };
                let (u, v) = match (x.indices(kind), y.indices(kind)) {
                    (Ok(u), Ok(v)) => (u, v),
                    (Err(_), Err(_)) => continue,
                    (u, v) => panic!("{p:?} {kind}: the file gives {u:?}, the built-in {v:?}"),
                };
                let kappa = y
                    .groups
                    .iter()
                    .map(|g| {
                        let hw = nalgebra::DVector::from_iterator(
                            g.limits.len(),
                            g.limits.iter().map(Limit::half_width),
                        );
                        cond(&(&g.jacobian * DMatrix::from_diagonal(&hw)))
                    })
                    .fold(0.0, f64::max);
                // The consistent polytope's slabs: every inverse row over
                // its half-width, stacked.
                let slabs = DMatrix::from_rows(
                    &y.groups
                        .iter()
                        .flat_map(|g| {
                            let a = g.inverse.clone().unwrap();
                            g.limits
                                .iter()
                                .enumerate()
                                .map(|(r, l)| a.row(r) / l.half_width())
                                .collect::<Vec<_>>()
                        })
                        .collect::<Vec<_>>(),
                );
                let kappa = match kind {
                    PolytopeKind::Sum => kappa,
                    PolytopeKind::Consistent => kappa.max(cond(&slabs)),
                };
                let a_all = DMatrix::from_rows(
                    &y.groups
                        .iter()
                        .flat_map(|g| {
                            let a = g.inverse.clone().unwrap();
                            (0..a.nrows())
                                .map(|r| a.row(r).into_owned())
                                .collect::<Vec<_>>()
                        })
                        .collect::<Vec<_>>(),
                );
                let ka = if y.groups.iter().all(|g| g.jacobian.ncols() == 3) {
                    y.groups
                        .iter()
                        .map(|g| cond(g.inverse.as_ref().unwrap()))
                        .fold(0.0, f64::max)
                } else {
                    cond(&a_all).powi(2)
                };
                let js = {
                    let cols: Vec<_> = y
                        .groups
                        .iter()
                        .flat_map(|g| {
                            (0..g.jacobian.ncols())
                                .map(|c| g.jacobian.column(c) * g.limits[c].half_width())
                                .collect::<Vec<_>>()
                        })
                        .collect();
                    DMatrix::from_columns(&cols)
                };
                let kappa = ka * kappa.max(cond(&js));
                let bound = 1e-12_f64.max(2.0 * kappa * f64::EPSILON);
                for (what, a, b) in [
                    ("volume", u.summary.volume, v.summary.volume),
                    ("mu_min", u.summary.mu_min, v.summary.mu_min),
                    ("mu_max", u.summary.mu_max, v.summary.mu_max),
                    ("dexterity", u.summary.dexterity, v.summary.dexterity),
                    ("yoshikawa", u.yoshikawa, v.yoshikawa),
                    ("inv_condition", u.inv_condition, v.inv_condition),
                ] {
                    assert!(
                        close(a, b, bound),
                        "{} {geometry:?} {p:?} {kind} {what}: {a} vs {b}, κ = {kappa:.3e}",
                        builtin.id()
                    );
                }
                match kappa {
                    k if k > 1e3 => beyond += 1,
                    k if k > 1e2 => edge += 1,
                    _ => within += 1,
                }
            }
        }
    }
    println!("κ ≤ 1e2: {within} poses, 1e2 < κ ≤ 1e3: {edge}, κ > 1e3: {beyond}");
    // The domain's edge and beyond it are both sampled.
    assert!(
        edge >= 20 && beyond >= 100 && within >= 20,
        "{within} {edge} {beyond}"
    );
}

/// A design set by `with_params` is the tape at other values, not a
/// compile; it must be what a compile at those values gives, number for
/// number (the tape's shape does not depend on a parameter's value), and
/// refuse what that compile refuses.
#[test]
fn a_design_is_a_compile_at_its_values_without_the_compile() {
    let mut rng = Rng(0x5eed_d351_9a11);
    let mut compared = 0;
    for (name, text) in ASSETS {
        let base = asset(name);
        for _ in 0..12 {
            // Each parameter scaled by 0.7–1.4 (some designs fall outside
            // their bounds or out of reach: their errors are compared).
            let values: Vec<(&str, f64)> = base
                .compiled
                .meta
                .params
                .iter()
                .zip(&base.values)
                .map(|(n, v)| (n.as_str(), v * (0.7 + 0.7 * rng.unit())))
                .collect();
            let fresh = Described::with_values(text, name, &values);
            let v = base.values_with(&values).unwrap();
            let fast = base.at_design(v);
            let (fresh, fast) = match (fresh, fast) {
                (Ok(a), Ok(b)) => (a, b),
                (Err(a), Err(b)) => {
                    assert_eq!(a.message, b.message, "{name} {values:?}");
                    continue;
                }
                (a, b) => panic!("{name} {values:?}: a compile gives {a:?}, the design {b:?}"),
            };
            assert!(
                Arc::ptr_eq(&fast.compiled, &base.compiled),
                "{name}: the design compiled"
            );
            assert_eq!(fresh.default_limits(), fast.default_limits());
            let limits = fresh.default_limits();
            let m = Measure::new(&fresh, &limits, PolytopeKind::Sum, None).unwrap();
            for _ in 0..20 {
                let p = rng.pose(fresh.workspace());
                let a = format!("{:?}", fresh.indices(&p, &m));
                let b = format!("{:?}", fast.indices(&p, &m));
                assert_eq!(a, b, "{name} {values:?} at {p:?}");
                assert_eq!(
                    format!("{:?}", fresh.joints(&p)),
                    format!("{:?}", fast.joints(&p))
                );
                compared += 1;
            }
        }
    }
    assert!(compared > 500, "{compared} poses compared");
}

/// A parameter's value does not shape the tape: an exponent or a factor
/// that is a parameter is an operation, so a design where it is 2 or 0
/// computes what a compile there computes.
#[test]
fn a_parameter_does_not_shape_the_tape() {
    let text = ASSETS[2].1.replacen(
        "[quantities]\n",
        "[quantities]\nshaped = \"r_a^n_exp * k_zero + 1\"\n",
        1,
    );
    let text = text.replacen(
        "[[parameter]]",
        "[[parameter]]\nname = \"n_exp\"\ndefault = 3\n\n[[parameter]]\nname = \"k_zero\"\ndefault = 1\n\n[[parameter]]",
        1,
    );
    let base = Described::from_text(&text, "shaped.toml").unwrap_or_else(|e| panic!("{e}"));
    for values in [
        [("n_exp", 2.0), ("k_zero", 0.0)],
        [("n_exp", 2.5), ("k_zero", 1.0)],
    ] {
        let fresh = Described::with_values(&text, "shaped.toml", &values).unwrap();
        let fast = base.at_design(base.values_with(&values).unwrap()).unwrap();
        assert_eq!(fresh.compiled.tape.ops.len(), fast.compiled.tape.ops.len());
        assert_eq!(fresh.template, fast.template, "{values:?}");
    }
}

/// Every parameter of every built-in and bundled file has a kind, its
/// default value is within the kind's bounds, and the mechanism refuses
/// every value the kind refuses (a speed of 0 or −1, a length past 1e3 m),
/// so the kind's bounds hold whatever sets the parameter.
#[test]
fn every_parameter_has_a_kind_whose_bounds_the_mechanism_keeps() {
    use crate::mechanism::ParamKind;
    let mut mechanisms: Vec<(String, Box<dyn Mechanism>)> = crate::robots::BUILTINS
        .iter()
        .map(|b| (b.id.to_owned(), (b.default)()))
        .collect();
    for (name, _) in ASSETS {
        mechanisms.push((name.to_owned(), Box::new(asset(name))));
    }
    let mut checked = 0;
    for (who, m) in &mechanisms {
        assert!(m.param_spec("no such parameter").is_none(), "{who}");
        for p in m.params() {
            let p = p.as_str();
            let spec = m
                .param_spec(p)
                .unwrap_or_else(|| panic!("{who}: {p} has no spec"));
            assert!(!spec.label.is_empty(), "{who}: {p} has no label");
            let v = m.param(p).unwrap();
            spec.kind
                .check("default", v)
                .unwrap_or_else(|e| panic!("{who}: {p} = {v}: {e}"));
            let beyond: &[f64] = match spec.kind {
                ParamKind::Speed => &[0.0, -1.0, 1.01e9, f64::NAN],
                ParamKind::Count => &[0.5, -1.0, 2e6],
                _ => &[1.01e3, -1.01e3, 1e308, f64::INFINITY],
            };
            for &b in beyond {
                assert!(spec.kind.check("value", b).is_err(), "{who}: {p} = {b}");
                assert!(
                    m.with_params(&[(p, b)]).is_err(),
                    "{who}: {p} = {b} is refused by its kind ({}) but not by the mechanism",
                    spec.kind.range()
                );
            }
            checked += 1;
        }
    }
    assert!(checked >= 20, "{checked} parameters");
}

/// One workspace carried from a file's design to another design of it, to
/// a built-in and back gives, at every pose, what a fresh workspace gives
/// (it keeps the design's constants only while they are that design's).
#[test]
fn a_workspace_reused_across_designs_and_mechanisms_is_a_fresh_one() {
    use crate::mechanism::{Data, Measure};
    let file = asset("rpc3.toml");
    let wide = file.with_params(&[("r_a", 0.45), ("r_b", 0.25)]).unwrap();
    let builtin: Box<dyn Mechanism> = Box::new(Rpc3Mechanism::default());
    let mechanisms: [&dyn Mechanism; 4] = [&file, &*wide, &*builtin, &file];
    let bodies = crate::interference::BodySizes::default();
    let mut shared = Data::new();
    let mut rng = Rng(11);
    let mut compared = 0;
    for _ in 0..50 {
        let pose = rng.pose(file.workspace());
        for m in mechanisms {
            let limits = m.default_limits();
            let measure = Measure::new(m, &limits, PolytopeKind::Sum, Some(&bodies)).unwrap();
            let reused = m.summary(&mut shared, &pose, &measure);
            let fresh = m.summary(&mut Data::new(), &pose, &measure);
            assert_eq!(
                format!("{reused:?}"),
                format!("{fresh:?}"),
                "{} at {pose:?}",
                m.id()
            );
            compared += usize::from(fresh.is_ok());
        }
    }
    assert!(compared > 50, "{compared} poses measured");
}

/// Issue #36: a file's names (title, task coordinates, parameters, parts,
/// groups, bodies) are its mechanism's own, shared by its copies and
/// freed with the last one: nothing keeps them for the program's life
/// (they were leaked once per distinct value into a global table). A
/// body's name at a pose and a copy with other parameters share them.
#[test]
fn a_files_names_go_with_its_last_copy() {
    let m = asset("3rps.toml");
    let names = |m: &dyn Mechanism| {
        let mut v = vec![
            m.task()[0].name.clone(),
            m.task()[2].unit.clone(),
            m.params()[0].clone(),
            m.actuators()[0].group.clone(),
        ];
        v.extend(m.parts().iter().map(|p| p.name.clone()));
        v.extend(
            m.bodies(
                &m.home(),
                &crate::interference::BodySizes::default().resolve(m.body_sizes()),
            )
            .bodies
            .iter()
            .take(1)
            .map(|b| b.name.clone()),
        );
        v
    };
    let held = names(&m);
    assert!(held.len() >= 5, "{held:?}");
    let p = m.params()[0].to_string();
    let copy = m.with_params(&[(&p, m.param(&p).unwrap() * 1.01)]).unwrap();
    for (a, b) in held.iter().zip(names(&*copy)) {
        if let (Some(_), Some(_)) = (a.holders(), b.holders()) {
            assert!(
                std::ptr::eq(a.as_str(), b.as_str()),
                "{a} is copied, not shared"
            );
        }
    }
    drop(copy);
    drop(m);
    for n in &held {
        // The unit of a task coordinate is a constant (`m`, `rad`).
        if let Some(k) = n.holders() {
            assert_eq!(k, 1, "{n} is still held by {} others", k - 1);
        }
    }
    assert!(held.iter().filter(|n| n.holders().is_some()).count() >= 4);
}

/// A file's per-pose interference check builds its bodies unnamed in its
/// workspace; it classifies every reached pose as its named scene does
/// (the same pair at the same clearance), with bodies thick enough to
/// overlap often, for every bundled file with bodies.
#[test]
fn a_files_unnamed_check_is_its_scenes() {
    use crate::interference::BodySizes;
    use crate::mechanism::{Data, Measure, check_scene};
    let fat = BodySizes::default()
        .with("leg_radius", 0.03)
        .with("cable_radius", 0.02)
        .with("barrel_radius", 0.06);
    let (mut hits, mut free) = (0, 0);
    let mut rng = Rng(23);
    for (name, _) in ASSETS {
        let m = asset(name);
        if !m.declares_bodies() {
            continue;
        }
        let limits = m.default_limits();
        let measure = Measure::new(&m, &limits, PolytopeKind::Sum, Some(&fat)).unwrap();
        let sizes = fat.resolve(m.body_sizes());
        let mut data = Data::new();
        for _ in 0..150 {
            let p = rng.pose(m.workspace());
            let scene = check_scene(&m.bodies(&p, &sizes), sizes.margin);
            match m.volume(&mut data, &p, &measure) {
                Err(e @ KinematicsError::Interference { .. }) => {
                    assert_eq!(Err(e), scene, "{name} at {p:?}");
                    hits += 1;
                }
                Err(KinematicsError::OutOfReach { .. } | KinematicsError::Beyond { .. }) => {}
                _ => {
                    assert_eq!(scene, Ok(()), "{name} at {p:?}");
                    free += 1;
                }
            }
        }
    }
    assert!(hits > 30 && free > 30, "{hits} interfering, {free} free");
}

/// The P-R five-bar (`fivebar-pr.toml`, 2 task coordinates) against its
/// closed form, computed here without the tape: the crank's inverse
/// Jacobian row from its distal link's constraint, `θ̇ = u·ṗ / (l1 u·e⊥)`
/// (`u = p − c1`, `e⊥` the crank's normal), the slider's from its link's,
/// `ṡ = v·ṗ / v_x` (`v = p − slider`); then the parallelogram `J = A⁻¹`
/// times the box: area `4 h_θ h_s / |det A|`, μmax its longest half
/// diagonal, μmin its smallest half height `|g1 × g2| / max |g_k|`.
#[test]
fn the_pr_five_bar_is_its_closed_form_parallelogram() {
    let m = asset("fivebar-pr.toml");
    assert_eq!(m.task().len(), 2);
    let (a, l1, l2, l3) = (0.15, 0.25, 0.3, 0.3);
    let limits = m.default_limits();
    let (ht, hs) = (limits[0].half_width(), limits[1].half_width());
    let measure = Measure::new(&m, &limits, PolytopeKind::Sum, None).unwrap();
    let mut checked = 0;
    for i in 0..=20 {
        for j in 0..=20 {
            let x = -0.2 + 0.5 * f64::from(i) / 20.0;
            let y = 0.05 + 0.23 * f64::from(j) / 20.0;
            let (dx, dy) = (x + a, y);
            let r = dx.hypot(dy);
            let c = (l1 * l1 + r * r - l2 * l2) / (2.0 * l1 * r);
            if c.abs() >= 1.0 || y.abs() >= l3 {
                continue;
            }
            let th = dy.atan2(dx) + c.acos();
            let (cx, cy) = (-a + l1 * th.cos(), l1 * th.sin());
            let u = [x - cx, y - cy];
            let e = [-th.sin(), th.cos()];
            let k1 = l1 * (u[0] * e[0] + u[1] * e[1]);
            // Near the crank's singularity (distal link along the crank)
            // both sides lose digits in step with the conditioning.
            if k1.abs() < 1e-2 * l1 * u[0].hypot(u[1]) {
                continue;
            }
            let row1 = [u[0] / k1, u[1] / k1];
            let s = x + (l3 * l3 - y * y).sqrt();
            let v = [x - s, y];
            let row2 = [v[0] / v[0], v[1] / v[0]];
            let Ok(rows) = m.inverse_jacobian(&[x, y]) else {
                continue;
            };
            for (got, want) in rows.iter().zip([row1, row2]) {
                for k in 0..2 {
                    assert!(
                        close(got[k], want[k], 1e-10),
                        "({x}, {y}): {got:?} vs {want:?}"
                    );
                }
            }
            let det = row1[0] * row2[1] - row1[1] * row2[0];
            // J = A⁻¹, its columns times the half-widths.
            let g1 = [row2[1] / det * ht, -row2[0] / det * ht];
            let g2 = [-row1[1] / det * hs, row1[0] / det * hs];
            let cross = (g1[0] * g2[1] - g1[1] * g2[0]).abs();
            let n1 = g1[0].hypot(g1[1]);
            let n2 = g2[0].hypot(g2[1]);
            let area = 4.0 * ht * hs / det.abs();
            // Both sides lose digits with A's conditioning (Hadamard's
            // ratio |a1||a2|/|det A| ≥ 1).
            let kappa = row1[0].hypot(row1[1]) * row2[0].hypot(row2[1]) / det.abs();
            let tol = 1e-12 * kappa.max(1.0);
            let mu_max = (g1[0] + g2[0])
                .hypot(g1[1] + g2[1])
                .max((g1[0] - g2[0]).hypot(g1[1] - g2[1]));
            let mu_min = cross / n1.max(n2);
            let sum = m
                .summary(&mut crate::mechanism::Data::new(), &[x, y], &measure)
                .unwrap();
            assert!(
                close(sum.volume, area, tol),
                "({x}, {y}): m {} vs {area}",
                sum.volume
            );
            assert!(
                close(sum.mu_max, mu_max, tol),
                "({x}, {y}): μmax {} vs {mu_max}",
                sum.mu_max
            );
            assert!(
                close(sum.mu_min, mu_min, tol),
                "({x}, {y}): μmin {} vs {mu_min}",
                sum.mu_min
            );
            checked += 1;
        }
    }
    assert!(checked > 250, "{checked} poses");
}

/// The Gough–Stewart platform's 6-D parallelotope against an independent
/// computation: its legs' lengths written here from the geometry (own
/// rotation matrices, not the tape), the inverse Jacobian `A` by central
/// differences of them, and the volume `∏ (q̇max − q̇min) / |det A|` (a
/// parallelotope's, `|det J| ∏ ranges` with `J = A⁻¹`); the parts'
/// volumes bounded by the whole's (the projection of a parallelotope).
#[test]
fn the_gough_stewart_parallelotope_is_its_determinant() {
    use std::f64::consts::PI;
    let m = asset("gough-stewart.toml");
    assert_eq!(m.task().len(), 6);
    let (ra, rb, pa, pb) = (0.5, 0.3, 0.2, 0.3);
    let base = [
        -pa,
        pa,
        2.0 * PI / 3.0 - pa,
        2.0 * PI / 3.0 + pa,
        4.0 * PI / 3.0 - pa,
        4.0 * PI / 3.0 + pa,
    ];
    let plat = [
        -PI / 3.0 + pb,
        PI / 3.0 - pb,
        PI / 3.0 + pb,
        PI - pb,
        PI + pb,
        5.0 * PI / 3.0 - pb,
    ];
    let legs = |x: &[f64]| -> [f64; 6] {
        let (sa, ca) = x[3].sin_cos();
        let (sb, cb) = x[4].sin_cos();
        let (sg, cg) = x[5].sin_cos();
        // R = Rz(γ) Ry(β) Rx(α).
        let r = [
            [cg * cb, cg * sb * sa - sg * ca, cg * sb * ca + sg * sa],
            [sg * cb, sg * sb * sa + cg * ca, sg * sb * ca - cg * sa],
            [-sb, cb * sa, cb * ca],
        ];
        std::array::from_fn(|i| {
            let a = [ra * base[i].cos(), ra * base[i].sin(), 0.0];
            let bl = [rb * plat[i].cos(), rb * plat[i].sin(), 0.0];
            let d: [f64; 3] = std::array::from_fn(|k| {
                x[k] + r[k][0] * bl[0] + r[k][1] * bl[1] + r[k][2] * bl[2] - a[k]
            });
            (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
        })
    };
    let limits = m.default_limits();
    let ranges: f64 = limits.iter().map(|l| l.max - l.min).product();
    let measure = Measure::new(&m, &limits, PolytopeKind::Sum, None).unwrap();
    let mut rng = Rng(11);
    let mut checked = 0;
    for _ in 0..400 {
        let p = rng.pose(m.workspace());
        let Ok(model) = m.velocity_model(&p, &limits) else {
            continue;
        };
        let q = legs(&p);
        let got = m.joints(&p);
        for i in 0..6 {
            assert!(
                close(got[i], q[i], 1e-12),
                "{p:?}: leg {i} {} vs {}",
                got[i],
                q[i]
            );
        }
        let h = 1e-6;
        let a = DMatrix::from_fn(6, 6, |i, j| {
            let (mut hi, mut lo) = (p, p);
            hi[j] += h;
            lo[j] -= h;
            (legs(&hi)[i] - legs(&lo)[i]) / (2.0 * h)
        });
        let want = ranges / a.determinant().abs();
        let i = model.indices(PolytopeKind::Sum).unwrap();
        assert!(
            close(i.summary.volume, want, 1e-6),
            "{p:?}: m {} vs {want}",
            i.summary.volume
        );
        // The per-pose path gives the model's numbers.
        let s = m
            .summary(&mut crate::mechanism::Data::new(), &p, &measure)
            .unwrap();
        assert!(close(s.volume, i.summary.volume, 1e-12));
        assert!(close(s.mu_max, i.summary.mu_max, 1e-12));
        assert!(close(s.mu_min, i.summary.mu_min, 1e-12));
        assert!(s.mu_min > 0.0 && s.mu_min <= s.mu_max);
        assert_eq!((s.vertices, s.facets), (64, 12), "{p:?}");
        checked += 1;
    }
    assert!(checked > 300, "{checked}");
}

/// The consistent polytope of a 6-DOF file (the n-D slabs): for the
/// Gough–Stewart platform's one square group it is the sum polytope (the
/// slabs of `A` are `A⁻¹` times the box), and for the mixed hexapod's two
/// groups it lies inside the sum (every actuator must follow the platform).
#[test]
fn the_consistent_polytope_in_six_dimensions() {
    // Both are square overall (six actuators: the mixed hexapod's two
    // groups of three stacked), so the slabs' intersection is the sum's
    // parallelotope: the n-D slab code (vertex enumeration, facet
    // pyramids, the parts' hulls) against the n-D zonotope code, for the
    // whole and for both parts.
    let mut rng = Rng(13);
    for name in ["gough-stewart.toml", "hexapod-mixed.toml"] {
        let m = asset(name);
        let limits = m.default_limits();
        let mut checked = 0;
        for rows in [
            None,
            Some(&[0usize, 1, 2][..]),
            Some(&[3usize, 4, 5][..]),
            Some(&[2usize, 4][..]),
        ] {
            let mut sum = Measure::new(&m, &limits, PolytopeKind::Sum, None).unwrap();
            let mut cons = Measure::new(&m, &limits, PolytopeKind::Consistent, None).unwrap();
            sum.rows = rows;
            cons.rows = rows;
            for _ in 0..25 {
                let p = rng.pose(m.workspace());
                let mut data = crate::mechanism::Data::new();
                let (Ok(a), Ok(b)) = (
                    m.summary(&mut data, &p, &sum),
                    m.summary(&mut data, &p, &cons),
                ) else {
                    continue;
                };
                assert!(
                    close(a.volume, b.volume, 1e-9),
                    "{rows:?} {p:?}: {a:?} {b:?}"
                );
                assert!(
                    close(a.mu_max, b.mu_max, 1e-9),
                    "{rows:?} {p:?}: {a:?} {b:?}"
                );
                assert!(
                    close(a.mu_min, b.mu_min, 1e-9),
                    "{rows:?} {p:?}: {a:?} {b:?}"
                );
                assert_eq!((a.vertices, a.facets), (b.vertices, b.facets), "{rows:?}");
                checked += 1;
            }
        }
        assert!(checked > 40, "{name}: {checked}");
    }
}

/// `Want::Parts` (one solve, the polytope projected on each part) gives
/// the whole's and each part's indices to the bit as the velocity model's
/// `part_summary` (what `index` prints), for the sum and the consistent
/// polytope, in 3 to 6 task coordinates; an unreachable pose is the same
/// error.
#[test]
fn the_parts_entry_is_the_models_to_the_bit() {
    use crate::mechanism::{Data, Evaluated, Measure, Part, Want};
    use crate::name::Name;
    let mut rng = Rng(29);
    for name in [
        "gough-stewart.toml",
        "hexapod-mixed.toml",
        "delta-4.toml",
        "3rpr.toml",
        "pu3rpr.toml",
    ] {
        let m = asset(name);
        let limits = m.default_limits();
        let n = m.task().len();
        // The file's own parts, and two of any rows.
        let mut parts: Vec<Part> = m.parts().to_vec();
        parts.push(Part {
            name: Name::new("first two"),
            rows: vec![0, 1].into(),
            unit: Name::new("m"),
        });
        parts.push(Part {
            name: Name::new("last"),
            rows: vec![n - 1].into(),
            unit: Name::new("m"),
        });
        let mut compared = 0;
        for kind in [PolytopeKind::Sum, PolytopeKind::Consistent] {
            let Ok(measure) = Measure::new(&m, &limits, kind, None) else {
                continue;
            };
            let measure = Measure {
                rows: None,
                ..measure
            };
            for _ in 0..20 {
                let p = rng.pose(m.workspace());
                let mut data = Data::new();
                let got = m.evaluate(&mut data, &p, &measure, Want::Parts(&parts));
                let model = m.velocity_model(&p, &limits);
                match (got, model) {
                    (Ok(Evaluated::Parts(w)), Ok(model)) => {
                        let whole = model.part_summary(kind, None).unwrap();
                        assert_eq!(w.whole, whole, "{name} {kind:?} {p:?}");
                        for (q, got) in parts.iter().zip(&w.parts) {
                            let want = model.part_summary(kind, Some(&q.rows[..]));
                            assert_eq!(got, &want, "{name} {kind:?} {} {p:?}", q.name);
                        }
                        compared += 1;
                    }
                    (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string()),
                    (a, b) => {
                        // Reachable with a singular or unbounded polytope:
                        // the entry says why, the model has one.
                        assert!(a.is_err() && b.is_ok(), "{name}: {a:?} {b:?}");
                    }
                }
            }
        }
        assert!(compared >= 10, "{name}: {compared}");
    }
}
