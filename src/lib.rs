#![doc = include_str!("../README.md")]

pub mod analysis;
#[cfg(feature = "app")]
pub mod app;
pub mod atlas;
#[cfg(not(target_arch = "wasm32"))]
pub mod cli;
pub mod document;
pub mod error;
pub mod indices;
pub mod interference;
pub mod limits;
pub mod mechanism;
pub mod numfmt;
pub mod parallel;
pub mod planning;
pub mod polytope;
pub mod robots;
#[cfg(not(target_arch = "wasm32"))]
pub mod textfile;
pub mod worker;

pub use error::InputError;
pub use indices::{ActuatorGroup, ActuatorKind, Indices, PolytopeKind, TaskRow, VelocityModel};
pub use limits::Limit;
pub use robots::KinematicsError;
