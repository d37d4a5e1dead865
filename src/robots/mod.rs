//! The mechanisms: geometry, inverse kinematics, Jacobians, velocity models.

mod error;
pub mod pu3rpr;
pub mod rpc3;

pub use error::KinematicsError;
