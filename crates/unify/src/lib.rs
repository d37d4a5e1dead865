//! No code: this crate exists for its `Cargo.toml`, which turns on, in every
//! build of the `manipulab` binary, the dependency features that its tests
//! turn on, so that the test and the run builds share their dependencies.
