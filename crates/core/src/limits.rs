//! Actuator speed limits: the box `q̇min ≤ q̇ ≤ q̇max` of one actuator.

use serde::{Deserialize, Serialize};

use crate::error::InputError;

/// The speed interval `[min, max]` of one actuator, in the actuator's own
/// unit (m/s for a prismatic joint, rad/s for a revolute one).
///
/// Symmetric limits (`min = −max`) are the default everywhere; asymmetric
/// ones are allowed and move the zonotope's centre away from the origin.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Limit {
    /// Lowest admissible speed.
    pub min: f64,
    /// Highest admissible speed.
    pub max: f64,
}

/// Largest speed a limit may have, in the actuator's unit per second (m/s
/// or rad/s): far beyond any actuator, and small enough that the polytope's
/// volume (up to `(2·MAX_SPEED·|J|)^d`) and the conventional indices stay
/// finite in `f64`.
pub const MAX_SPEED: f64 = 1e9;

/// Smallest non-zero half-width `(max − min)/2` of a limit (a locked
/// actuator, half-width 0, is allowed): below it the polytope's volume
/// would underflow.
pub const MIN_SPEED: f64 = 1e-12;

impl Limit {
    /// `[−v, v]`, checked: `v` must be finite and non-negative.
    pub fn symmetric(v: f64) -> Result<Self, InputError> {
        Self::new(-v, v)
    }

    /// `[min, max]`, checked: both finite and `min ≤ max`.
    pub fn new(min: f64, max: f64) -> Result<Self, InputError> {
        if !min.is_finite() {
            return Err(InputError::NonFinite {
                what: "limit min",
                value: min,
            });
        }
        if !max.is_finite() {
            return Err(InputError::NonFinite {
                what: "limit max",
                value: max,
            });
        }
        if min > max {
            return Err(InputError::MinAboveMax { min, max });
        }
        const RANGE: &str = "|speed| ≤ 1e9 per second (m/s or rad/s)";
        for (what, value) in [("limit min", min), ("limit max", max)] {
            if value.abs() > MAX_SPEED {
                return Err(InputError::OutOfRange {
                    what,
                    value,
                    range: RANGE,
                });
            }
        }
        let half = 0.5 * (max - min);
        if half > 0.0 && half < MIN_SPEED {
            return Err(InputError::OutOfRange {
                what: "limit half-width (max − min)/2",
                value: half,
                range: "0 (a locked actuator) or ≥ 1e-12 per second",
            });
        }
        Ok(Self { min, max })
    }

    /// Midpoint `(max + min) / 2`: where the zonotope's centre comes from.
    #[inline]
    pub fn mid(&self) -> f64 {
        0.5 * (self.max + self.min)
    }

    /// Half-width `(max − min) / 2`: the length scale of the generator.
    #[inline]
    pub fn half_width(&self) -> f64 {
        0.5 * (self.max - self.min)
    }

    /// The speed at sign `s ∈ {−1, 0, +1}`: `min`, `mid` or `max`.
    #[inline]
    pub fn at_sign(&self, s: i8) -> f64 {
        self.mid() + f64::from(s) * self.half_width()
    }

    /// Re-check a value that may have been built without a constructor
    /// (deserialised, or a struct literal).
    pub fn validate(&self) -> Result<(), InputError> {
        Self::new(self.min, self.max).map(|_| ())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn symmetric_and_asymmetric() {
        let l = Limit::symmetric(0.25).unwrap();
        assert_eq!(
            (l.min, l.max, l.mid(), l.half_width()),
            (-0.25, 0.25, 0.0, 0.25)
        );
        let a = Limit::new(-0.1, 0.3).unwrap();
        assert!((a.mid() - 0.1).abs() < 1e-15);
        assert!((a.half_width() - 0.2).abs() < 1e-15);
        assert!((a.at_sign(1) - 0.3).abs() < 1e-15);
        assert!((a.at_sign(-1) + 0.1).abs() < 1e-15);
    }

    #[test]
    fn bad_limits_are_errors() {
        assert!(Limit::symmetric(-1.0).is_err());
        assert!(Limit::new(1.0, 0.0).is_err());
        assert!(Limit::new(f64::NAN, 0.0).is_err());
        assert!(Limit::new(0.0, f64::INFINITY).is_err());
        let msg = Limit::new(2.0, 1.0).unwrap_err().to_string();
        assert!(msg.contains('2') && msg.contains('1'), "{msg}");
    }

    #[test]
    fn absurd_speeds_are_errors_that_name_the_bound() {
        for (lo, hi) in [(-1e308, 1e308), (0.0, 1e150), (-2e9, 0.0), (0.0, 1e-300)] {
            let msg = Limit::new(lo, hi).unwrap_err().to_string();
            assert!(msg.contains("supported range"), "{msg}");
            assert!(!msg.contains('\n'), "one line: {msg}");
        }
        // The bounds themselves are fine, and so is a locked actuator.
        assert!(Limit::symmetric(MAX_SPEED).is_ok());
        assert!(Limit::new(0.0, 2.0 * MIN_SPEED).is_ok());
        assert!(Limit::symmetric(0.0).is_ok());
        assert!(Limit::new(0.3, 0.3).is_ok());
    }
}
