//! The mechanisms: geometry, inverse kinematics, Jacobians, velocity models.

pub mod rpc3;
