//! What every plan shares (paper sec. 6.3, 8.3): the [`Scenario`] (the
//! robot, its limits, the stages, the weight and the index), the cost's
//! parts and the [`Trajectory`] a plan yields. Below the formulations
//! (`problem.rs`, `meshgrid.rs`) and the solvers, which all take it.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use super::PlanError;
use crate::error::InputError;
use crate::interference::BodySizes;
use crate::limits::Limit;
use crate::polytope::P3;
use crate::robots::pu3rpr::{Pu3rpr, TaskPart};

/// Names of the pose coordinates (z, α, β), by index.
pub const COORDS: [&str; 3] = ["z", "α", "β"];

/// The common part of every plan: robot, limits, stages, weight, index.
///
/// Cost `V = ∫₀¹ (½|l̇|² + n/m) dt` (sec. 8.3; the paper prints `d²`, it
/// means `ḋ²`), Euler-discretised on `N` equal stages (sec. 6.3):
/// `V ≈ Σ_k (½|l̇_k|² + n/m(x_k)) Δt`, `Δt = 1/N`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Scenario {
    /// The platform.
    pub robot: Pu3rpr,
    /// Joint speed limits `(l̇_1, l̇_2, l̇_3, ḋ)`, m/s.
    pub limits: Vec<Limit>,
    /// Number of stages `N`.
    pub stages: usize,
    /// Weight `n ≥ 0` of the manipulability term.
    pub n: f64,
    /// Which index is `m`: the whole polytope's volume, or a part.
    pub part: TaskPart,
    /// The bodies checked for interference: a pose where two come closer
    /// than the margin is infeasible, like one out of reach.
    #[serde(default)]
    pub bodies: BodySizes,
}

impl Default for Scenario {
    fn default() -> Self {
        let robot = Pu3rpr::default();
        Self {
            limits: robot.default_limits(),
            robot,
            stages: 20,
            n: 0.0,
            part: TaskPart::Volume,
            bodies: BodySizes::default(),
        }
    }
}

/// Cost parts of a trajectory.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CostParts {
    /// `∫ ½|l̇|² dt`, m²/s.
    pub kinetic: f64,
    /// `∫ n/m dt`.
    pub manipulability: f64,
}

impl CostParts {
    /// `V`.
    pub fn total(&self) -> f64 {
        self.kinetic + self.manipulability
    }
}

impl Scenario {
    /// Check the numbers: at least one stage, `n` finite and ≥ 0, four
    /// valid limits.
    pub fn validate(&self) -> Result<(), PlanError> {
        if self.stages == 0 {
            return Err(PlanError::Input("stages must be at least 1, got 0".into()));
        }
        if !self.n.is_finite() || self.n < 0.0 {
            return Err(PlanError::Input(format!(
                "n must be a finite number ≥ 0, got {}",
                self.n
            )));
        }
        if self.limits.len() != 4 {
            return Err(InputError::WrongLength {
                what: "limits",
                expected: 4,
                got: self.limits.len(),
            }
            .into());
        }
        for l in &self.limits {
            l.validate()?;
        }
        self.bodies.validate()?;
        Ok(())
    }

    /// Stage length `Δt = 1/N`, s.
    pub fn dt(&self) -> f64 {
        1.0 / self.stages as f64
    }

    /// Time of node `k`, s.
    pub fn time(&self, k: usize) -> f64 {
        k as f64 * self.dt()
    }

    /// The desired path (sec. 8.3): `z = 0.5 + 0.1 t`, `α = π t/18`, `β = 0`.
    pub fn desired(&self, t: f64) -> P3 {
        [0.5 + 0.1 * t, PI * t / 18.0, 0.0]
    }

    /// `m` at a pose (`None` where the pose is out of reach, interferes or
    /// is singular).
    pub fn manipulability(&self, x: P3) -> Option<f64> {
        self.evaluate(x).ok()
    }

    /// `m` at a pose, or why the pose cannot be a node: out of reach, then
    /// interference, then a singular or unbounded polytope.
    ///
    /// # Errors
    /// The first of those.
    ///
    /// Through the mechanism's one per-pose evaluation
    /// (`Mechanism::volume` over `mechanism::evaluate`): the part `m`
    /// measures is the mechanism's (its rows), as in `gmi`.
    pub fn evaluate(&self, x: P3) -> Result<f64, crate::robots::KinematicsError> {
        use crate::mechanism::{Measure, Mechanism as _};
        let mechanism = crate::robots::pu3rpr::Pu3rprMechanism {
            robot: self.robot.clone(),
            part: self.part,
        };
        // The limits and bodies are checked once, by `validate`, not at
        // each of the planner's nodes (`Measure::new` would list the
        // actuators each time).
        let measure = Measure {
            limits: &self.limits,
            polytope: crate::PolytopeKind::Sum,
            rows: mechanism.measured_part().map(|p| &p.rows[..]),
            bodies: Some(self.bodies.resolve(mechanism.body_sizes())),
        };
        // Its workspace is `()`: a closed form, nothing to keep.
        mechanism.volume(&mut crate::mechanism::Data::new(), &x, &measure)
    }

    /// The stage cost of joint rate `l̇` at a pose with index `m`, or `None`
    /// when `l̇` breaks a speed limit or `m = 0` with `n > 0`.
    pub fn stage_cost(&self, rate: &[f64; 4], m: f64) -> Option<CostParts> {
        for (v, l) in rate.iter().zip(&self.limits) {
            let tol = 1e-12 * (1.0 + l.max.abs().max(l.min.abs()));
            if !v.is_finite() || *v < l.min - tol || *v > l.max + tol {
                return None;
            }
        }
        let dt = self.dt();
        let kinetic = 0.5 * rate.iter().map(|v| v * v).sum::<f64>() * dt;
        let manipulability = if self.n == 0.0 {
            0.0
        } else if m > 0.0 {
            self.n / m * dt
        } else {
            return None;
        };
        Some(CostParts {
            kinetic,
            manipulability,
        })
    }
}

/// The trajectory of a plan, node by node.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Trajectory {
    /// Node times, s.
    pub t: Vec<f64>,
    /// Poses `(z, α, β)`, m and rad.
    pub poses: Vec<P3>,
    /// Joints `(l_1, l_2, l_3, d)`, m.
    pub joints: Vec<[f64; 4]>,
    /// Joint rates of each stage (one fewer than nodes), m/s.
    pub rates: Vec<[f64; 4]>,
    /// `m` at each node (in the unit of the chosen part).
    pub manipulability: Vec<f64>,
    /// Cumulative cost `V` at each node.
    pub cumulative_cost: Vec<f64>,
    /// Cost parts.
    pub cost: CostParts,
    /// Largest |pose − desired| over the nodes, per coordinate (m, rad, rad),
    /// prescribed coordinates only.
    pub tracking_error: P3,
}

impl Trajectory {
    pub(super) fn push_stage(&mut self, rate: [f64; 4], parts: CostParts) {
        self.rates.push(rate);
        self.cost.kinetic += parts.kinetic;
        self.cost.manipulability += parts.manipulability;
        self.cumulative_cost.push(self.cost.total());
    }
}
