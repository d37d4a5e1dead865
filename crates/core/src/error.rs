//! The leaf error of the science core: malformed numeric input. Every
//! message names the offending value. Each layer above has its own error
//! type that wraps this one (`PolytopeError`, `KinematicsError`,
//! `AnalysisError`, `PlanError`).

use thiserror::Error;

/// Malformed numeric input: limits, Jacobians, grids.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum InputError {
    /// A value that must be finite is NaN or infinite.
    #[error("{what} must be finite, got {value}")]
    NonFinite {
        /// Which quantity.
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// A limit whose lower bound exceeds its upper bound.
    #[error("limit min {min} is greater than max {max}")]
    MinAboveMax {
        /// Lower bound given.
        min: f64,
        /// Upper bound given.
        max: f64,
    },
    /// A list of the wrong length.
    #[error("{what} needs {expected} values, got {got}")]
    WrongLength {
        /// Which list.
        what: &'static str,
        /// Required length.
        expected: usize,
        /// Length given.
        got: usize,
    },
    /// A number of task coordinates outside 1..=6.
    #[error("a mechanism has 1 to 6 task coordinates, got {0}")]
    TaskCount(usize),
    /// A polytope's task dimension beyond the 3-D code's.
    #[error("task dimension must be 1, 2 or 3, got {0}")]
    Dimension(usize),
    /// A task row index that does not exist.
    #[error("task row {row} does not exist in a {dim}-dimensional polytope")]
    Row {
        /// Row asked for.
        row: usize,
        /// Dimension of the polytope.
        dim: usize,
    },
    /// A grid with a zero count along some axis.
    #[error("grid counts must be at least 1, got {0:?}")]
    EmptyGrid(Vec<usize>),
    /// A combination of settings the model does not have, in words.
    #[error("{0}")]
    Unsupported(&'static str),
    /// A mechanism file that cannot be read, in one line (the file, the
    /// line and column or the field, and what is wrong).
    #[error("{0}")]
    File(String),
    /// A parameter name the model does not have.
    #[error("unknown parameter '{name}' (expected one of {known})")]
    UnknownParameter {
        /// The name given (at most 40 characters of it).
        name: String,
        /// The names the model has.
        known: crate::name::Name,
    },
    /// A body size that is not a length in `[0, 1e3]` m (its name is the
    /// mechanism's, so it is owned).
    #[error("{}", size_message(name, *value))]
    Size {
        /// The size's name (at most 40 characters of it).
        name: crate::name::Name,
        /// The value given.
        value: f64,
    },
    /// A value outside the range the model supports.
    #[error("{what} {} is outside the supported range: {range}", crate::numfmt::short(*value))]
    OutOfRange {
        /// Which quantity.
        what: &'static str,
        /// The value given.
        value: f64,
        /// The range, in words (with its unit).
        range: &'static str,
    },
    /// A job whose size exceeds its bound.
    #[error("{what} would be {size:e} {unit}, at most {limit:e}")]
    TooLarge {
        /// Which job.
        what: &'static str,
        /// Its size.
        size: f64,
        /// The unit of the size.
        unit: &'static str,
        /// The bound.
        limit: f64,
    },
    /// A job that would run longer than its bound on the reference
    /// machine ([`crate::mechanism::Cost`]).
    #[error(
        "{what} would take about {} s here ({detail}), at most {limit:.0} s: {hint}",
        crate::numfmt::fixed(*seconds, 1)
    )]
    TooSlow {
        /// Which job.
        what: &'static str,
        /// Its estimated wall time, s.
        seconds: f64,
        /// The bound, s.
        limit: f64,
        /// The estimate's parts, in words.
        detail: String,
        /// What to change, in words.
        hint: &'static str,
    },
    /// A workspace box with min > max on some axis.
    #[error("workspace coordinate {}: min {min} is greater than max {max}", axis + 1)]
    Workspace {
        /// The coordinate's index (from 0).
        axis: usize,
        /// Lower bound given.
        min: f64,
        /// Upper bound given.
        max: f64,
    },
}

/// A bad body size in the words of [`check_length`].
fn size_message(name: &str, value: f64) -> String {
    if value.is_finite() {
        format!(
            "{name} {} is outside the supported range: 0 ≤ length ≤ 1e3 m",
            crate::numfmt::short(value)
        )
    } else {
        format!("{name} must be finite, got {value}")
    }
}

/// `message` as one line of at most `max` characters (`max` ≥ 80): line
/// breaks and tabs become spaces, other control and bidirectional
/// characters are escaped ([`escaped`]), and a longer text
/// keeps its start and end around "… (N characters left out) …", so an
/// argument of 100 KB is not echoed back whole. Every error the command
/// line prints and every loaded-state message goes through it.
pub fn one_line(message: &str, max: usize) -> String {
    let flat = escaped(message);
    let n = flat.chars().count();
    if n <= max {
        return flat;
    }
    let max = max.max(80);
    let tail_len = max / 5;
    let head_len = max - tail_len - 40;
    let head: String = flat.chars().take(head_len).collect();
    let tail: String = flat.chars().skip(n - tail_len).collect();
    format!(
        "{head}… ({} characters left out) …{tail}",
        n - head_len - tail_len
    )
}

/// Whether `c` must not reach a terminal or a label as it is: a control
/// character (C0, DEL, C1: `ESC[2J` clears a screen), a bidirectional
/// override, embedding, isolate or mark (U+202E turns the rest of a line
/// around), a line or paragraph separator (U+2028, U+2029), or a byte
/// order mark / zero-width no-break space.
pub fn is_unprintable(c: char) -> bool {
    c.is_control()
        || matches!(
            c,
            '\u{200e}' | '\u{200f}' | '\u{061c}' | '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}' | '\u{2028}' | '\u{2029}' | '\u{feff}'
        )
}

/// `text` with line breaks and tabs as spaces and every other
/// [`is_unprintable`] character escaped as Rust writes it (`\u{1b}`), so
/// that what a file or an argument holds is shown, never obeyed.
pub fn escaped(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '\n' | '\r' | '\t' => out.push(' '),
            c if is_unprintable(c) => {
                let _ =
                    std::fmt::Write::write_fmt(&mut out, format_args!("\\u{{{:x}}}", u32::from(c)));
            }
            c => out.push(c),
        }
    }
    out
}

/// Largest |coordinate| of a pose (m for positions, rad for angles): far
/// outside either mechanism's reach, small enough that its squares stay
/// finite (a pose of 1e300 m reported a leg length of `inf`).
pub const MAX_POSE: f64 = 1e3;

/// A geometry length (m) checked for the range the model supports:
/// finite, within `(0, MAX_POSE]` (or `[0, MAX_POSE]` when `zero_ok`).
pub fn check_length(what: &'static str, v: f64, zero_ok: bool) -> Result<(), InputError> {
    if !v.is_finite() {
        return Err(InputError::NonFinite { what, value: v });
    }
    let ok = if zero_ok { v >= 0.0 } else { v > 0.0 };
    if !ok || v > MAX_POSE {
        return Err(InputError::OutOfRange {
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

/// A pose of a mechanism with `n` task coordinates: `n` values, each
/// finite and within ±[`MAX_POSE`] (m or rad).
///
/// # Errors
/// A wrong count, or the first coordinate that is not.
pub fn check_pose(pose: &[f64], n: usize) -> Result<(), InputError> {
    if pose.len() != n {
        return Err(InputError::WrongLength {
            what: "pose",
            expected: n,
            got: pose.len(),
        });
    }
    for &v in pose {
        if !v.is_finite() {
            return Err(InputError::NonFinite {
                what: "pose coordinate",
                value: v,
            });
        }
        if v.abs() > MAX_POSE {
            return Err(InputError::OutOfRange {
                what: "pose coordinate",
                value: v,
                range: "|coordinate| ≤ 1e3 (m or rad)",
            });
        }
    }
    Ok(())
}

/// A geometry angle (rad): finite and within ±`MAX_POSE`.
pub fn check_angle(what: &'static str, v: f64) -> Result<(), InputError> {
    if !v.is_finite() {
        return Err(InputError::NonFinite { what, value: v });
    }
    if v.abs() > MAX_POSE {
        return Err(InputError::OutOfRange {
            what,
            value: v,
            range: "|angle| ≤ 1e3 rad",
        });
    }
    Ok(())
}

#[cfg(test)]
mod one_line_tests {
    use super::one_line;

    #[test]
    fn long_messages_keep_their_ends() {
        assert_eq!(one_line("a\nb", 300), "a b");
        let long = format!("start{}end", "x".repeat(10_000));
        let s = one_line(&long, 300);
        assert!(s.starts_with("start") && s.ends_with("end"), "{s}");
        assert!(s.contains("characters left out"));
        assert!(s.chars().count() <= 300, "{}", s.chars().count());
    }
}
