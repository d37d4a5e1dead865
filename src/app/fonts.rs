//! The fonts: subsets of egui's defaults (Ubuntu Light, Hack) and of DejaVu Sans
//! for the paper's symbols.

/// Add a glyph subset of DejaVu Sans as a fallback font: egui's default
/// fonts lack the paper's symbols (ẋ, θ̇, κ⁻¹). Also sets the style-wide
/// number format of drag values ([`crate::app::format::drag_number`]).
pub fn install_fonts(ctx: &egui::Context) {
    ctx.all_styles_mut(|s| {
        s.number_formatter = egui::style::NumberFormatter::new(crate::app::format::drag_number);
    });
    // egui's default fonts, Ubuntu Light and Hack, as subsets of the glyph
    // ranges the app shows (scripts/subset-fonts), in egui's order: Hack
    // then Ubuntu for monospace text, Ubuntu for the rest.
    let mut fonts = egui::FontDefinitions::empty();
    for (name, bytes) in [
        (
            "Ubuntu-Light",
            &include_bytes!("../../assets/fonts/Ubuntu-Light-subset.ttf")[..],
        ),
        (
            "Hack",
            &include_bytes!("../../assets/fonts/Hack-Regular-subset.ttf")[..],
        ),
    ] {
        fonts.font_data.insert(
            name.into(),
            std::sync::Arc::new(egui::FontData::from_static(bytes)),
        );
    }
    fonts.families.insert(
        egui::FontFamily::Monospace,
        vec!["Hack".into(), "Ubuntu-Light".into()],
    );
    fonts
        .families
        .insert(egui::FontFamily::Proportional, vec!["Ubuntu-Light".into()]);
    fonts.font_data.insert(
        "dejavu-math".into(),
        std::sync::Arc::new(egui::FontData::from_static(include_bytes!(
            "../../assets/fonts/DejaVuSans-math-subset.ttf"
        ))),
    );
    for family in [egui::FontFamily::Proportional, egui::FontFamily::Monospace] {
        fonts
            .families
            .entry(family)
            .or_default()
            .push("dejavu-math".into());
    }
    // egui shapes each run in one font and drops a combining mark that the
    // run's font lacks, so `q̇` in the default font loses its dot. The
    // `marks` family puts a DejaVu subset with q, θ, the digits and the
    // combining dot (U+0307, with its GPOS anchors) first; see [`marked`].
    fonts.font_data.insert(
        "dejavu-marks".into(),
        std::sync::Arc::new(egui::FontData::from_static(include_bytes!(
            "../../assets/fonts/DejaVuSans-marks-subset.ttf"
        ))),
    );
    let mut marks = vec!["dejavu-marks".to_owned()];
    marks.extend(
        fonts
            .families
            .get(&egui::FontFamily::Proportional)
            .cloned()
            .unwrap_or_default(),
    );
    fonts
        .families
        .insert(egui::FontFamily::Name(MARKS.into()), marks);
    ctx.set_fonts(fonts);
}

/// The font family of [`marked`] text.
pub const MARKS: &str = "marks";

/// A label's text, drawn in the [`MARKS`] family when it holds a combining
/// dot (`q̇1`, `θ̇2`) so that the dot shows.
pub fn marked(text: &str) -> egui::RichText {
    let t = egui::RichText::new(text);
    if text.contains('\u{307}') {
        t.family(egui::FontFamily::Name(MARKS.into()))
    } else {
        t
    }
}
