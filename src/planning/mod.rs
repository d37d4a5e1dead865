//! Optimal trajectory planning for the PU-3RPR (paper sec. 6–8.3).
//!
//! * [`Scenario`]: the desired path, the cost `V = ∫(½|l̇|² + n/m) dt` on
//!   `N` stages, the index used for `m`.
//! * Formulation P ([`NullSpace`]), as printed: the joint-space null-space
//!   term `k_d (I − J_f⁺J_f) ξ` (eq. 6.2, 8.13).
//! * Formulation R ([`Mesh`]), redundancy in the pose: free coordinates on
//!   a meshgrid (Fig. 6a), consistent joint rates; and its one-gain
//!   variant ([`Gain`]) `ṙ = k_d ∂m/∂r`.
//! * [`Planner`]: exact DP, GA-DP and brute force behind one step-wise
//!   interface with [`Progress`] events.
//! * [`PlanSpec`]: a whole setup as one serde value (CLI flags, app panel).
//! * [`worker`]: the request/event protocol of the planner worker and its
//!   driver (a named thread natively, a Web Worker in the browser).
//!
//! No UI dependency: the app's worker, the CLI and the tests drive the
//! same code.

mod problem;
mod solver;
mod spec;
pub mod worker;

pub use problem::{CostParts, Gain, Mesh, MeshGrid, Node, NullSpace, Scenario, Trajectory, Xi};
pub use solver::{Fitness, GaParams, Method, Plan, Planner, Problem, Progress, Rng};
pub use spec::{COORDS, Formulation, PlanSpec, Solvers, Variant};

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
