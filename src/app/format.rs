//! Number formatting for the readouts, plots and tooltips (a leaf module:
//! it imports nothing of the app).

/// A number with four significant digits (fixed for ordinary magnitudes).
pub fn num(v: f64) -> String {
    if !v.is_finite() {
        return "—".into();
    }
    let a = v.abs();
    if a == 0.0 {
        "0".into()
    } else if (1e-3..1e4).contains(&a) {
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let digits = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
        format!("{v:.digits$}")
    } else {
        format!("{v:.3e}")
    }
}

/// A point's coordinates with one number of decimals: four significant
/// digits of the largest, less the trailing zeros they all share
/// ("(0.02, -0.01, 0.66)", not "(0.02000, -0.01000, 0.6600)"); each as
/// [`num`] when the largest is beyond 1e-3 … 1e4 or one is not finite.
pub fn coords(v: &[f64]) -> String {
    let big = v.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let each = || v.iter().map(|&x| num(x)).collect::<Vec<_>>().join(", ");
    if v.iter().any(|x| !x.is_finite()) || !(big == 0.0 || (1e-3..1e4).contains(&big)) {
        return format!("({})", each());
    }
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let mut digits = if big == 0.0 {
        1
    } else {
        (3 - big.log10().floor() as i32).clamp(0, 6) as usize
    };
    let text = |d: usize| -> Vec<String> {
        v.iter()
            .map(|x| {
                let t = format!("{x:.d$}");
                // No "-0.00".
                if t.trim_start_matches('-')
                    .chars()
                    .all(|c| c == '0' || c == '.')
                {
                    t.trim_start_matches('-').to_owned()
                } else {
                    t
                }
            })
            .collect()
    };
    while digits > 1 && text(digits).iter().all(|t| t.ends_with('0')) {
        digits -= 1;
    }
    format!("({})", text(digits).join(", "))
}

/// A small error (a tracking error, a residual): "0" when it is none,
/// else two significant digits in scientific notation ("3.2e-16").
pub fn small(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else {
        format!("{v:.1e}")
    }
}

/// The text of every drag value and slider (egui's style-wide number
/// formatter): egui's own within `1e-4 ≤ |v| < 1e6`, scientific notation
/// with four significant digits beyond, so a limit of 1e150 loaded from a
/// file is "1.000e150", not 151 digits that widen the panel.
pub fn drag_number(v: f64, decimals: std::ops::RangeInclusive<usize>) -> String {
    let a = v.abs();
    if v.is_finite() && a != 0.0 && !(1e-4..1e6).contains(&a) {
        format!("{v:.3e}")
    } else {
        egui::emath::format_with_decimals_in_range(v, decimals)
    }
}

/// A count with its thousands apart: `65 536`.
pub fn count(n: usize) -> String {
    let digits = n.to_string();
    let mut out = String::with_capacity(digits.len() + digits.len() / 3);
    for (k, c) in digits.chars().enumerate() {
        if k > 0 && (digits.len() - k).is_multiple_of(3) {
            out.push(' ');
        }
        out.push(c);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coordinates_share_their_decimals() {
        assert_eq!(coords(&[0.02, -0.01, 0.66]), "(0.02, -0.01, 0.66)");
        assert_eq!(coords(&[0.0, 0.0, 0.5]), "(0.0, 0.0, 0.5)");
        assert_eq!(coords(&[0.0, 0.0, 0.0]), "(0.0, 0.0, 0.0)");
        assert_eq!(coords(&[0.1234, -1e-9, 0.5]), "(0.1234, 0.0000, 0.5000)");
        assert_eq!(coords(&[12.5, 0.25, 1.0]), "(12.50, 0.25, 1.00)");
        assert_eq!(coords(&[1e-5, 0.0]), "(1.000e-5, 0)");
        assert_eq!(coords(&[f64::NAN, 1.0]), "(—, 1.000)");
        assert_eq!(small(0.0), "0");
        assert_eq!(small(3.21e-16), "3.2e-16");
    }

    #[test]
    fn counts_keep_their_thousands_apart() {
        assert_eq!(count(0), "0");
        assert_eq!(count(999), "999");
        assert_eq!(count(65_536), "65 536");
        assert_eq!(count(1_822_457), "1 822 457");
    }

    #[test]
    fn drag_values_of_absurd_size_stay_short() {
        assert_eq!(drag_number(0.25, 0..=4), "0.25");
        assert_eq!(drag_number(-1e150, 0..=4), "-1.000e150");
        assert_eq!(drag_number(1.5e-7, 0..=4), "1.500e-7");
        assert_eq!(drag_number(0.0, 0..=4), "0");
        assert!(drag_number(f64::MAX, 0..=6).len() < 12);
    }

    #[test]
    fn numbers_format_with_four_significant_digits() {
        assert_eq!(num(2.673_41), "2.673");
        assert_eq!(num(0.128_39), "0.1284");
        assert_eq!(num(16.62), "16.62");
        assert_eq!(num(0.0), "0");
        assert_eq!(num(f64::NAN), "—");
        assert_eq!(num(1.5e-5), "1.500e-5");
    }
}
