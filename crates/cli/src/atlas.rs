//! `manipulab atlas`: the design atlas (figures of merit over two varied
//! geometry parameters of the 3-RPC or the PU-3RPR).

use std::fmt::Write as _;
use std::sync::atomic::AtomicBool;

use clap::Args;
use manipulab_core::atlas::{AtlasJob, Vary};
use manipulab_core::numfmt::fixed;
use serde_json::json;

use super::args::{Common, Counts, List};
use super::output::{Failure, limits_json, usage};

/// A varied parameter, `NAME=LO:HI:COUNT`.
#[derive(Clone, Debug)]
pub(super) struct VaryArg(Vary);

impl std::str::FromStr for VaryArg {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Vary::parse(s).map(Self)
    }
}

#[derive(Debug, Args)]
pub(super) struct AtlasArgs {
    #[command(flatten)]
    common: Common,
    /// A varied parameter, NAME=LO:HI:COUNT, twice (the first varies along
    /// the rows' cells), 1 to 1000 values each; at most 5e7 pose
    /// evaluations in all. rpc3: r_a, r_b, leg_min, leg_max (m). pu3rpr:
    /// the names of --geometry; a varied cable_speed or cylinder_speed is
    /// those actuators' limit (±V), so it cannot be given with --limits.
    /// A varied parameter cannot also be set by --geometry.
    #[arg(
        long,
        value_name = "NAME=LO:HI:COUNT",
        num_args = 1,
        required = true,
        allow_hyphen_values = true
    )]
    vary: Vec<VaryArg>,
    /// Workspace grid counts for each design, one per task coordinate
    /// (default 11 along each).
    #[arg(long, value_name = "NX,NY,NZ,…")]
    grid: Option<Counts>,
    /// Workspace box, as `gmi --workspace` (rpc3: metres; pu3rpr: z in m,
    /// α and β in rad).
    #[arg(long, value_name = "X0,X1,Y0,Y1,…", allow_hyphen_values = true)]
    workspace: Option<List>,
    /// Which m, for a mechanism whose task rows mix units: a part it
    /// declares, or volume (as `gmi --part`).
    #[arg(long = "part", visible_alias = "index", value_name = "PART")]
    index: Option<String>,
    /// Print CSV (one row per design) instead of a table.
    #[arg(long, conflicts_with = "json")]
    csv: bool,
}

/// `--actuation` is the 3-RPC's, `--index` the PU-3RPR's.
pub(super) fn check_applicable(a: &AtlasArgs, given: &dyn Fn(&str) -> bool) -> Result<(), Failure> {
    super::gmi::robot_flags(&a.common, a.index.is_some(), given)
}

/// Run `atlas`.
pub(super) fn run(a: &AtlasArgs) -> Result<String, Failure> {
    let c = &a.common;
    let [x, y] = a.vary.as_slice() else {
        return Err(usage(&format!(
            "--vary must be given twice (two parameters), got {}",
            a.vary.len()
        )));
    };
    let base = c.base(a.index.as_deref())?;
    // What --vary varies, nothing else sets: --geometry would be
    // overridden, and a varied speed is the limit --limits sets.
    for v in [x, y] {
        let name = v.0.name.as_str();
        if c.geometry.iter().flat_map(|l| &l.0).any(|(n, _)| n == name) {
            return Err(usage(&format!(
                "--geometry {name} and --vary {name} both set {name}: give one of them"
            )));
        }
        if c.limits.is_some() && base.speed_param(name).is_some() {
            return Err(super::args::speed_conflict("--vary", name, &*base));
        }
    }
    let design = base
        .design_with(&c.params())
        .map_err(|e| usage(&format!("--geometry: {e}")))?;
    let workspace = super::gmi::workspace(a.workspace.as_ref(), &*base)?;
    let grid = Counts::for_mechanism(a.grid.as_ref(), &*base, "--grid", 11)?;
    let job = AtlasJob {
        design,
        vary: [x.0.clone(), y.0.clone()],
        limits: c.limits(&*base)?,
        polytope: c.polytope,
        workspace,
        grid,
        bodies: c.bodies(&*base)?,
    };
    job.validate().map_err(|e| usage(&e))?;
    let bar = indicatif::ProgressBar::new(job.cells() as u64);
    bar.set_style(super::output::bar_style("designs"));
    bar.set_message("atlas");
    let start = web_time::Instant::now();
    let atlas = job
        .run(&AtomicBool::new(false), &|done, _| {
            bar.set_position(done as u64);
        })
        .map_err(|e| usage(&e))?
        .ok_or_else(|| usage(&"the atlas was cancelled"))?;
    bar.finish_and_clear();
    let wall_ms = start.elapsed().as_secs_f64() * 1e3;
    let [n0, n1] = [&atlas.vary[0].name, &atlas.vary[1].name];
    let (w0, w1) = (n0.chars().count().max(10), n1.chars().count().max(10));
    let what = format!("{},", crate::prose::describe(&*base, c.polytope));
    let gmi_unit = super::gmi::m_unit(&*base);
    if c.json {
        let v = json!({
            "robot": base.id(),
            "design": job.design,
            "polytope": c.polytope.to_string(),
            "limits": limits_json(&job.limits),
            "vary": atlas.vary,
            "grid": job.grid,
            "workspace": {"min": workspace.min, "max": workspace.max},
            "bodies": job.bodies.of(base.body_sizes()),
            "cells": atlas.cells,
            "best": atlas.best,
            "poses": atlas.poses,
            "wall_ms": wall_ms,
            // The two varied parameters' units, in the order of `vary`
            // (an angle's is rad, a speed's m/s: not always m).
            "units": {"values": [unit_of(&*base, n0), unit_of(&*base, n1)], "gmi": gmi_unit},
        });
        return Ok(format!("{v:#}\n"));
    }
    let mut o = String::new();
    if a.csv {
        let _ = writeln!(
            o,
            "{n0},{n1},gmi,worst_dexterity,reachable,interfering,error"
        );
        for cell in &atlas.cells {
            let opt = |v: Option<f64>| v.map_or(String::new(), |x| format!("{x}"));
            let _ = writeln!(
                o,
                "{},{},{},{},{},{},{}",
                cell.values[0],
                cell.values[1],
                opt(cell.gmi),
                opt(cell.worst_dexterity),
                cell.reachable,
                cell.interfering,
                cell.error.as_deref().unwrap_or("").replace(',', ";")
            );
        }
        return Ok(o);
    }
    let _ = writeln!(
        o,
        "{what} design atlas: {} × {} designs over a {} grid",
        atlas.vary[0].count,
        atlas.vary[1].count,
        crate::prose::grid(&job.grid)
    );
    let _ = writeln!(
        o,
        "  {n0:>w0$} {n1:>w1$} {:>12} {:>10} {:>10} {:>11}",
        "GMI", "worst ζ", "reachable", "interfering"
    );
    for cell in &atlas.cells {
        let opt = |v: Option<f64>| v.map_or_else(|| "—".to_owned(), |x| fixed(x, 6));
        let _ = write!(
            o,
            "  {:>w0$} {:>w1$} {:>12} {:>10} {:>9.1}% {:>10.1}%",
            fixed(cell.values[0], 4),
            fixed(cell.values[1], 4),
            opt(cell.gmi),
            opt(cell.worst_dexterity),
            100.0 * cell.reachable,
            100.0 * cell.interfering
        );
        if let Some(e) = &cell.error {
            let _ = write!(o, "  ({e})");
        }
        let _ = writeln!(o);
    }
    match atlas.best {
        Some(b) => {
            let cell = &atlas.cells[b];
            let _ = writeln!(
                o,
                "  best GMI: {n0} = {}, {n1} = {}: {} {gmi_unit}",
                fixed(cell.values[0], 4),
                fixed(cell.values[1], 4),
                cell.gmi.map_or_else(String::new, |g| fixed(g, 6))
            );
        }
        None => {
            let _ = writeln!(o, "  no design reaches a pose of the grid");
        }
    }
    let _ = writeln!(o, "  {} pose evaluations in {:.1} ms", atlas.poses, wall_ms);
    Ok(o)
}

/// A parameter's unit, as its mechanism declares it.
fn unit_of(m: &dyn manipulab_core::mechanism::Mechanism, name: &str) -> manipulab_core::name::Name {
    m.param_spec(name).map_or_else(Default::default, |p| p.unit)
}
