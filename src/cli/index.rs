//! `manipulab index`: the indices at one pose.

use std::fmt::Write as _;

use crate::interference::{self, BodySizes, Clearance};
use crate::numfmt::fixed;
use crate::polytope::PolytopeIndices;
use crate::{Indices, Limit, PolytopeKind};
use clap::Args;
use serde_json::{Value, json};

use super::args::{Common, Numbers, Robot};
use super::output::{Failure, add_indices_json, fail, limits_json, usage};

#[derive(Debug, Args)]
pub(super) struct IndexArgs {
    #[command(flatten)]
    common: Common,
    /// Pose: platform position X,Y,Z in metres (rpc3), or Z,ALPHA,BETA in
    /// metres and radians (pu3rpr).
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true)]
    pose: Numbers<3>,
}

/// `--actuation` chooses among the 3-RPC's joints; the PU-3RPR has one
/// actuation.
pub(super) fn check_applicable(a: &IndexArgs, given: &dyn Fn(&str) -> bool) -> Result<(), Failure> {
    if let Robot::Pu3rpr = a.common.robot
        && given("actuation")
    {
        return Err(usage(
            &"--actuation applies to --robot rpc3 only (the PU-3RPR has one actuation: three cables and the cylinder)",
        ));
    }
    Ok(())
}

/// Run `index`.
pub(super) fn run(a: &IndexArgs) -> Result<String, Failure> {
    let c = &a.common;
    let limits = c.limits()?;
    let pose = a.pose.0;
    if let Robot::Pu3rpr = c.robot {
        return pu3rpr_index(c, pose, &limits);
    }
    let robot = c.rpc3("index")?;
    let i = robot
        .indices(pose, c.actuation, &limits, c.polytope)
        .map_err(|e| fail(&e))?;
    let bodies = c.bodies()?;
    let clearance = interference::rpc3_scene(&robot, pose, &bodies).min_clearance();
    if c.json {
        let mut v = json!({
            "robot": "rpc3",
            "geometry": c.rpc3_geometry()?,
            "actuation": c.actuation.to_string(),
            "pose": pose,
            "polytope": c.polytope.to_string(),
            "limits": limits_json(&limits),
            "units": {"task": "m/s", "volume": "(m/s)^3", "yoshikawa": "(m/s)^3", "mu": "m/s"},
        });
        add_indices_json(&mut v, &i);
        add_clearance_json(&mut v, &bodies, clearance.as_ref());
        return Ok(format!("{v:#}\n"));
    }
    let mut o = index_table(c, pose, &i);
    o.push_str(&clearance_line(&bodies, clearance.as_ref()));
    Ok(o)
}

/// `min_clearance` (m), its pair, and `interference` (the pair closer
/// than the margin, or null).
fn add_clearance_json(v: &mut Value, bodies: &BodySizes, c: Option<&Clearance>) {
    let hit = c.filter(|c| c.distance < bodies.margin);
    v["bodies"] = json!(bodies);
    v["min_clearance"] = json!(c.map(|c| c.distance));
    v["clearance_pair"] = json!(c.map(|c| c.pair));
    v["interference"] = json!(hit.map(|c| c.pair));
}

fn clearance_line(bodies: &BodySizes, c: Option<&Clearance>) -> String {
    match c {
        None => String::new(),
        Some(c) if c.distance < bodies.margin => format!(
            "  INTERFERENCE: {} and {} are {} m apart (margin {} m)\n",
            c.pair[0],
            c.pair[1],
            fixed(c.distance, 6),
            fixed(bodies.margin, 6)
        ),
        Some(c) => format!(
            "  clearance {:>9} m        smallest, between {} and {} (margin {} m)\n",
            fixed(c.distance, 6),
            c.pair[0],
            c.pair[1],
            fixed(bodies.margin, 6)
        ),
    }
}

fn index_table(c: &Common, pose: [f64; 3], i: &Indices) -> String {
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
    let mut o = String::new();
    let _ = writeln!(
        o,
        "3-RPC, {} actuation, p = ({}, {}, {}) m, {poly}",
        c.actuation, pose[0], pose[1], pose[2]
    );
    let _ = writeln!(o, "  conventional (limit-scaled Jacobian)");
    let _ = writeln!(
        o,
        "    w     {:>12}  (m/s)^3  Yoshikawa, eq. 2.1",
        fixed(i.yoshikawa, 6)
    );
    let _ = writeln!(
        o,
        "    κ⁻¹   {:>12}           inverse condition number, eq. 2.3",
        fixed(i.inv_condition, 6)
    );
    let _ = writeln!(o, "  new (∞-norm polytope)");
    let _ = writeln!(
        o,
        "    m     {:>12}  (m/s)^3  volume, eq. 3.5",
        fixed(s.volume, 6)
    );
    let _ = writeln!(
        o,
        "    μmin  {:>12}  m/s      distance to the boundary, eq. 3.1",
        fixed(s.mu_min, 6)
    );
    let _ = writeln!(
        o,
        "    μmax  {:>12}  m/s      farthest vertex, eq. 3.2",
        fixed(s.mu_max, 6)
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
        let _ = writeln!(o, "    {:<10}{:>12}  (m/s)^3", g.name, fixed(g.volume, 6));
    }
    o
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

fn pu3rpr_index(c: &Common, pose: [f64; 3], limits: &[Limit]) -> Result<String, Failure> {
    let r = c.pu3rpr()?;
    let p = r.indices(pose, limits, c.polytope).map_err(|e| fail(&e))?;
    let i = &p.indices;
    let bodies = c.bodies()?;
    let clearance = interference::pu3rpr_scene(&r, pose, &bodies).min_clearance();
    if c.json {
        let mut v = json!({
            "robot": "pu3rpr",
            "geometry": r.geometry(),
            "pose": pose,
            "joints": r.joints(pose),
            "polytope": c.polytope.to_string(),
            "limits": limits_json(limits),
            "axial": summary_json(&p.axial),
            "angular": summary_json(&p.angular),
            "units": {
                "task": ["m/s", "rad/s", "rad/s"],
                "volume": "m·rad^2/s^3",
                "axial": "m/s",
                "angular": "rad^2/s^2",
            },
        });
        add_indices_json(&mut v, i);
        add_clearance_json(&mut v, &bodies, clearance.as_ref());
        return Ok(format!("{v:#}\n"));
    }
    let s = &i.summary;
    let l = r.joints(pose);
    let mut o = String::new();
    let _ = writeln!(
        o,
        "PU-3RPR, pose z = {} m, α = {} rad, β = {} rad; joints l = ({:.4}, {:.4}, {:.4}) m, d = {:.4} m",
        pose[0], pose[1], pose[2], l[0], l[1], l[2], l[3]
    );
    let _ = writeln!(o, "  conventional (limit-scaled J_f = J⁺; mixed units)");
    let _ = writeln!(o, "    w     {:>12}", fixed(i.yoshikawa, 6));
    let _ = writeln!(o, "    κ⁻¹   {:>12}", fixed(i.inv_condition, 6));
    let _ = writeln!(o, "  task-velocity polytope J_f · box(l̇) in (ż, α̇, β̇)");
    let _ = writeln!(o, "    m     {:>12}  m·rad²/s³", fixed(s.volume, 6));
    let _ = writeln!(
        o,
        "    ι     {:>12}  (mixed units: read the parts below)",
        fixed(s.dexterity, 6)
    );
    let _ = writeln!(
        o,
        "  axial (ż)       length {:>10} m/s      μmin {} m/s    μmax {} m/s    ι {}",
        fixed(p.axial.volume, 6),
        fixed(p.axial.mu_min, 6),
        fixed(p.axial.mu_max, 6),
        fixed(p.axial.dexterity, 6)
    );
    let _ = writeln!(
        o,
        "  angular (α̇, β̇)  area   {:>10} rad²/s²  μmin {} rad/s  μmax {} rad/s  ι {}",
        fixed(p.angular.volume, 6),
        fixed(p.angular.mu_min, 6),
        fixed(p.angular.mu_max, 6),
        fixed(p.angular.dexterity, 6)
    );
    o.push_str(&clearance_line(&bodies, clearance.as_ref()));
    Ok(o)
}
