//! `manipulab gmi`: the global manipulability index (eq. 4.6).

use std::fmt::Write as _;

use crate::analysis::Rpc3Eval;
use crate::numfmt::fixed;
use crate::robots::pu3rpr::TaskPart;
use crate::robots::rpc3::Workspace;
use clap::Args;
use serde_json::json;

use super::args::{Common, Counts, Numbers, Robot};
use super::output::{Failure, fail, limits_json, usage};

#[derive(Debug, Args)]
pub(super) struct GmiArgs {
    #[command(flatten)]
    common: Common,
    /// Grid counts along x, y, z (cell midpoints are sampled); at most 1e7
    /// samples in all.
    #[arg(long, value_name = "NX,NY,NZ", default_value = "41,41,41")]
    grid: Counts,
    /// Workspace box: X0,X1,Y0,Y1,Z0,Z1 in metres (rpc3; default the
    /// paper's, a 0.15 m square around the axis and z ∈ [0.4, 0.6]), or
    /// Z0,Z1,ALPHA0,ALPHA1,BETA0,BETA1 in m and rad (pu3rpr; default
    /// z ∈ [0.45, 0.65], α and β within ±0.35).
    #[arg(long, value_name = "X0,X1,Y0,Y1,Z0,Z1", allow_hyphen_values = true)]
    workspace: Option<Numbers<6>>,
    /// pu3rpr: which m is averaged: volume (the whole task polytope),
    /// axial (ż) or angular (α̇, β̇).
    #[arg(long)]
    index: Option<TaskPart>,
}

/// `--actuation` is the 3-RPC's, `--index` the PU-3RPR's.
pub(super) fn check_applicable(a: &GmiArgs, given: &dyn Fn(&str) -> bool) -> Result<(), Failure> {
    robot_flags(&a.common, a.index.is_some(), given)
}

/// The flags one robot has and the other has not.
pub(super) fn robot_flags(
    c: &Common,
    index: bool,
    given: &dyn Fn(&str) -> bool,
) -> Result<(), Failure> {
    match c.robot {
        Robot::Pu3rpr if given("actuation") => Err(usage(
            &"--actuation applies to --robot rpc3 only (the PU-3RPR has one actuation: three cables and the cylinder)",
        )),
        Robot::Rpc3 if index => Err(usage(
            &"--index applies to --robot pu3rpr only (the 3-RPC's m is its polytope's volume)",
        )),
        _ => Ok(()),
    }
}

/// Run `gmi`: the 3-RPC over positions, or the PU-3RPR over poses.
pub(super) fn run(a: &GmiArgs) -> Result<String, Failure> {
    let c = &a.common;
    let limits = c.limits()?;
    let bodies = c.bodies()?;
    let grid = a.grid.0;
    let workspace = match (a.workspace, c.robot) {
        (None, Robot::Rpc3) => Workspace::default(),
        (None, Robot::Pu3rpr) => crate::atlas::pu3rpr_workspace(),
        (Some(Numbers(w)), _) => {
            Workspace::new([w[0], w[2], w[4]], [w[1], w[3], w[5]]).map_err(|e| usage(&e))?
        }
    };
    let bar = progress_bar(grid);
    let progress = |done: usize, _: usize| bar.set_position(done as u64);
    let start = web_time::Instant::now();
    // What differs between the robots: the run, the JSON's head, the
    // table's title, the unit, and what limits a pose's reach.
    let (g, mut v, title, unit, reach) = match c.robot {
        Robot::Rpc3 => {
            let robot = c.rpc3("gmi")?;
            let g = Rpc3Eval {
                robot: &robot,
                actuation: c.actuation,
                limits: &limits,
                kind: c.polytope,
                bodies: Some(&bodies),
            }
            .gmi(workspace, grid, &progress)
            .map_err(|e| fail(&e))?;
            let head = json!({
                "robot": "rpc3",
                "geometry": robot.geometry(),
                "actuation": c.actuation.to_string(),
                "polytope": c.polytope.to_string(),
            });
            let title = format!(
                "3-RPC, {} actuation, {} polytope, {}×{}×{} grid",
                c.actuation, c.polytope, grid[0], grid[1], grid[2]
            );
            (g, head, title, "(m/s)^3", "the leg-length limits")
        }
        Robot::Pu3rpr => {
            let robot = c.pu3rpr()?;
            let part = a.index.unwrap_or_default();
            let g = crate::analysis::pu3rpr_gmi(
                &robot,
                &limits,
                part,
                Some(&bodies),
                workspace,
                grid,
                &progress,
            )
            .map_err(|e| fail(&e))?;
            let head = json!({
                "robot": "pu3rpr",
                "geometry": robot.geometry(),
                "index": part.to_string(),
            });
            let title = format!(
                "PU-3RPR, {part} index, {}×{}×{} grid over (z, α, β)",
                grid[0], grid[1], grid[2]
            );
            let unit = match part {
                TaskPart::Volume => "m·rad^2/s^3",
                TaskPart::Axial => "m/s",
                TaskPart::Angular => "rad^2/s^2",
            };
            (g, head, title, unit, "the cable or cylinder limits")
        }
    };
    bar.finish_and_clear();
    let wall_ms = start.elapsed().as_secs_f64() * 1e3;
    if c.json {
        v["limits"] = limits_json(&limits);
        v["gmi"] = json!(g.gmi);
        v["samples"] = json!(g.samples);
        v["bodies"] = json!(bodies);
        v["excluded"] = json!(g.excluded);
        v["excluded_interference"] = json!(g.excluded_interference);
        v["singular"] = json!(g.singular);
        v["grid"] = json!(g.grid);
        v["workspace"] = json!({"min": g.workspace.min, "max": g.workspace.max});
        v["wall_ms"] = json!(wall_ms);
        v["units"] = match c.robot {
            Robot::Rpc3 => json!({"gmi": unit}),
            Robot::Pu3rpr => json!({"gmi": unit, "workspace": ["m", "rad", "rad"]}),
        };
        return Ok(format!("{v:#}\n"));
    }
    let mut o = String::new();
    let _ = writeln!(o, "{title}");
    let _ = writeln!(
        o,
        "  GMI       {:>12}  {unit}  mean of m, eq. 4.6",
        fixed(g.gmi, 6)
    );
    let _ = writeln!(o, "  samples   {:>12}", g.samples);
    let _ = writeln!(o, "  excluded  {:>12}  (outside {reach})", g.excluded);
    let _ = writeln!(
        o,
        "  interfering {:>10}  (two bodies closer than {} m)",
        g.excluded_interference,
        fixed(bodies.margin, 6)
    );
    let _ = writeln!(o, "  singular  {:>12}", g.singular);
    let _ = writeln!(o, "  wall time {:>12.1}  ms", wall_ms);
    Ok(o)
}

fn progress_bar(grid: [usize; 3]) -> indicatif::ProgressBar {
    let samples = grid.iter().fold(1usize, |a, &n| a.saturating_mul(n));
    let bar = indicatif::ProgressBar::new(samples as u64);
    if samples < 20_000 {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    bar.set_style(super::output::bar_style("samples"));
    bar.set_message("gmi");
    bar
}
