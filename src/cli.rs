//! The command line (DESIGN §6): `manipulab index …`, `manipulab gmi …`.
//!
//! Every bad value is reported on one line that names it, and the process
//! exits non-zero: 2 for a usage error, 1 for a pose or grid that cannot be
//! evaluated.

use std::fmt::Write as _;
use std::str::FromStr;

use clap::{Args, Parser, Subcommand};
use manipulab::analysis::rpc3_gmi;
use manipulab::polytope::Summary;
use manipulab::robots::pu3rpr::Pu3rpr;
use manipulab::robots::rpc3::{Actuation, Rpc3, Workspace};
use manipulab::{Indices, Limit, PolytopeKind};
use serde_json::{Value, json};

/// Velocity performance of parallel robots with mixed prismatic and
/// revolute actuators: the paper's polytope indices next to the
/// conventional ones.
#[derive(Debug, Parser)]
#[command(name = "manipulab", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Indices at one pose: w, κ⁻¹, m, μmin, μmax, ζ, per-group volumes.
    Index(IndexArgs),
    /// Global manipulability index: the mean of m over a workspace grid (eq. 4.6).
    Gmi(GmiArgs),
    /// Optimal trajectory of the PU-3RPR by DP, GA-DP or brute force (sec. 6–8.3).
    Plan(crate::plan::PlanArgs),
    /// Open the desktop app (also what `manipulab` with no arguments does).
    App(AppArgs),
}

#[derive(Debug, Args)]
pub struct AppArgs {
    /// Start from these settings instead of the saved state: a JSON object
    /// of the app's settings (robot, actuation, poses, limits, geometry,
    /// display), or a whole state {"settings": …, "mode": "Plan", "plan": …};
    /// missing fields take their defaults.
    #[arg(long, value_name = "FILE")]
    pub settings: Option<std::path::PathBuf>,
}

#[derive(Debug, Args)]
struct Common {
    /// Mechanism: rpc3 (the 3-RPC of sec. 4) or pu3rpr (the cable platform of sec. 8).
    #[arg(long, default_value = "rpc3")]
    robot: Robot,
    /// Actuated joints of the 3-RPC: prismatic, revolute or mixed (all six).
    #[arg(long, default_value = "mixed")]
    actuation: Actuation,
    /// Speed limits, one per actuator, prismatic first: V for ±V, or MIN:MAX
    /// (m/s for prismatic, rad/s for revolute). Default: 0.25 m/s, 0.5 rad/s
    /// (3-RPC); cables 0.5 m/s and cylinder 0.25 m/s (PU-3RPR, l1, l2, l3, d).
    #[arg(long, value_name = "V1,V2,…", allow_hyphen_values = true)]
    limits: Option<LimitList>,
    /// Polytope: sum (the paper's Minkowski sum) or consistent (the
    /// intersection every actuator can follow; beyond the paper).
    #[arg(long, default_value = "sum")]
    polytope: PolytopeKind,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Args)]
struct IndexArgs {
    #[command(flatten)]
    common: Common,
    /// Pose: platform position X,Y,Z in metres (rpc3), or Z,ALPHA,BETA in
    /// metres and radians (pu3rpr).
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true)]
    pose: Numbers<3>,
}

#[derive(Debug, Args)]
struct GmiArgs {
    #[command(flatten)]
    common: Common,
    /// Grid counts along x, y, z (cell midpoints are sampled).
    #[arg(long, value_name = "NX,NY,NZ", default_value = "41,41,41")]
    grid: Counts,
    /// Workspace box in metres. Default: the paper's, a 0.15 m square
    /// around the axis and z ∈ [0.4, 0.6].
    #[arg(long, value_name = "X0,X1,Y0,Y1,Z0,Z1", allow_hyphen_values = true)]
    workspace: Option<Numbers<6>>,
}

#[derive(Clone, Copy, Debug)]
enum Robot {
    Rpc3,
    Pu3rpr,
}

impl FromStr for Robot {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "rpc3" => Ok(Self::Rpc3),
            "pu3rpr" => Ok(Self::Pu3rpr),
            _ => Err(format!("unknown robot '{s}' (expected rpc3 or pu3rpr)")),
        }
    }
}

fn number(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("'{s}' is not a number"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("'{s}' is not a finite number"))
    }
}

/// Exactly `N` comma-separated finite numbers.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Numbers<const N: usize>(pub(crate) [f64; N]);

impl<const N: usize> FromStr for Numbers<N> {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let parts: Vec<&str> = s.split(',').collect();
        if parts.len() != N {
            return Err(format!(
                "needs {N} comma-separated numbers, got {}",
                parts.len()
            ));
        }
        let mut out = [0.0; N];
        for (o, p) in out.iter_mut().zip(parts) {
            *o = number(p)?;
        }
        Ok(Self(out))
    }
}

/// Three positive integers.
#[derive(Clone, Copy, Debug)]
struct Counts([usize; 3]);

impl FromStr for Counts {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let parts: Vec<&str> = s.split(',').collect();
        if parts.len() != 3 {
            return Err(format!(
                "needs 3 comma-separated counts, got {}",
                parts.len()
            ));
        }
        let mut out = [0; 3];
        for (o, p) in out.iter_mut().zip(parts) {
            *o = p
                .trim()
                .parse()
                .map_err(|_| format!("'{p}' is not a whole number"))?;
            if *o == 0 {
                return Err("grid counts must be at least 1, got 0".to_owned());
            }
        }
        Ok(Self(out))
    }
}

/// Limits: `V` (symmetric ±V) or `MIN:MAX`, comma-separated.
#[derive(Clone, Debug)]
struct LimitList(Vec<Limit>);

impl FromStr for LimitList {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        s.split(',')
            .map(|item| {
                let lim = match item.split_once(':') {
                    Some((lo, hi)) => Limit::new(number(lo)?, number(hi)?),
                    None => {
                        let v = number(item)?;
                        if v < 0.0 {
                            return Err(format!(
                                "limit '{item}' is negative (give V for ±V, or MIN:MAX)"
                            ));
                        }
                        Limit::symmetric(v)
                    }
                };
                lim.map_err(|e| format!("limit '{item}': {e}"))
            })
            .collect::<Result<Vec<_>, _>>()
            .map(Self)
    }
}

/// A failure to report: its one-line message and exit code.
#[derive(Debug)]
pub struct Failure {
    /// One line naming the bad value.
    pub message: String,
    /// Process exit code.
    pub code: i32,
}

pub(crate) fn fail(message: &impl ToString) -> Failure {
    Failure {
        message: message.to_string(),
        code: 1,
    }
}

pub(crate) fn usage(message: &impl ToString) -> Failure {
    Failure {
        message: message.to_string(),
        code: 2,
    }
}

impl Common {
    fn limits(&self) -> Result<Vec<Limit>, Failure> {
        if let Robot::Pu3rpr = self.robot {
            return match &self.limits {
                None => Ok(Pu3rpr::default().default_limits()),
                Some(LimitList(l)) if l.len() == 4 => Ok(l.clone()),
                Some(LimitList(l)) => Err(usage(&format!(
                    "--limits needs 4 values for pu3rpr (l1, l2, l3, d), got {}",
                    l.len()
                ))),
            };
        }
        match &self.limits {
            None => Ok(self.actuation.default_limits()),
            Some(LimitList(l)) if l.len() == self.actuation.count() => Ok(l.clone()),
            Some(LimitList(l)) => Err(usage(&format!(
                "--limits needs {} values for {} actuation (prismatic first), got {}",
                self.actuation.count(),
                self.actuation,
                l.len()
            ))),
        }
    }

    fn rpc3(&self, command: &str) -> Result<Rpc3, Failure> {
        match self.robot {
            Robot::Rpc3 => Ok(Rpc3::default()),
            Robot::Pu3rpr => Err(usage(&format!("{command} supports --robot rpc3 only"))),
        }
    }
}

/// Run the parsed command line; returns what to print on stdout.
impl Cli {
    /// Whether this invocation opens the desktop app (no subcommand, or
    /// `app`), and with which settings file.
    pub fn app(&self) -> Option<Option<&std::path::Path>> {
        match &self.command {
            None => Some(None),
            Some(Command::App(a)) => Some(a.settings.as_deref()),
            Some(_) => None,
        }
    }
}

pub fn run(cli: Cli) -> Result<String, Failure> {
    match cli.command {
        None | Some(Command::App(_)) => Ok(format!(
            "{}\n",
            <Cli as clap::CommandFactory>::command().render_help()
        )),
        Some(Command::Index(a)) => index(&a),
        Some(Command::Gmi(a)) => gmi(&a),
        Some(Command::Plan(a)) => crate::plan::plan(&a),
    }
}

/// The fields every `index --json` carries: conventional and new indices,
/// counts, and the per-group volumes.
fn add_indices_json(v: &mut Value, i: &Indices) {
    let s = &i.summary;
    let fields = json!({
        "yoshikawa": i.yoshikawa,
        "inv_condition": i.inv_condition,
        "volume": s.volume,
        "mu_min": s.mu_min,
        "mu_max": s.mu_max,
        "dexterity": s.dexterity,
        "origin_inside": s.origin_inside,
        "vertices": s.vertices,
        "facets": s.facets,
        "group_volumes": i
            .group_volumes
            .iter()
            .map(|g| (g.name.clone(), json!(g.volume)))
            .collect::<serde_json::Map<_, _>>(),
    });
    if let (Value::Object(dst), Value::Object(src)) = (v, fields) {
        dst.extend(src);
    }
}

pub(crate) fn limits_json(l: &[Limit]) -> Value {
    Value::Array(
        l.iter()
            .map(|l| json!({"min": l.min, "max": l.max}))
            .collect(),
    )
}

fn index(a: &IndexArgs) -> Result<String, Failure> {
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

fn gmi(a: &GmiArgs) -> Result<String, Failure> {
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
    let g = rpc3_gmi(
        &c.rpc3("gmi")?,
        c.actuation,
        &limits,
        c.polytope,
        workspace,
        grid,
        &|done, _| bar.set_position(done as u64),
    )
    .map_err(|e| fail(&e))?;
    bar.finish_and_clear();
    let wall_ms = start.elapsed().as_secs_f64() * 1e3;
    if c.json {
        let v = json!({
            "robot": "rpc3",
            "actuation": c.actuation.to_string(),
            "polytope": c.polytope.to_string(),
            "limits": limits_json(&limits),
            "gmi": g.gmi,
            "samples": g.samples,
            "excluded": g.excluded,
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
        "  GMI       {:>12.6}  (m/s)^3  mean of m, eq. 4.6",
        g.gmi
    );
    let _ = writeln!(o, "  samples   {:>12}", g.samples);
    let _ = writeln!(
        o,
        "  excluded  {:>12}  (outside the leg-length limits)",
        g.excluded
    );
    let _ = writeln!(o, "  singular  {:>12}", g.singular);
    let _ = writeln!(o, "  wall time {:>12.1}  ms", wall_ms);
    Ok(o)
}

fn summary_json(s: &Summary) -> Value {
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
