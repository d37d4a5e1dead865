//! A pose: one value per task coordinate of a mechanism, 1 to
//! [`MAX_TASK`] of them (a planar five-bar has 2, the paper's robots 3, a
//! Schönflies robot 4, a Gough–Stewart platform 6).
//!
//! [`Pose`] is `Copy` and lives on the stack (no allocation per pose); it
//! reads as a slice (`pose[k]`, `pose.len()`, `&pose[..]`). The
//! mechanism's per-pose entry takes `&[f64]`, so a `[f64; 3]`, a `Pose` or
//! a row of a caller's array all go in as they are.

use std::fmt;
use std::ops::{Deref, DerefMut};

use serde::{Deserialize, Serialize};

use crate::error::InputError;

/// The most task coordinates a mechanism has (a rigid body in space).
pub const MAX_TASK: usize = 6;

/// One value per task coordinate (m or rad), 1 to [`MAX_TASK`] of them.
#[derive(Clone, Copy, PartialEq)]
pub struct Pose {
    len: u8,
    values: [f64; MAX_TASK],
}

impl Pose {
    /// A pose from an array of 1 to [`MAX_TASK`] values (a compile-time
    /// error for a longer one where it is a constant).
    pub const fn of<const N: usize>(a: [f64; N]) -> Self {
        assert!(N >= 1 && N <= MAX_TASK, "a pose has 1 to 6 coordinates");
        let mut values = [0.0; MAX_TASK];
        let mut k = 0;
        while k < N {
            values[k] = a[k];
            k += 1;
        }
        Self {
            len: N as u8,
            values,
        }
    }

    /// A pose from `values`, checked for its length only (1 to
    /// [`MAX_TASK`]; the values are the mechanism's to check).
    ///
    /// # Errors
    /// An empty slice or more than [`MAX_TASK`] values.
    pub fn new(values: &[f64]) -> Result<Self, InputError> {
        if values.is_empty() || values.len() > MAX_TASK {
            return Err(InputError::TaskCount(values.len()));
        }
        let mut v = [0.0; MAX_TASK];
        v[..values.len()].copy_from_slice(values);
        Ok(Self {
            len: values.len() as u8,
            values: v,
        })
    }

    /// `n` values from `f(k)`, `n` clamped to 1..=[`MAX_TASK`].
    pub fn from_fn(n: usize, f: impl FnMut(usize) -> f64) -> Self {
        let n = n.clamp(1, MAX_TASK);
        let mut values = [0.0; MAX_TASK];
        for (v, x) in values[..n].iter_mut().zip((0..n).map(f)) {
            *v = x;
        }
        Self {
            len: n as u8,
            values,
        }
    }

    /// The first three values, zero past the end (the 3D views' point).
    pub fn p3(&self) -> [f64; 3] {
        [self.values[0], self.values[1], self.values[2]]
    }
}

/// A pose of a three-coordinate mechanism as its point: `pose` itself when
/// it has 3 values, else not finite (NaN), which every such mechanism
/// treats as a pose it cannot draw or reach. Its per-pose entry checks the
/// count first ([`crate::error::check_pose`]), so a wrong count is an
/// error in words there and never a number.
pub fn three(pose: &[f64]) -> [f64; 3] {
    match pose {
        &[x, y, z] => [x, y, z],
        _ => [f64::NAN; 3],
    }
}

/// A pose of a three-coordinate mechanism as its point, its count checked
/// (its values are the mechanism's to check, as its closed form does).
///
/// # Errors
/// A pose of other than 3 values.
pub fn three_of(pose: &[f64]) -> Result<[f64; 3], InputError> {
    match pose {
        &[x, y, z] => Ok([x, y, z]),
        _ => Err(InputError::WrongLength {
            what: "pose",
            expected: 3,
            got: pose.len(),
        }),
    }
}

/// Three zeros (the paper's robots' count; a mechanism's own pose comes
/// from its home or its workspace).
impl Default for Pose {
    fn default() -> Self {
        Self::of([0.0; 3])
    }
}

impl Deref for Pose {
    type Target = [f64];
    fn deref(&self) -> &[f64] {
        &self.values[..usize::from(self.len)]
    }
}

impl DerefMut for Pose {
    fn deref_mut(&mut self) -> &mut [f64] {
        &mut self.values[..usize::from(self.len)]
    }
}

impl AsRef<[f64]> for Pose {
    fn as_ref(&self) -> &[f64] {
        self
    }
}

impl<const N: usize> From<[f64; N]> for Pose {
    fn from(a: [f64; N]) -> Self {
        Self::of(a)
    }
}

impl fmt::Debug for Pose {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(&self[..], f)
    }
}

impl Serialize for Pose {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self[..].serialize(s)
    }
}

impl<'de> Deserialize<'de> for Pose {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Seq;
        impl<'de> serde::de::Visitor<'de> for Seq {
            type Value = Pose;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(f, "1 to {MAX_TASK} numbers")
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut a: A) -> Result<Pose, A::Error> {
                let mut values = [0.0; MAX_TASK];
                let mut n = 0;
                // Bounded: one past the most is an error, not read on.
                while let Some(v) = a.next_element::<f64>()? {
                    if n == MAX_TASK {
                        return Err(serde::de::Error::custom(format!(
                            "a pose has at most {MAX_TASK} coordinates"
                        )));
                    }
                    values[n] = v;
                    n += 1;
                }
                if n == 0 {
                    return Err(serde::de::Error::custom("a pose has at least 1 coordinate"));
                }
                Ok(Pose {
                    len: n as u8,
                    values,
                })
            }
        }
        d.deserialize_seq(Seq)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pose_reads_as_its_values() {
        let p = Pose::of([1.0, 2.0]);
        assert_eq!(p.len(), 2);
        assert_eq!(&p[..], &[1.0, 2.0]);
        assert_eq!(p.p3(), [1.0, 2.0, 0.0]);
        assert_eq!(Pose::from([1.0, 2.0]), p);
        assert_eq!(Pose::new(&[1.0, 2.0]).unwrap(), p);
        assert!(Pose::new(&[]).is_err());
        assert!(Pose::new(&[0.0; 7]).is_err());
        assert_eq!(Pose::from_fn(9, |k| k as f64).len(), MAX_TASK);
    }

    #[test]
    fn a_pose_serialises_as_a_list_and_reads_back_bounded() {
        let p = Pose::of([0.5, -1.0, 2.0]);
        let s = serde_json::to_string(&p).unwrap();
        assert_eq!(s, "[0.5,-1.0,2.0]");
        assert_eq!(serde_json::from_str::<Pose>(&s).unwrap(), p);
        assert_eq!(s, serde_json::to_string(&[0.5, -1.0, 2.0]).unwrap());
        for bad in ["[]", "[1,2,3,4,5,6,7]", "{}", "[\"x\"]"] {
            assert!(serde_json::from_str::<Pose>(bad).is_err(), "{bad}");
        }
    }
}
