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

#[cfg(test)]
mod tests {
    use super::*;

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
