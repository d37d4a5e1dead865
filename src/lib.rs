#![doc = include_str!("../README.md")]

pub mod analysis;
#[cfg(feature = "app")]
pub mod app;
pub mod document;
pub mod error;
pub mod indices;
pub mod limits;
pub mod planning;
pub mod polytope;
pub mod robots;
pub mod worker;

pub use error::InputError;
pub use indices::{ActuatorGroup, ActuatorKind, Indices, PolytopeKind, TaskRow, VelocityModel};
pub use limits::Limit;
pub use robots::KinematicsError;
