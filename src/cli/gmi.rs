//! `manipulab gmi`: the global manipulability index (eq. 4.6).

use std::fmt::Write as _;

use crate::analysis::Rpc3Eval;
use crate::numfmt::fixed;
use crate::robots::rpc3::Workspace;
use clap::Args;
use serde_json::json;

use super::args::{Common, Counts, Numbers};
use super::output::{Failure, fail, limits_json, usage};

#[derive(Debug, Args)]
pub(super) struct GmiArgs {
    #[command(flatten)]
    common: Common,
    /// Grid counts along x, y, z (cell midpoints are sampled); at most 1e7
    /// samples in all.
    #[arg(long, value_name = "NX,NY,NZ", default_value = "41,41,41")]
    grid: Counts,
    /// Workspace box in metres. Default: the paper's, a 0.15 m square
    /// around the axis and z ∈ [0.4, 0.6].
    #[arg(long, value_name = "X0,X1,Y0,Y1,Z0,Z1", allow_hyphen_values = true)]
    workspace: Option<Numbers<6>>,
}

/// Run `gmi`.
pub(super) fn run(a: &GmiArgs) -> Result<String, Failure> {
    let c = &a.common;
    let limits = c.limits()?;
    let workspace = match a.workspace {
        None => Workspace::default(),
        Some(Numbers(w)) => {
            Workspace::new([w[0], w[2], w[4]], [w[1], w[3], w[5]]).map_err(|e| usage(&e))?
        }
    };
    let grid = a.grid.0;
    let total = grid[2] as u64;
    let bar = indicatif::ProgressBar::new(total);
    if grid.iter().product::<usize>() < 20_000 {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    bar.set_style(
        indicatif::ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} z-layers {elapsed}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    bar.set_message("gmi");
    let start = web_time::Instant::now();
    let robot = c.rpc3("gmi")?;
    let bodies = c.bodies()?;
    let g = Rpc3Eval {
        robot: &robot,
        actuation: c.actuation,
        limits: &limits,
        kind: c.polytope,
        bodies: Some(&bodies),
    }
    .gmi(workspace, grid, &|done, _| bar.set_position(done as u64))
    .map_err(|e| fail(&e))?;
    bar.finish_and_clear();
    let wall_ms = start.elapsed().as_secs_f64() * 1e3;
    if c.json {
        let v = json!({
            "robot": "rpc3",
            "geometry": c.rpc3_geometry()?,
            "actuation": c.actuation.to_string(),
            "polytope": c.polytope.to_string(),
            "limits": limits_json(&limits),
            "gmi": g.gmi,
            "samples": g.samples,
            "bodies": bodies,
            "excluded": g.excluded,
            "excluded_interference": g.excluded_interference,
            "singular": g.singular,
            "grid": g.grid,
            "workspace": {"min": g.workspace.min, "max": g.workspace.max},
            "wall_ms": wall_ms,
            "units": {"gmi": "(m/s)^3"},
        });
        return Ok(format!("{v:#}\n"));
    }
    let mut o = String::new();
    let _ = writeln!(
        o,
        "3-RPC, {} actuation, {} polytope, {}×{}×{} grid",
        c.actuation, c.polytope, grid[0], grid[1], grid[2]
    );
    let _ = writeln!(
        o,
        "  GMI       {:>12}  (m/s)^3  mean of m, eq. 4.6",
        fixed(g.gmi, 6)
    );
    let _ = writeln!(o, "  samples   {:>12}", g.samples);
    let _ = writeln!(
        o,
        "  excluded  {:>12}  (outside the leg-length limits)",
        g.excluded
    );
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
