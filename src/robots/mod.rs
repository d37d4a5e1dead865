//! The mechanisms: geometry, inverse kinematics, Jacobians, velocity models.

mod error;
pub mod pu3rpr;
pub mod rpc3;

pub use error::KinematicsError;

/// The built-in mechanisms, in the order menus list them. A new built-in
/// is its own file in this folder and one line here.
pub const BUILTINS: [crate::mechanism::Builtin; 2] = [rpc3::BUILTIN, pu3rpr::BUILTIN];

/// The built-ins' names, for messages.
pub const BUILTIN_NAMES: &str = "rpc3, pu3rpr";

/// Largest |coordinate| of a pose (m for positions, rad for angles): far
/// outside either mechanism's reach, small enough that its squares stay
/// finite (a pose of 1e300 m reported a leg length of `inf`).
pub const MAX_POSE: f64 = 1e3;

/// A geometry length (m) checked for the range the model supports:
/// finite, within `(0, MAX_POSE]` (or `[0, MAX_POSE]` when `zero_ok`).
pub(crate) fn check_length(
    what: &'static str,
    v: f64,
    zero_ok: bool,
) -> Result<(), crate::InputError> {
    if !v.is_finite() {
        return Err(crate::InputError::NonFinite { what, value: v });
    }
    let ok = if zero_ok { v >= 0.0 } else { v > 0.0 };
    if !ok || v > MAX_POSE {
        return Err(crate::InputError::OutOfRange {
            what,
            value: v,
            range: if zero_ok {
                "0 ≤ length ≤ 1e3 m"
            } else {
                "0 < length ≤ 1e3 m"
            },
        });
    }
    Ok(())
}

/// A geometry angle (rad): finite and within ±`MAX_POSE`.
pub(crate) fn check_angle(what: &'static str, v: f64) -> Result<(), crate::InputError> {
    if !v.is_finite() {
        return Err(crate::InputError::NonFinite { what, value: v });
    }
    if v.abs() > MAX_POSE {
        return Err(crate::InputError::OutOfRange {
            what,
            value: v,
            range: "|angle| ≤ 1e3 rad",
        });
    }
    Ok(())
}
