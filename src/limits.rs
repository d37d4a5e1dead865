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
}
