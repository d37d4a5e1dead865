//! manipulab's interactive app (egui, eframe, wgpu) over its science core,
//! [`manipulab_core`], whose modules it re-exports so that one path names
//! each thing (`manipulab::polytope::Zonotope`). The command line is the
//! `manipulab-cli` crate; the browser entry is `manipulab-web`. The
//! repository's docs/ARCHITECTURE.md describes the layers.

#[cfg(not(target_arch = "wasm32"))]
pub use manipulab_core::textfile;
pub use manipulab_core::{
    ActuatorGroup, ActuatorKind, Indices, InputError, KinematicsError, Limit, PolytopeKind,
    TaskRow, VelocityModel, analysis, atlas, described, document, error, indices, interference,
    limits, mechanism, name, numfmt, parallel, planning, polytope, pose, robots, vec3, worker,
};

#[cfg(feature = "app")]
pub mod app;
