//! The leaf error of the science core: malformed numeric input. Every
//! message names the offending value. Each layer above has its own error
//! type that wraps this one (`PolytopeError`, `KinematicsError`,
//! `AnalysisError`, `PlanError`).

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
    /// A value outside the range the model supports.
    #[error("{what} {value:e} is outside the supported range: {range}")]
    OutOfRange {
        /// Which quantity.
        what: &'static str,
        /// The value given.
        value: f64,
        /// The range, in words (with its unit).
        range: &'static str,
    },
    /// A job whose size exceeds its bound.
    #[error("{what} would be {size:e} {unit}, at most {limit:e}")]
    TooLarge {
        /// Which job.
        what: &'static str,
        /// Its size.
        size: f64,
        /// The unit of the size.
        unit: &'static str,
        /// The bound.
        limit: f64,
    },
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
