//! Optimal trajectory planning for the PU-3RPR (paper sec. 6–8.3).
//!
//! The problem:
//! * [`Scenario`]: the desired path, the cost `V = ∫(½|l̇|² + n/m) dt` on
//!   `N` stages, the index used for `m`.
//! * [`Formulation::P`], as printed — the [`NullSpace`] problem: the
//!   joint-space null-space term `k_d (I − J_f⁺J_f) ξ` (eq. 6.2, 8.13).
//! * [`Formulation::R`], redundancy in the pose: free coordinates on a
//!   [`Meshgrid`] (Fig. 6a, [`Variant::Meshgrid`]; evaluated once into a
//!   [`Grid`]) with consistent joint rates, or one [`Gain`]
//!   ([`Variant::Gain`]), `ṙ = k_d ∂m/∂r`.
//! * [`Problem`]: the decision space every solver searches — a genome of
//!   alleles, its [`Fitness`] and its [`Trajectory`].
//!
//! The solvers, argmin-style: the [`Solver`] trait (init / step /
//! terminate) with [`DynamicProgramming`] (Bellman, eq. 6.4),
//! [`GeneticAlgorithm`] (GA-DP, sec. 7; its operators in [`ga`]) and
//! [`BruteForce`]; [`Planner`],
//! the executor, drives one, keeps the best genome, the evaluation count,
//! the clock and the [`Termination`] reason, and reports [`Progress`] to
//! its [`Observer`]s ([`ObserverMode`]).
//!
//! [`PlanSpec`] is a whole setup as one serde value (CLI flags, app panel).
//! The worker that runs plans off the UI thread is [`crate::worker`].
//!
//! No UI dependency: the app's worker, the CLI and the tests drive the
//! same code.

pub mod brute;
pub mod dp;
pub mod ga;
mod meshgrid;
mod observer;
mod planner;
mod problem;
mod scenario;
mod solver;
mod spec;

pub use brute::{BruteForce, ChunkReport};
pub use dp::{DynamicProgramming, StageReport};
pub use ga::{DEFAULT_REFINE, GaParams, GenerationReport, GeneticAlgorithm, GenomeCache, Rng};
pub use meshgrid::{Grid, MAX_GRID_BYTES, MAX_STATES, Meshgrid, NODE_BYTES, Node};
pub use observer::Progress;
pub use observer::{Observer, ObserverMode};
pub use planner::{Plan, Planner};
pub use problem::{Fitness, Gain, NullSpace, Problem, Xi};
pub use scenario::{COORDS, CostParts, Scenario, Trajectory};
pub use solver::{Candidate, Method, RunState, Solver, StepReport, Termination};
pub use spec::{
    Formulation, MAX_GENERATIONS, MAX_POPULATION, MAX_STAGES, PlanSpec, Solvers, Variant,
};

use thiserror::Error;

/// Why a plan cannot be made.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum PlanError {
    /// Bad settings, named in the message.
    #[error("{0}")]
    Input(String),
    /// No trajectory respects the limits.
    #[error("infeasible: {0}")]
    Infeasible(String),
    /// The method does not apply to the formulation.
    #[error("{0}")]
    NotApplicable(String),
    /// Brute force over too many paths.
    #[error("{0}")]
    TooLarge(String),
    /// The run was cancelled.
    #[error("cancelled")]
    Cancelled,
}

impl From<crate::error::InputError> for PlanError {
    fn from(e: crate::error::InputError) -> Self {
        Self::Input(e.to_string())
    }
}

#[cfg(test)]
mod tests;
