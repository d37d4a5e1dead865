//! Number formatting of the command line's tables (the app has its own,
//! `app/format.rs`, for widgets): fixed-point
//! for ordinary magnitudes, scientific notation for very large or very
//! small ones, so a volume of 1e27 (m/s)³ or a κ⁻¹ of 1e-12 is printed
//! as a number a reader can see, not as 28 digits or as `0.000000`.

/// Magnitudes at or above this are printed in scientific notation.
pub const LARGE: f64 = 1e6;
/// Non-zero magnitudes below this are printed in scientific notation.
pub const SMALL: f64 = 1e-3;

/// `v` with `decimals` digits after the point when `SMALL ≤ |v| < LARGE`
/// (or `v` is 0), else in scientific notation with the same number of
/// significant digits after the first (`1.234568e7`). Non-finite values,
/// which the core never returns, print as `NaN`, `inf` and `-inf`.
pub fn fixed(v: f64, decimals: usize) -> String {
    let a = v.abs();
    if !v.is_finite() || a == 0.0 || (SMALL..LARGE).contains(&a) {
        format!("{v:.decimals$}")
    } else {
        format!("{v:.decimals$e}")
    }
}

/// `v` in the fewest characters that read back as `v`: Rust's shortest
/// decimal when `SMALL ≤ |v| < LARGE` (or 0), else scientific (`1e150`,
/// `2.5e-10`). For values echoed in messages.
pub fn short(v: f64) -> String {
    let a = v.abs();
    if !v.is_finite() || a == 0.0 || (SMALL..LARGE).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// [`fixed`] right-aligned in `width` characters.
pub fn fixed_width(v: f64, decimals: usize, width: usize) -> String {
    format!("{:>width$}", fixed(v, decimals))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ordinary_numbers_are_fixed_extreme_ones_scientific() {
        assert_eq!(fixed(0.079_698, 6), "0.079698");
        assert_eq!(fixed(0.0, 6), "0.000000");
        assert_eq!(fixed(-12.5, 3), "-12.500");
        assert_eq!(fixed(999_999.0, 1), "999999.0");
        assert_eq!(fixed(2.653_990_738_6e18, 6), "2.653991e18");
        assert_eq!(fixed(-1.5e-7, 3), "-1.500e-7");
        assert_eq!(fixed(1e-300, 2), "1.00e-300");
        assert_eq!(fixed_width(1.0, 2, 6), "  1.00");
        assert_eq!(short(0.9), "0.9");
        assert_eq!(short(1e150), "1e150");
        assert_eq!(short(-2.5e-10), "-2.5e-10");
        // The widest result stays short: no 150-digit numbers.
        assert!(fixed(1e150, 6).len() < 16);
        assert!(fixed(f64::MAX, 6).len() < 16);
    }
}
