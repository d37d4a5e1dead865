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
