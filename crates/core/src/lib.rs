//! The science core of manipulab: the velocity performance of parallel
//! robots that mix prismatic and revolute actuators, after the paper's
//! mixed manipulability (docs/MODEL.md in the repository).
//!
//! Everything above the polytope layer takes a [`mechanism::Mechanism`]:
//! its task coordinates, geometry parameters, actuators in groups, inverse
//! kinematics with per-group Jacobians, and bodies. The built-ins are the
//! paper's 3-RPC and PU-3RPR ([`robots::BUILTINS`]). One per-pose
//! evaluation ([`mechanism::Measure`]) and one grid integration
//! ([`analysis::integrate`]) serve the indices at a pose, the global
//! manipulability index ([`analysis::gmi`]) and the design atlas
//! ([`atlas`]); [`planning`] plans the PU-3RPR's trajectories (DP and
//! GA-DP) and [`worker`] runs long jobs in bounded steps. No UI, command
//! line or GPU dependency.
//!
//! ```
//! use manipulab_core::analysis::gmi;
//! use manipulab_core::interference::BodySizes;
//! use manipulab_core::mechanism::{Data, Measure, Mechanism};
//! use manipulab_core::robots::rpc3::Rpc3Mechanism;
//! use manipulab_core::PolytopeKind;
//!
//! // The mixed 3-RPC (three prismatic and three revolute actuators).
//! let robot = Rpc3Mechanism::default();
//! let limits = robot.default_limits();
//! let bodies = BodySizes::default();
//! let m = Measure::new(&robot, &limits, PolytopeKind::Sum, Some(&bodies))?;
//!
//! // Manipulability m and dexterity ζ at one pose (eq. 3.4–3.5), in a
//! // workspace that many poses may share ...
//! let mut data = Data::new();
//! let at = robot.summary(&mut data, &[0.0, 0.0, 0.5], &m)?;
//! assert!(at.volume > 0.0 && (0.0..=1.0).contains(&at.dexterity));
//!
//! // ... and their mean over the paper's workspace (eq. 4.6).
//! let g = gmi(&robot, &m, robot.workspace(), &[11, 11, 11], &|_, _| {})?;
//! assert_eq!(g.samples + g.excluded + g.singular + g.excluded_interference, 1331);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod analysis;
pub mod atlas;
pub mod described;
pub mod document;
pub mod error;
pub mod indices;
pub mod interference;
pub mod limits;
pub mod mechanism;
pub mod name;
pub mod numfmt;
pub mod parallel;
pub mod planning;
pub mod polytope;
pub mod pose;
pub mod registry;
pub mod robots;
#[cfg(not(target_arch = "wasm32"))]
pub mod textfile;
pub mod vec3;
pub mod worker;

pub use error::InputError;
pub use indices::{ActuatorGroup, ActuatorKind, Indices, PolytopeKind, TaskRow, VelocityModel};
pub use limits::Limit;
pub use pose::Pose;
pub use robots::KinematicsError;
