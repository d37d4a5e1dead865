//! The [`Solver`] trait: what DP ([`super::dp`]), GA-DP ([`super::ga`])
//! and brute force ([`super::brute`]) have in common, in the spirit of
//! argmin's `Solver` (`init` / `next_iter` / `terminate`).
//!
//! A solver does a bounded piece of work per [`step`](Solver::step) — one
//! DP stage, one GA generation, one chunk of brute-force genomes — and
//! hands back a [`StepReport`]; the executor ([`super::Planner`]) owns the
//! problem, keeps the best [`Candidate`], counts evaluations, keeps the
//! clock and asks the solver after every step whether to stop
//! ([`terminate`](Solver::terminate)). So a thread, a Web Worker or a
//! frame-budgeted loop can drive any solver alike.

use serde::{Deserialize, Serialize};

use super::PlanError;
use super::problem::{Fitness, Problem};

/// Which solver.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Exact dynamic programming on the meshgrid (formulation R; Bellman,
    /// eq. 6.4).
    Dp,
    /// GA-DP: a genetic algorithm over paths or `k_d` genes (sec. 7).
    Ga,
    /// Every genome, for tiny problems (at most 10⁶).
    Brute,
}

impl std::str::FromStr for Method {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "dp" => Ok(Self::Dp),
            "ga" => Ok(Self::Ga),
            "brute" => Ok(Self::Brute),
            _ => Err(format!("unknown method '{s}' (expected dp, ga or brute)")),
        }
    }
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Dp => "dp",
            Self::Ga => "ga",
            Self::Brute => "brute",
        })
    }
}

/// Why a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Termination {
    /// The solver proved its answer optimal on the decision space: DP after
    /// its last stage, brute force after the last genome.
    Converged,
    /// GA-DP: no better genome for `stall` generations.
    Stalled,
    /// GA-DP: the generation limit was reached.
    Limit,
    /// Cancelled before the end.
    Cancelled,
    /// No feasible genome exists: DP found no reachable state at some
    /// stage, or brute force tried every genome and none was feasible.
    Infeasible,
}

impl std::fmt::Display for Termination {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Converged => "converged",
            Self::Stalled => "stalled",
            Self::Limit => "limit",
            Self::Cancelled => "cancelled",
            Self::Infeasible => "infeasible",
        })
    }
}

/// A genome and its fitness.
#[derive(Clone, Debug, PartialEq)]
pub struct Candidate {
    /// Its fitness.
    pub fitness: Fitness,
    /// The genome ([`Problem::genes`] alleles).
    pub genome: Vec<u16>,
}

/// The executor's bookkeeping, which a solver may read (argmin's
/// `IterState`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunState {
    /// Steps taken, including the one just reported.
    pub step: usize,
    /// The best complete genome so far.
    pub best: Option<Candidate>,
    /// The step at which [`best`](Self::best) last improved (0: never).
    pub best_step: usize,
    /// Evaluations so far (see [`super::Plan::evaluations`]).
    pub evaluations: u64,
}

/// What one step did.
#[derive(Clone, Debug, PartialEq)]
pub struct StepReport {
    /// Mean `V` of this step's feasible population members, stage states or
    /// chunk genomes (+∞ when there are none).
    pub mean: f64,
    /// Worst such `V` (+∞ when there are none).
    pub worst: f64,
    /// Evaluations made in this step (objective evaluations for GA-DP and
    /// brute force, transition evaluations for DP).
    pub evaluations: u64,
    /// A complete genome for the executor to compare with its best (GA-DP:
    /// the generation's best; brute force: the chunk's; DP: the optimum,
    /// after the last stage).
    pub candidate: Option<Candidate>,
    /// DP: the best partial path of the stage just solved, reported in
    /// [`super::Progress`] instead of the best complete genome.
    pub partial: Option<Candidate>,
}

/// A step-wise solver over a [`Problem`]'s genome.
///
/// The executor calls [`init`](Self::init) once, then [`step`](Self::step)
/// and [`terminate`](Self::terminate) in turn until `terminate` gives a
/// reason. A solver is deterministic: the same problem and parameters give
/// the same steps.
pub trait Solver: Send {
    /// Which method this is.
    fn method(&self) -> Method;

    /// Check that the solver applies to `problem` and set up its state.
    ///
    /// # Errors
    /// The method does not apply (DP without a meshgrid), the problem is
    /// too large (brute force beyond 10⁶ genomes), or bad parameters.
    fn init(&mut self, problem: &Problem) -> Result<(), PlanError>;

    /// Steps expected in all (GA-DP may stop earlier on stall). Valid after
    /// [`init`](Self::init).
    fn steps(&self) -> usize;

    /// One bounded piece of work. `state` is the executor's state before
    /// this step's report is applied (its `step` already counts this step).
    fn step(&mut self, problem: &Problem, state: &RunState) -> StepReport;

    /// Whether to stop, after the executor has applied the step's report.
    fn terminate(&self, state: &RunState) -> Option<Termination>;

    /// Which variant of the method ran on `problem`, in words, when the
    /// method has variants (GA-DP: memetic or the paper's plain GA).
    fn variant(&self, _problem: &Problem) -> Option<String> {
        None
    }
}

/// Mean and worst `V` of the feasible members (+∞ when there are none).
pub(super) fn feasible_stats<'a>(it: impl Iterator<Item = &'a Fitness>) -> (f64, f64) {
    let (mut sum, mut worst, mut n) = (0.0, f64::NEG_INFINITY, 0usize);
    for f in it.filter(|f| f.infeasible == 0) {
        sum += f.cost;
        worst = worst.max(f.cost);
        n += 1;
    }
    if n == 0 {
        (f64::INFINITY, f64::INFINITY)
    } else {
        (sum / n as f64, worst)
    }
}
