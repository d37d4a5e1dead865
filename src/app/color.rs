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

/// The heat maps' colour of an interfering pose: a red-orange outside the
/// viridis scale.
pub const INTERFERENCE: egui::Color32 = egui::Color32::from_rgb(235, 70, 50);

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
    let mut img = egui::ColorImage::filled([w, h], egui::Color32::TRANSPARENT);
    for (k, v) in vals.iter().enumerate().take(w * h) {
        let (ix, iy) = (k % w, k / w);
        img.pixels[ix + (h - 1 - iy) * w] = match v {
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
