//! `manipulab gmi`: the global manipulability index (eq. 4.6).

use std::fmt::Write as _;

use clap::Args;
use manipulab_core::PolytopeKind;
use manipulab_core::mechanism::{CoordKind, Measure, Mechanism, Workspace};
use manipulab_core::numfmt::fixed;
use serde_json::json;

use super::args::{Common, Counts, List};
use super::output::{Failure, fail, limits_json, usage};

#[derive(Debug, Args)]
pub(super) struct GmiArgs {
    #[command(flatten)]
    common: Common,
    /// Grid counts, one per task coordinate (cell midpoints are sampled;
    /// a count of 1 holds that coordinate at the middle of its range); at
    /// most 1e7 samples in all. Default 41 along each (11 for a mechanism
    /// of more than 3 coordinates).
    #[arg(long, value_name = "NX,NY,NZ,…")]
    grid: Option<Counts>,
    /// Workspace box, a pair per task coordinate: X0,X1,Y0,Y1,Z0,Z1 in
    /// metres (rpc3; default the paper's, a 0.15 m square around the axis
    /// and z ∈ [0.4, 0.6]), or Z0,Z1,ALPHA0,ALPHA1,BETA0,BETA1 in m and rad
    /// (pu3rpr; default z ∈ [0.45, 0.65], α and β within ±0.35).
    #[arg(long, value_name = "X0,X1,Y0,Y1,…", allow_hyphen_values = true)]
    workspace: Option<List>,
    /// Which m is averaged, for a mechanism whose task rows mix units: a
    /// part it declares (pu3rpr: axial, ż, or angular, α̇ and β̇; a file:
    /// its [[part]]s), or volume (the whole task polytope).
    #[arg(long = "part", visible_alias = "index", value_name = "PART")]
    index: Option<String>,
}

/// `--actuation` is the 3-RPC's, `--index` the PU-3RPR's.
pub(super) fn check_applicable(a: &GmiArgs, given: &dyn Fn(&str) -> bool) -> Result<(), Failure> {
    robot_flags(&a.common, a.index.is_some(), given)
}

/// The flags one robot has and the other has not: a variant flag applies
/// to the mechanisms whose design has that field.
pub(super) fn robot_flags(
    c: &Common,
    index: bool,
    given: &dyn Fn(&str) -> bool,
) -> Result<(), Failure> {
    if given("actuation") && c.variant.iter().any(|v| v.starts_with("actuation=")) {
        return Err(usage(
            &"--actuation and --variant actuation=… are one choice: give one of them",
        ));
    }
    let m = c.base(None)?;
    if given("actuation") && !m.variants().iter().any(|v| v.name == "actuation") {
        return Err(usage(&format!(
            "--actuation applies to --robot rpc3 only: {} has one actuation",
            m.title()
        )));
    }
    if index && m.parts().is_empty() {
        return Err(usage(&format!(
            "--part (--index) applies to mechanisms whose task rows mix units and that name their parts (--robot pu3rpr, or a mechanism file with [[part]]s); {} has none: its m is its polytope's volume",
            m.title()
        )));
    }
    Ok(())
}

/// The workspace `--workspace` gives, else the mechanism's default.
pub(super) fn workspace(given: Option<&List>, m: &dyn Mechanism) -> Result<Workspace, Failure> {
    let n = m.task().len();
    match given {
        None => Ok(m.workspace()),
        Some(List(w, _)) if w.len() == 2 * n => {
            let lo: Vec<f64> = w.iter().step_by(2).copied().collect();
            let hi: Vec<f64> = w.iter().skip(1).step_by(2).copied().collect();
            Workspace::new(&lo, &hi).map_err(|e| match e {
                // The coordinate by its name.
                manipulab_core::InputError::Workspace { axis, min, max } => usage(&format!(
                    "workspace {}: min {min} is greater than max {max}",
                    m.task().get(axis).map_or("?", |t| t.name.as_str())
                )),
                e => usage(&e),
            })
        }
        Some(List(w, text)) => Err(usage(&format!(
            "--workspace {text}: needs {} values for {} (a min,max pair per task coordinate: {}), got {}",
            2 * n,
            m.title(),
            super::args::coordinate_names(m),
            w.len()
        ))),
    }
}

/// The unit of `m` over the mechanism's measured part.
pub(super) fn m_unit(m: &dyn Mechanism) -> &str {
    m.measured_part()
        .map_or(m.volume_unit(), |p| p.unit.as_str())
}

/// The JSON's head: the mechanism, its geometry and what `m` is. A
/// mechanism whose task rows mix units names the part `m` measures; one
/// with one unit names its variant and the polytope.
fn head(m: &dyn Mechanism, polytope: PolytopeKind) -> serde_json::Value {
    let mut v = json!({ "robot": m.id(), "geometry": m.geometry_json() });
    if m.parts().is_empty() {
        design_fields(&mut v, m);
        v["polytope"] = json!(polytope.to_string());
    } else {
        v["index"] = json!(m.measured_part().map_or("volume", |p| p.name.as_str()));
        if polytope != PolytopeKind::Sum {
            v["polytope"] = json!(polytope.to_string());
        }
    }
    v
}

/// The design's fields but its geometry (its variant), into `v`.
pub(super) fn design_fields(v: &mut serde_json::Value, m: &dyn Mechanism) {
    if let serde_json::Value::Object(fields) = m.design().value {
        for (k, f) in fields {
            if k != "geometry" {
                v[k] = f;
            }
        }
    }
}

/// Run `gmi` over the mechanism's poses.
pub(super) fn run(a: &GmiArgs) -> Result<String, Failure> {
    let c = &a.common;
    let base = c.base(a.index.as_deref())?;
    let limits = c.limits(&*base)?;
    let bodies = c.bodies(&*base)?;
    let grid = Counts::for_mechanism(a.grid.as_ref(), &*base, "--grid", 41)?;
    let workspace = workspace(a.workspace.as_ref(), &*base)?;
    let bar = progress_bar(&grid);
    let progress = |done: usize, _: usize| bar.set_position(done as u64);
    let start = web_time::Instant::now();
    let m = c.mechanism(&*base)?;
    let measure = Measure::new(&*m, &limits, c.polytope, Some(&bodies)).map_err(|e| usage(&e))?;
    let g = manipulab_core::analysis::gmi(&*m, &measure, workspace, &grid, &progress)
        .map_err(|e| fail(&e))?;
    let mut v = head(&*m, c.polytope);
    let names: Vec<&str> = m.task().iter().map(|t| t.name.as_str()).collect();
    let over = if names == ["x", "y", "z"] {
        String::new()
    } else {
        format!(" over ({})", names.join(", "))
    };
    let title = format!(
        "{}, {} grid{over}",
        crate::prose::describe(&*m, c.polytope),
        crate::prose::grid(&grid),
    );
    let unit = m_unit(&*m);
    bar.finish_and_clear();
    let wall_ms = start.elapsed().as_secs_f64() * 1e3;
    if c.json {
        v["limits"] = limits_json(&limits);
        v["gmi"] = json!(g.gmi);
        v["samples"] = json!(g.samples);
        v["bodies"] = serde_json::Value::Object(bodies.of(m.body_sizes()));
        v["excluded"] = json!(g.excluded);
        v["excluded_interference"] = json!(g.excluded_interference);
        v["singular"] = json!(g.singular);
        v["grid"] = json!(g.grid);
        v["workspace"] = json!({"min": g.workspace.min, "max": g.workspace.max});
        v["wall_ms"] = json!(wall_ms);
        v["units"] = json!({ "gmi": unit });
        if m.task().iter().any(|t| t.kind == CoordKind::Angular) {
            v["units"]["workspace"] = json!(m.task().iter().map(|t| &t.unit).collect::<Vec<_>>());
        }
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
    let _ = writeln!(
        o,
        "  excluded  {:>12}  (outside the limits of its joints)",
        g.excluded
    );
    let _ = writeln!(
        o,
        "  interfering {:>10}  (two bodies closer than {} m)",
        g.excluded_interference,
        fixed(bodies.margin(), 6)
    );
    let _ = writeln!(o, "  singular  {:>12}", g.singular);
    let _ = writeln!(o, "  wall time {:>12.1}  ms", wall_ms);
    Ok(o)
}

fn progress_bar(grid: &[usize]) -> indicatif::ProgressBar {
    let samples = grid.iter().fold(1usize, |a, &n| a.saturating_mul(n));
    let bar = indicatif::ProgressBar::new(samples as u64);
    if samples < 20_000 {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    bar.set_style(super::output::bar_style("samples"));
    bar.set_message("gmi");
    bar
}
