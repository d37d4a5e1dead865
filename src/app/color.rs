//! Colours shared by the panels, the plots and the Concepts view: the
//! palette as egui colours, the heat maps' colour ramp and image (a leaf
//! module: it imports only the scene's palette and the plots' exclusion
//! kinds).

use super::model::Excluded;

/// An RGB triple (the scene's palette) as an egui colour.
pub fn rgb((r, g, b): (u8, u8, u8)) -> egui::Color32 {
    egui::Color32::from_rgb(r, g, b)
}

/// The heat maps' colour ramp at `t ∈ [0, 1]` (clamped).
pub fn colormap(t: f64) -> egui::Color32 {
    // A perceptually ordered ramp (dark blue → teal → yellow), viridis-like.
    const STOPS: [(f64, [u8; 3]); 5] = [
        (0.0, [68, 1, 84]),
        (0.25, [59, 82, 139]),
        (0.5, [33, 145, 140]),
        (0.75, [94, 201, 98]),
        (1.0, [253, 231, 37]),
    ];
    let t = t.clamp(0.0, 1.0);
    for w in STOPS.windows(2) {
        let ((t0, c0), (t1, c1)) = (w[0], w[1]);
        if t <= t1 {
            let f = (t - t0) / (t1 - t0);
            #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
            let mix =
                |a: u8, b: u8| (f64::from(a) + f * (f64::from(b) - f64::from(a))).round() as u8;
            return egui::Color32::from_rgb(
                mix(c0[0], c1[0]),
                mix(c0[1], c1[1]),
                mix(c0[2], c1[2]),
            );
        }
    }
    egui::Color32::from_rgb(253, 231, 37)
}

/// The heat maps' colour of an interfering pose: vermillion, outside the
/// viridis scale under every simulated colour-vision deficiency (the test
/// below); each such cell also carries a cross ([`INTERFERENCE_MARK`]).
pub const INTERFERENCE: egui::Color32 = egui::Color32::from_rgb(213, 94, 0);

/// The cross over an interfering cell of a heat map: interference's cue
/// beside its colour.
pub const INTERFERENCE_MARK: egui::Color32 = egui::Color32::from_rgb(20, 20, 20);

/// A colour-vision deficiency, at full severity.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cvd {
    /// No red cones.
    Protanopia,
    /// No green cones (the commonest: about 1 man in 16 has some form).
    Deuteranopia,
    /// No blue cones.
    Tritanopia,
}

impl Cvd {
    /// All three.
    pub const ALL: [Self; 3] = [Self::Protanopia, Self::Deuteranopia, Self::Tritanopia];

    /// Machado, Oliveira and Fernandes (2009), severity 1: the matrix on
    /// linear RGB.
    fn matrix(self) -> [[f64; 3]; 3] {
        match self {
            Self::Protanopia => [
                [0.152_286, 1.052_583, -0.204_868],
                [0.114_503, 0.786_281, 0.099_216],
                [-0.003_882, -0.048_116, 1.051_998],
            ],
            Self::Deuteranopia => [
                [0.367_322, 0.860_646, -0.227_968],
                [0.280_085, 0.672_501, 0.047_413],
                [-0.011_820, 0.042_940, 0.968_881],
            ],
            Self::Tritanopia => [
                [1.255_528, -0.076_749, -0.178_779],
                [-0.078_411, 0.930_809, 0.147_602],
                [0.004_733, 0.691_367, 0.303_900],
            ],
        }
    }
}

/// An sRGB channel as linear light in `[0, 1]`.
pub(crate) fn linear(v: u8) -> f64 {
    let s = f64::from(v) / 255.0;
    if s <= 0.040_45 {
        s / 12.92
    } else {
        ((s + 0.055) / 1.055).powf(2.4)
    }
}

fn encode(l: f64) -> u8 {
    let l = l.clamp(0.0, 1.0);
    let s = if l <= 0.003_130_8 {
        12.92 * l
    } else {
        1.055 * l.powf(1.0 / 2.4) - 0.055
    };
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let v = (s * 255.0).round() as u8;
    v
}

/// `c` as seen with `cvd` (alpha kept): for the palette's test and the
/// simulated screenshots (`examples/cvd.rs`).
pub fn simulate(c: egui::Color32, cvd: Cvd) -> egui::Color32 {
    let l = [linear(c.r()), linear(c.g()), linear(c.b())];
    let m = cvd.matrix();
    let o = m.map(|row| row[0] * l[0] + row[1] * l[1] + row[2] * l[2]);
    egui::Color32::from_rgba_premultiplied(encode(o[0]), encode(o[1]), encode(o[2]), c.a())
}

/// CIELAB (D65) of an sRGB colour.
fn lab(c: egui::Color32) -> [f64; 3] {
    let [r, g, b] = [linear(c.r()), linear(c.g()), linear(c.b())];
    let x = (0.412_4 * r + 0.357_6 * g + 0.180_5 * b) / 0.950_47;
    let y = 0.212_6 * r + 0.715_2 * g + 0.072_2 * b;
    let z = (0.019_3 * r + 0.119_2 * g + 0.950_5 * b) / 1.088_83;
    let f = |t: f64| {
        if t > 0.008_856 {
            t.cbrt()
        } else {
            7.787 * t + 16.0 / 116.0
        }
    };
    let (fx, fy, fz) = (f(x), f(y), f(z));
    [116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)]
}

/// The CIE 1976 colour difference ΔE*ab of two sRGB colours (about 2.3 is
/// just noticeable; 15 and more reads as another colour at a glance).
pub fn delta_e(a: egui::Color32, b: egui::Color32) -> f64 {
    let (p, q) = (lab(a), lab(b));
    ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
}

/// Whether a heat map over `lo … hi` is coloured on a log scale: where
/// both are positive and `hi` is more than [`LOG_SPAN`] times `lo` (a
/// five-bar's m over 0.1989 … 1228 was one colour on a linear scale but
/// for its largest cells).
pub fn log_scale(lo: f64, hi: f64) -> bool {
    lo > 0.0 && hi.is_finite() && hi > LOG_SPAN * lo
}

/// The span beyond which a heat map's colours are logarithmic.
pub const LOG_SPAN: f64 = 100.0;

/// A heat map of `w × h` cells, `vals[x + y·w]` (unreachable in grey,
/// interfering in [`INTERFERENCE`]), coloured over the finite range; with that range. Row 0 of the
/// image is the top, the largest y.
pub fn heat_image(
    w: usize,
    h: usize,
    vals: &[Result<f64, Excluded>],
) -> (egui::ColorImage, f64, f64) {
    let (lo, hi) = vals
        .iter()
        .flatten()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let log = log_scale(lo, hi);
    let (l0, l1) = (lo.ln(), hi.ln());
    let mut img = egui::ColorImage::filled([w, h], egui::Color32::TRANSPARENT);
    for (k, v) in vals.iter().enumerate().take(w * h) {
        let (ix, iy) = (k % w, k / w);
        img.pixels[ix + (h - 1 - iy) * w] = match v {
            Ok(v) if log => colormap((v.ln() - l0) / (l1 - l0)),
            Ok(v) if hi > lo => colormap((v - lo) / (hi - lo)),
            Ok(_) => colormap(0.5),
            Err(Excluded::Interference) => INTERFERENCE,
            Err(Excluded::Unreachable) => egui::Color32::from_gray(90).gamma_multiply(0.35),
        };
    }
    (img, lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heat_image_puts_large_y_on_top_and_unreachable_in_grey() {
        // 2 × 2: (x, y) = (0, 0) low, (1, 1) high, (1, 0) unreachable.
        let cells = [Ok(1.0), Err(Excluded::Unreachable), Ok(2.0), Ok(3.0)];
        let (img, lo, hi) = heat_image(2, 2, &cells);
        assert_eq!((lo, hi), (1.0, 3.0));
        assert_eq!(img.pixels[2], colormap(0.0), "(0, 0) is bottom left");
        assert_eq!(img.pixels[1], colormap(1.0), "(1, 1) is top right");
        assert_eq!(img.pixels[0], colormap(0.5));
        assert_ne!(img.pixels[3], colormap(0.0));
        let (img, _, _) = heat_image(1, 1, &[Err(Excluded::Interference)]);
        assert_eq!(
            img.pixels[0], INTERFERENCE,
            "interference has its own colour"
        );
    }

    /// Issue #35, item 7: a span of 6 000 (0.1989 … 1228) is coloured on
    /// a log scale, so that the geometric middle is the map's middle
    /// colour; a span of 10 stays linear.
    #[test]
    fn a_wide_span_is_coloured_on_a_log_scale() {
        let mid = (0.1989_f64 * 1228.0).sqrt();
        let cells = [Ok(0.1989), Ok(mid), Ok(1228.0)];
        let (img, lo, hi) = heat_image(3, 1, &cells);
        assert!(log_scale(lo, hi));
        assert_eq!(img.pixels[0], colormap(0.0));
        assert_eq!(img.pixels[1], colormap(0.5));
        assert_eq!(img.pixels[2], colormap(1.0));
        let (img, lo, hi) = heat_image(3, 1, &[Ok(1.0), Ok(5.5), Ok(10.0)]);
        assert!(!log_scale(lo, hi));
        assert_eq!(img.pixels[1], colormap(0.5));
        assert!(!log_scale(0.0, 1e9) && !log_scale(-1.0, 1e9));
    }

    /// Every pair of colours that must be told apart, at least 15 ΔE
    /// apart with normal vision and under each simulated deficiency: the
    /// groups among themselves and against the polytopes, the mixed, the
    /// consistent polytope and a fault, interference against the mixed
    /// polytope and every step of the heat maps' ramp.
    #[test]
    fn the_palette_stays_distinct_under_colour_blindness() {
        use crate::app::scene::palette;
        let mut named: Vec<(String, egui::Color32)> = (0..4)
            .map(|k| (format!("group {k}"), rgb(palette::group(k))))
            .collect();
        named.push(("mixed".into(), rgb(palette::MIXED)));
        named.push(("consistent".into(), rgb(palette::CONSISTENT)));
        named.push(("fault".into(), rgb(palette::FAULT)));
        let mut pairs = Vec::new();
        for i in 0..named.len() {
            for j in i + 1..named.len() {
                pairs.push((named[i].clone(), named[j].clone()));
            }
        }
        for k in 0..=20 {
            let t = f64::from(k) / 20.0;
            pairs.push((
                ("interference".into(), INTERFERENCE),
                (format!("ramp at {t}"), colormap(t)),
            ));
        }
        pairs.push((("interference".into(), INTERFERENCE), named[4].clone()));
        let mut worst = f64::INFINITY;
        for ((an, a), (bn, b)) in &pairs {
            let normal = delta_e(*a, *b);
            worst = worst.min(normal);
            assert!(normal >= 15.0, "{an} and {bn}: ΔE {normal:.1}");
            for cvd in Cvd::ALL {
                let d = delta_e(simulate(*a, cvd), simulate(*b, cvd));
                worst = worst.min(d);
                assert!(d >= 15.0, "{an} and {bn} under {cvd:?}: ΔE {d:.1}");
            }
        }
        assert!(worst < 40.0, "the test measures something: worst {worst}");
    }

    #[test]
    fn simulation_and_delta_e_match_known_values() {
        // Grey stays grey under every deficiency (the matrices' rows sum
        // to one), white and black stay put.
        for cvd in Cvd::ALL {
            for g in [0, 128, 255] {
                let c = egui::Color32::from_gray(g);
                let s = simulate(c, cvd);
                assert!(delta_e(c, s) < 1.0, "{cvd:?} moved grey {g} to {s:?}");
            }
        }
        // Pure red and green, told apart easily, nearly merge for a
        // deuteranope (in brightness they stay apart).
        let (r, g) = (
            egui::Color32::from_rgb(200, 40, 40),
            egui::Color32::from_rgb(60, 150, 40),
        );
        assert!(delta_e(r, g) > 70.0);
        let d = delta_e(
            simulate(r, Cvd::Deuteranopia),
            simulate(g, Cvd::Deuteranopia),
        );
        assert!(d < 25.0, "{d}");
        // Lab of white is L = 100.
        assert!((lab(egui::Color32::WHITE)[0] - 100.0).abs() < 0.01);
        assert!(lab(egui::Color32::BLACK)[0].abs() < 1e-9);
    }

    #[test]
    fn colormap_endpoints() {
        assert_eq!(colormap(0.0), egui::Color32::from_rgb(68, 1, 84));
        assert_eq!(colormap(1.0), egui::Color32::from_rgb(253, 231, 37));
        assert_eq!(
            colormap(f64::NAN.max(2.0)),
            egui::Color32::from_rgb(253, 231, 37)
        );
    }
}
