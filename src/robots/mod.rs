//! The mechanisms: geometry, inverse kinematics, Jacobians, velocity models.

pub mod pu3rpr;
pub mod rpc3;
