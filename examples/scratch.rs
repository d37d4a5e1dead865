#![allow(missing_docs)]
use manipulab::analysis::*;
use manipulab::robots::rpc3::*;
use manipulab::*;
fn main() {
    let r = Rpc3::default();
    for (name, ws) in [
        ("default", Workspace::default()),
        (
            "half0.15",
            Workspace::new([-0.15, -0.15, 0.4], [0.15, 0.15, 0.6]).unwrap(),
        ),
        (
            "corner",
            Workspace::new([0.0, 0.0, 0.4], [0.15, 0.15, 0.6]).unwrap(),
        ),
        (
            "axis",
            Workspace::new([0.0, 0.0, 0.4], [0.0, 0.0, 0.6]).unwrap(),
        ),
    ] {
        let mut line = format!("{name}:");
        for a in Actuation::ALL {
            let g = rpc3_gmi(
                &r,
                a,
                &a.default_limits(),
                PolytopeKind::Sum,
                ws,
                [21, 21, 21],
                &|_, _| {},
            )
            .unwrap();
            line += &format!(" {a}={:.4} (excl {})", g.gmi, g.excluded);
        }
        println!("{line}");
    }
    // Brunn-Minkowski bound mean over the default grid
    let ws = Workspace::default();
    let a = Actuation::Mixed;
    let lim = a.default_limits();
    let b = gmi_with(
        ws,
        [21, 21, 21],
        |p| {
            let i = r.indices(p, a, &lim, PolytopeKind::Sum)?;
            let (x, y) = (i.group_volumes[0].volume, i.group_volumes[1].volume);
            Ok((x.cbrt() + y.cbrt()).powi(3))
        },
        &|_, _| {},
    )
    .unwrap();
    println!("mean BM bound {:.4}", b.gmi);
    let (mut lo, mut hi) = (f64::MAX, 0.0f64);
    let _ = gmi_with(
        ws,
        [21, 21, 21],
        |p| {
            let i = r.indices(p, a, &lim, PolytopeKind::Sum)?;
            let q = i.summary.volume / (i.group_volumes[0].volume + i.group_volumes[1].volume);
            Ok(q)
        },
        &|_, _| {},
    )
    .map(|g| println!("mean ratio mixed/(a+b) {:.3}", g.gmi));
    lo = lo.min(0.0);
    hi = hi.max(0.0);
    let _ = (lo, hi);
}
