//! `manipulab index`: the indices at one pose.

use std::fmt::Write as _;

use clap::Args;
use manipulab::polytope::PolytopeIndices;
use manipulab::robots::pu3rpr::Pu3rpr;
use manipulab::{Indices, Limit, PolytopeKind};
use serde_json::{Value, json};

use super::args::{Common, Numbers, Robot};
use super::output::{Failure, add_indices_json, fail, limits_json};

#[derive(Debug, Args)]
pub(super) struct IndexArgs {
    #[command(flatten)]
    common: Common,
    /// Pose: platform position X,Y,Z in metres (rpc3), or Z,ALPHA,BETA in
    /// metres and radians (pu3rpr).
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true)]
    pose: Numbers<3>,
}

/// Run `index`.
pub(super) fn run(a: &IndexArgs) -> Result<String, Failure> {
    let c = &a.common;
    let limits = c.limits()?;
    let pose = a.pose.0;
    if let Robot::Pu3rpr = c.robot {
        return pu3rpr_index(c, pose, &limits);
    }
    let i = c
        .rpc3("index")?
        .indices(pose, c.actuation, &limits, c.polytope)
        .map_err(|e| fail(&e))?;
    if c.json {
        let mut v = json!({
            "robot": "rpc3",
            "actuation": c.actuation.to_string(),
            "pose": pose,
            "polytope": c.polytope.to_string(),
            "limits": limits_json(&limits),
            "units": {"task": "m/s", "volume": "(m/s)^3", "yoshikawa": "(m/s)^3", "mu": "m/s"},
        });
        add_indices_json(&mut v, &i);
        return Ok(format!("{v:#}\n"));
    }
    Ok(index_table(c, pose, &i))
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
        "    w     {:>12.6}  (m/s)^3  Yoshikawa, eq. 2.1",
        i.yoshikawa
    );
    let _ = writeln!(
        o,
        "    κ⁻¹   {:>12.6}           inverse condition number, eq. 2.3",
        i.inv_condition
    );
    let _ = writeln!(o, "  new (∞-norm polytope)");
    let _ = writeln!(o, "    m     {:>12.6}  (m/s)^3  volume, eq. 3.5", s.volume);
    let _ = writeln!(
        o,
        "    μmin  {:>12.6}  m/s      distance to the boundary, eq. 3.1",
        s.mu_min
    );
    let _ = writeln!(
        o,
        "    μmax  {:>12.6}  m/s      farthest vertex, eq. 3.2",
        s.mu_max
    );
    let _ = writeln!(
        o,
        "    {dex}     {:>12.6}           dexterity μmin/μmax, eq. 3.3/3.5",
        s.dexterity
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
        let _ = writeln!(o, "    {:<10}{:>12.6}  (m/s)^3", g.name, g.volume);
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
    let r = Pu3rpr::default();
    let p = r.indices(pose, limits, c.polytope).map_err(|e| fail(&e))?;
    let i = &p.indices;
    if c.json {
        let mut v = json!({
            "robot": "pu3rpr",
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
    let _ = writeln!(o, "    w     {:>12.6}", i.yoshikawa);
    let _ = writeln!(o, "    κ⁻¹   {:>12.6}", i.inv_condition);
    let _ = writeln!(o, "  task-velocity polytope J_f · box(l̇) in (ż, α̇, β̇)");
    let _ = writeln!(o, "    m     {:>12.6}  m·rad²/s³", s.volume);
    let _ = writeln!(
        o,
        "    ι     {:>12.6}  (mixed units: read the parts below)",
        s.dexterity
    );
    let _ = writeln!(
        o,
        "  axial (ż)       length {:>10.6} m/s      μmin {:.6} m/s    μmax {:.6} m/s    ι {:.6}",
        p.axial.volume, p.axial.mu_min, p.axial.mu_max, p.axial.dexterity
    );
    let _ = writeln!(
        o,
        "  angular (α̇, β̇)  area   {:>10.6} rad²/s²  μmin {:.6} rad/s  μmax {:.6} rad/s  ι {:.6}",
        p.angular.volume, p.angular.mu_min, p.angular.mu_max, p.angular.dexterity
    );
    Ok(o)
}
