//! The command line (DESIGN §6): `manipulab index …`, `manipulab gmi …`,
//! `manipulab plan …` and `manipulab app`.
//!
//! * `args`: the value parsers and the flags `index` and `gmi` share;
//! * `output`: failures (one line, an exit code) and shared JSON pieces;
//! * one file per subcommand: `index`, `gmi`, `plan`.
//!
//! Every bad value is reported on one line that names it, and the process
//! exits non-zero: 2 for a usage error, 1 for a pose or grid that cannot be
//! evaluated.

mod args;
mod gmi;
mod index;
mod output;
mod plan;

use clap::{Args, Parser, Subcommand};

pub use output::Failure;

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
    Index(index::IndexArgs),
    /// Global manipulability index: the mean of m over a workspace grid (eq. 4.6).
    Gmi(gmi::GmiArgs),
    /// Optimal trajectory of the PU-3RPR by DP, GA-DP or brute force (sec. 6–8.3).
    Plan(plan::PlanArgs),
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

/// Run the parsed command line; returns what to print on stdout.
///
/// # Errors
/// A bad value or a pose that cannot be evaluated, in one line.
pub fn run(cli: Cli) -> Result<String, Failure> {
    match cli.command {
        None | Some(Command::App(_)) => Ok(format!(
            "{}\n",
            <Cli as clap::CommandFactory>::command().render_help()
        )),
        Some(Command::Index(a)) => index::run(&a),
        Some(Command::Gmi(a)) => gmi::run(&a),
        Some(Command::Plan(a)) => plan::run(&a),
    }
}
