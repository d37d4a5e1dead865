//! The mechanisms: geometry, inverse kinematics, Jacobians, velocity models.

mod error;
pub mod pu3rpr;
pub mod rpc3;

pub use error::KinematicsError;

/// Largest |coordinate| of a pose (m for positions, rad for angles): far
/// outside either mechanism's reach, small enough that its squares stay
/// finite (a pose of 1e300 m reported a leg length of `inf`).
pub const MAX_POSE: f64 = 1e3;
