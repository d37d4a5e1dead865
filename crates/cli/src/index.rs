//! `manipulab index`: the indices at one pose.

use std::fmt::Write as _;

use clap::Args;
use manipulab_core::interference::{BodySizes, Clearance};
use manipulab_core::mechanism::{Measure, Mechanism};
use manipulab_core::numfmt::fixed;
use manipulab_core::polytope::{PolytopeError, PolytopeIndices};
use manipulab_core::{Indices, Limit, PolytopeKind};
use serde_json::{Value, json};

use super::args::{Common, List};
use super::output::{Failure, add_indices_json, fail, limits_json, usage};

#[derive(Debug, Args)]
pub(super) struct IndexArgs {
    #[command(flatten)]
    common: Common,
    /// Pose, one value per task coordinate: platform position X,Y,Z in
    /// metres (rpc3), or Z,ALPHA,BETA in metres and radians (pu3rpr); a
    /// file's own coordinates in its order.
    #[arg(long, value_name = "X,Y,Z,…", allow_hyphen_values = true)]
    pose: List,
}

/// `--actuation` chooses among the 3-RPC's joints; the PU-3RPR has one
/// actuation.
pub(super) fn check_applicable(a: &IndexArgs, given: &dyn Fn(&str) -> bool) -> Result<(), Failure> {
    super::gmi::robot_flags(&a.common, false, given)
}

/// Run `index`: a mechanism whose task rows have one unit gets one table;
/// one whose rows mix units gets its parts' too.
pub(super) fn run(a: &IndexArgs) -> Result<String, Failure> {
    let c = &a.common;
    let base = c.base(None)?;
    let limits = c.limits(&*base)?;
    let pose = a.pose.pose(&*base)?;
    let m = c.mechanism(&*base)?;
    let bodies = c.bodies(&*base)?;
    // The pose's class by the one per-pose evaluation `gmi` and the atlas
    // count with (out of reach, then interference, then singular), so
    // that `index` and `gmi` never disagree on a pose. An interfering pose
    // still gets its indices, with the pair named below them.
    let measure = Measure::new(&*m, &limits, c.polytope, Some(&bodies)).map_err(|e| usage(&e))?;
    // One solve of the limbs (`Mechanism::report`): the velocity model,
    // the bodies and the pose's class by the one per-pose evaluation `gmi`
    // and the atlas count with (out of reach, then interference, then
    // singular), so that `index` and `gmi` never disagree on a pose. An
    // interfering pose still gets its indices, with the pair named below.
    let report = m.report(&pose, &measure).map_err(|e| fail(&e))?;
    let interference = report.interference;
    if interference.is_none()
        && let Err(e) = &report.summary
    {
        return Err(fail(e));
    }
    let or_interference = |e: &dyn std::fmt::Display| match &interference {
        Some(i) => fail(i),
        None => fail(&e.to_string()),
    };
    let model = report.model.map_err(|e| or_interference(&e))?;
    let i = model.indices(c.polytope).map_err(|e| or_interference(&e))?;
    // Each part of the polytope `index` reports on: its own projection
    // (the consistent polytope's projected exactly, not the sum's).
    let parts = if m.parts().is_empty() {
        Vec::new()
    } else {
        let project = |rows: &[usize]| model.part_summary(c.polytope, Some(rows));
        m.parts()
            .iter()
            .map(|p| Ok((p, project(&p.rows[..])?)))
            .collect::<Result<Vec<_>, PolytopeError>>()
            .map_err(|e| or_interference(&e))?
    };
    let clearance = report
        .scene
        .as_ref()
        .and_then(manipulab_core::interference::BodyScene::min_clearance);
    if !parts.is_empty() {
        return Ok(mixed_units(
            c,
            &*m,
            &pose,
            &limits,
            &model,
            &i,
            &parts,
            &bodies,
            clearance.as_ref(),
        ));
    }
    if c.json {
        let mut v = json!({ "robot": m.id(), "geometry": m.geometry_json() });
        super::gmi::design_fields(&mut v, &*m);
        v["pose"] = json!(pose);
        v["polytope"] = json!(c.polytope.to_string());
        v["limits"] = limits_json(&limits);
        let volume = super::gmi::m_unit(&*m);
        // One speed unit where the task's coordinates share one, else each
        // coordinate's (and μ's is "mixed", as in the table).
        let task = speed_unit(&*m).map_or_else(
            || {
                json!(
                    m.task()
                        .iter()
                        .map(|t| format!("{}/s", t.unit))
                        .collect::<Vec<_>>()
                )
            },
            |u| json!(u),
        );
        let mu = speed_unit(&*m).unwrap_or_else(|| "mixed".to_owned());
        v["units"] = json!({"task": task, "volume": volume, "yoshikawa": volume, "mu": mu});
        add_indices_json(&mut v, &i);
        add_clearance_json(&mut v, &bodies, &*m, clearance.as_ref());
        return Ok(format!("{v:#}\n"));
    }
    let mut o = index_table(c, &*m, &pose, &i);
    o.push_str(&clearance_line(&bodies, clearance.as_ref()));
    Ok(o)
}

/// `bodies` (the sizes of `m`'s bodies, set or at their defaults),
/// `min_clearance` (m), its pair, and `interference` (the pair closer
/// than the margin, or null).
fn add_clearance_json(v: &mut Value, bodies: &BodySizes, m: &dyn Mechanism, c: Option<&Clearance>) {
    let hit = c.filter(|c| c.distance < bodies.margin());
    v["bodies"] = Value::Object(bodies.of(m.body_sizes()));
    v["min_clearance"] = json!(c.map(|c| c.distance));
    v["clearance_pair"] = json!(c.map(|c| &c.pair));
    v["interference"] = json!(hit.map(|c| &c.pair));
}

fn clearance_line(bodies: &BodySizes, c: Option<&Clearance>) -> String {
    match c {
        None => String::new(),
        Some(c) if c.distance < bodies.margin() => format!(
            "  INTERFERENCE: {} and {} are {} m apart (margin {} m)\n",
            c.pair[0],
            c.pair[1],
            fixed(c.distance, 6),
            fixed(bodies.margin(), 6)
        ),
        Some(c) => format!(
            "  clearance {:>9} m        smallest, between {} and {} (margin {} m)\n",
            fixed(c.distance, 6),
            c.pair[0],
            c.pair[1],
            fixed(bodies.margin(), 6)
        ),
    }
}

fn index_table(c: &Common, m: &dyn Mechanism, pose: &[f64], i: &Indices) -> String {
    let s = &i.summary;
    let poly = match c.polytope {
        PolytopeKind::Sum => "Minkowski-sum polytope",
        PolytopeKind::Consistent => "consistent (intersection) polytope",
    };
    let dex = if i.group_volumes.len() > 1 {
        "ζ"
    } else {
        "ι"
    };
    // The units are the mechanism's: its volume's, and its task's speed
    // where its coordinates share one unit (rad/s for a wrist of three
    // angles), else none (mixed, as a file without parts may be).
    let volume = super::gmi::m_unit(m);
    let speed = speed_unit(m);
    let mu = speed.as_deref().unwrap_or("mixed");
    // Each unit in a column of nine, as "(m/s)^3  " and "m/s      " were.
    let (vol_col, mu_col) = (format!("{} ", pad(volume, 8)), format!("{} ", pad(mu, 8)));
    let mut o = String::new();
    let _ = writeln!(o, "{}, {poly}", header(m, pose));
    if let Some(j) = crate::prose::joints(m, pose) {
        let _ = writeln!(o, "  {j}");
    }
    let _ = writeln!(o, "  conventional (limit-scaled Jacobian)");
    let _ = writeln!(
        o,
        "    w     {:>12}  {}Yoshikawa, eq. 2.1",
        fixed(i.yoshikawa, 6),
        vol_col
    );
    let _ = writeln!(
        o,
        "    κ⁻¹   {:>12}           inverse condition number, eq. 2.3",
        fixed(i.inv_condition, 6)
    );
    let _ = writeln!(o, "  new (∞-norm polytope)");
    let _ = writeln!(
        o,
        "    m     {:>12}  {}volume, eq. 3.5",
        fixed(s.volume, 6),
        vol_col
    );
    let _ = writeln!(
        o,
        "    μmin  {:>12}  {}distance to the boundary, eq. 3.1",
        fixed(s.mu_min, 6),
        mu_col
    );
    let _ = writeln!(
        o,
        "    μmax  {:>12}  {}farthest vertex, eq. 3.2",
        fixed(s.mu_max, 6),
        mu_col
    );
    let _ = writeln!(
        o,
        "    {dex}     {:>12}           dexterity μmin/μmax, eq. 3.3/3.5",
        fixed(s.dexterity, 6)
    );
    let _ = writeln!(
        o,
        "    origin {} inside; {} vertices, {} facets",
        if s.origin_inside {
            "strictly"
        } else {
            "NOT strictly"
        },
        s.vertices,
        s.facets
    );
    let _ = writeln!(o, "  per group (own zonotope)");
    for g in &i.group_volumes {
        let _ = writeln!(o, "    {:<10}{:>12}  {volume}", g.name, fixed(g.volume, 6));
    }
    o
}

/// A report's first words: the mechanism, its choices and the pose
/// (`3-RPC, mixed actuation, p = (0, 0, 0.5) m`).
fn header(m: &dyn Mechanism, pose: &[f64]) -> String {
    let mut words = vec![m.title().to_owned()];
    words.extend(crate::prose::choices(m));
    words.push(crate::prose::pose(m, pose));
    words.join(", ")
}

fn summary_json(s: &PolytopeIndices) -> Value {
    json!({
        "volume": s.volume,
        "mu_min": s.mu_min,
        "mu_max": s.mu_max,
        "dexterity": s.dexterity,
        "origin_inside": s.origin_inside,
    })
}

/// `index` of a mechanism whose task rows mix units: the whole polytope
/// and its parts'.
#[allow(clippy::too_many_arguments)]
fn mixed_units(
    c: &Common,
    m: &dyn Mechanism,
    pose: &[f64],
    limits: &[Limit],
    model: &manipulab_core::VelocityModel,
    i: &Indices,
    parts: &[(&manipulab_core::mechanism::Part, PolytopeIndices)],
    bodies: &BodySizes,
    clearance: Option<&Clearance>,
) -> String {
    if c.json {
        let mut v = json!({
            "robot": m.id(),
            "geometry": m.geometry_json(),
            "pose": pose,
            "joints": m.joints(pose),
            "polytope": c.polytope.to_string(),
            "limits": limits_json(limits),
        });
        for (p, s) in parts {
            v[p.name.as_str()] = summary_json(s);
        }
        let task: Vec<String> = m.task().iter().map(|t| format!("{}/s", t.unit)).collect();
        v["units"] = json!({ "task": task, "volume": m.volume_unit() });
        for (p, _) in parts {
            v["units"][p.name.as_str()] = json!(p.unit);
        }
        add_indices_json(&mut v, i);
        add_clearance_json(&mut v, bodies, m, clearance);
        return format!("{v:#}\n");
    }
    let rows: Vec<&str> = model.task_rows.iter().map(|r| r.name.as_str()).collect();
    let s = &i.summary;
    let mut o = String::new();
    let _ = writeln!(o, "{}", header(m, pose));
    if let Some(j) = crate::prose::joints(m, pose) {
        let _ = writeln!(o, "  {j}");
    }
    let _ = writeln!(
        o,
        "  conventional (limit-scaled forward Jacobian J_f; mixed units)"
    );
    let _ = writeln!(o, "    w     {:>12}", fixed(i.yoshikawa, 6));
    let _ = writeln!(o, "    κ⁻¹   {:>12}", fixed(i.inv_condition, 6));
    let _ = writeln!(
        o,
        "  task-velocity polytope J_f · box(q̇) in ({})",
        rows.join(", ")
    );
    let _ = writeln!(
        o,
        "    m     {:>12}  {}",
        fixed(s.volume, 6),
        pretty(m.volume_unit())
    );
    let _ = writeln!(
        o,
        "    ι     {:>12}  (mixed units: read the parts below)",
        fixed(s.dexterity, 6)
    );
    let labels: Vec<String> = parts
        .iter()
        .map(|(p, _)| {
            let names: Vec<&str> = p
                .rows
                .iter()
                .filter_map(|&r| rows.get(r).copied())
                .collect();
            format!("{} ({})", p.name, names.join(", "))
        })
        .collect();
    // The paper's labels fit in 16 columns; a longer one widens them all.
    let width = labels
        .iter()
        .map(|l| {
            pad(l, 0)
                .chars()
                .filter(|c| !('\u{300}'..='\u{36f}').contains(c))
                .count()
                + 1
        })
        .fold(16, usize::max);
    for ((p, s), label) in parts.iter().zip(&labels) {
        let measure = ["length", "area", "volume"][p.rows.len().clamp(1, 3) - 1];
        let mu = &m.task()[p.rows[0]].unit;
        let _ = writeln!(
            o,
            "  {}{measure:<6} {:>10} {}μmin {} {}μmax {} {}ι {}",
            pad(label, width),
            fixed(s.volume, 6),
            pad(&pretty(p.unit.as_str()), 9),
            fixed(s.mu_min, 6),
            pad(&format!("{mu}/s"), 7),
            fixed(s.mu_max, 6),
            pad(&format!("{mu}/s"), 7),
            fixed(s.dexterity, 6)
        );
    }
    o.push_str(&clearance_line(bodies, clearance));
    o
}

/// The task's speed unit (`m/s`, `rad/s`) where its coordinates share a
/// unit, else `None`.
fn speed_unit(m: &dyn Mechanism) -> Option<String> {
    let task = m.task();
    let u = &task[0].unit;
    task.iter().all(|t| t.unit == *u).then(|| format!("{u}/s"))
}

/// A unit with its powers as superscripts (`rad^2/s^2` → `rad²/s²`, up
/// to the 6th of a 6-D volume).
fn pretty(unit: &str) -> String {
    unit.replace("^2", "²")
        .replace("^3", "³")
        .replace("^4", "⁴")
        .replace("^5", "⁵")
        .replace("^6", "⁶")
}

/// `s` padded with spaces to `width` columns (combining marks take none).
fn pad(s: &str, width: usize) -> String {
    let columns = s
        .chars()
        .filter(|c| !('\u{300}'..='\u{36f}').contains(c))
        .count();
    format!("{s}{}", " ".repeat(width.saturating_sub(columns)))
}
