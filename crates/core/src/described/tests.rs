//! The described mechanisms against the built-ins, finite differences,
//! their closure equations, and bad files.

use super::*;
use crate::analysis::gmi;
use crate::robots::pu3rpr::Pu3rprMechanism;
use crate::robots::rpc3::Rpc3Mechanism;

/// Every file of assets/mechanisms/, by name.
pub(crate) const ASSETS: [(&str, &str); 2] = [
    ("rpc3.toml", include_str!("../../../../assets/mechanisms/rpc3.toml")),
    ("pu3rpr.toml", include_str!("../../../../assets/mechanisms/pu3rpr.toml")),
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
    fn pose(&mut self, w: Workspace) -> P3 {
        std::array::from_fn(|k| w.min[k] + (w.max[k] - w.min[k]) * self.unit())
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
        let (a, b) = (file.velocity_model(p, &limits), builtin.velocity_model(p, &limits));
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
                assert!(close(g.volume, h.volume, 1e-12), "{p:?} {}: {} vs {}", g.name, g.volume, h.volume);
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
    let sizes = BodySizes::default();
    for (file, builtin) in [
        (asset("rpc3.toml"), Box::new(Rpc3Mechanism::default()) as Box<dyn Mechanism>),
        (asset("pu3rpr.toml"), Box::new(Pu3rprMechanism::default())),
    ] {
        let limits = builtin.default_limits();
        let ma = Measure::new(&file, &limits, PolytopeKind::Sum, Some(&sizes)).unwrap();
        let mb = Measure::new(builtin.as_ref(), &limits, PolytopeKind::Sum, Some(&sizes)).unwrap();
        let a = gmi(&file, &ma, builtin.workspace(), [21; 3], &|_, _| {}).unwrap();
        let b = gmi(builtin.as_ref(), &mb, builtin.workspace(), [21; 3], &|_, _| {}).unwrap();
        assert_eq!((a.samples, a.excluded, a.singular, a.excluded_interference), (b.samples, b.excluded, b.singular, b.excluded_interference), "{}", file.id());
        assert!(close(a.gmi, b.gmi, 1e-9), "{}: {} vs {}", file.id(), a.gmi, b.gmi);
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
            let Ok(rows) = m.inverse_jacobian(p) else { continue };
            let h = 1e-6;
            for k in 0..3 {
                let mut hi = p;
                let mut lo = p;
                hi[k] += h;
                lo[k] -= h;
                let (Some(a), Some(b)) = (m.coordinates(hi), m.coordinates(lo)) else { continue };
                for (i, row) in rows.iter().enumerate() {
                    let fd = (a[i] - b[i]) / (2.0 * h);
                    let scale = row.iter().fold(1e-3f64, |s, v| s.max(v.abs()));
                    assert!((fd - row[k]).abs() <= 1e-7 * scale, "{name} {p:?} ∂q{i}/∂x{k}: {} vs {fd}", row[k]);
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
        assert!(!m.closure.is_empty(), "{name} has no closure equations");
        let mut rng = Rng(5);
        let mut checked = 0;
        for _ in 0..5000 {
            let p = rng.pose(m.workspace());
            if m.solve(p).is_err() {
                continue;
            }
            for (k, r) in m.closure_residuals(p).unwrap().iter().enumerate() {
                assert!(r.abs() <= 1e-12, "{name} {p:?} residual {}: {r}", k + 1);
            }
            checked += 1;
        }
        assert!(checked > 100, "{name}: {checked}");
    }
}
