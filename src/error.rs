//! Error types of the science core. Every message names the offending value.

use thiserror::Error;

/// Malformed numeric input: limits, Jacobians, grids.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum InputError {
    /// A value that must be finite is NaN or infinite.
    #[error("{what} must be finite, got {value}")]
    NonFinite {
        /// Which quantity.
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// A limit whose lower bound exceeds its upper bound.
    #[error("limit min {min} is greater than max {max}")]
    MinAboveMax {
        /// Lower bound given.
        min: f64,
        /// Upper bound given.
        max: f64,
    },
    /// A list of the wrong length.
    #[error("{what} needs {expected} values, got {got}")]
    WrongLength {
        /// Which list.
        what: &'static str,
        /// Required length.
        expected: usize,
        /// Length given.
        got: usize,
    },
    /// Task-space dimension outside 1..=3.
    #[error("task dimension must be 1, 2 or 3, got {0}")]
    Dimension(usize),
    /// A task row index that does not exist.
    #[error("task row {row} does not exist in a {dim}-dimensional polytope")]
    Row {
        /// Row asked for.
        row: usize,
        /// Dimension of the polytope.
        dim: usize,
    },
    /// A grid with a zero count along some axis.
    #[error("grid counts must be at least 1, got {0:?}")]
    EmptyGrid([usize; 3]),
    /// A workspace box with min > max on some axis.
    #[error("workspace axis {axis}: min {min} is greater than max {max}")]
    Workspace {
        /// Axis name.
        axis: char,
        /// Lower bound given.
        min: f64,
        /// Upper bound given.
        max: f64,
    },
}

/// Why a pose cannot be evaluated.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum KinematicsError {
    /// A leg or cable would need a length outside its limits.
    #[error("pose out of reach: {joint} length {length:.4} m is outside [{min}, {max}] m")]
    OutOfReach {
        /// Which joint, e.g. "leg 2".
        joint: String,
        /// Length the pose needs, m.
        length: f64,
        /// Lower limit, m.
        min: f64,
        /// Upper limit, m.
        max: f64,
    },
    /// The inverse Jacobian of an actuator group is singular: the platform
    /// would gain an uncontrolled motion (parallel singularity), so no
    /// bounded velocity polytope exists.
    #[error(
        "singular pose: the {group} inverse Jacobian has |det| = {det:.3e}, the platform is not controllable by that group"
    )]
    Singular {
        /// Actuator group.
        group: &'static str,
        /// Determinant of the group's inverse Jacobian.
        det: f64,
    },
    /// Bad numbers in the pose or geometry.
    #[error(transparent)]
    Input(#[from] InputError),
    /// The polytope at this pose cannot be built.
    #[error(transparent)]
    Polytope(#[from] crate::polytope::PolytopeError),
}
