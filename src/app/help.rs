//! The window of keys and motion (the top bar's *Keys*, F1): every key
//! the app answers, and the setting that stops what moves on its own.

use super::{ManipulabApp, Motion};

/// The key map, as the window lists it: (keys, what they do).
pub const KEYS: [(&str, &str); 13] = [
    (
        "Tab, Shift+Tab",
        "the next, the previous control (reading order)",
    ),
    (
        "Enter, Space",
        "press the focused button, tick the focused box",
    ),
    (
        "← → (slider), ↓ ↑ (value)",
        "the focused slider or value down, up",
    ),
    ("← → ↑ ↓ (3D view)", "turn the focused 3D view"),
    ("Shift + arrows (3D view)", "pan the focused 3D view"),
    ("+ −, PageUp PageDown (3D view)", "zoom the focused 3D view"),
    ("Home (3D view)", "the 3D view's default camera"),
    (
        "Escape",
        "close this window, the drawers, then leave the tour",
    ),
    ("PageDown →, PageUp ←", "the tour's next, previous step"),
    ("Home, End", "the tour's first, last step"),
    ("F", "full screen"),
    ("F1", "this window"),
    ("Ctrl +, Ctrl −, Ctrl 0", "the UI scale"),
];

/// The window, when open.
pub(super) fn window(app: &mut ManipulabApp, ctx: &egui::Context) {
    let mut open = app.runtime.presenter.help_open;
    if !open {
        return;
    }
    let shown = egui::Window::new("Keys and motion")
        .open(&mut open)
        .collapsible(false)
        .resizable(false)
        .default_pos(ctx.content_rect().center() - egui::vec2(200.0, 180.0))
        .show(ctx, |ui| {
            egui::Grid::new("keys")
                .num_columns(2)
                .striped(true)
                .show(ui, |ui| {
                    for (k, what) in KEYS {
                        ui.strong(k);
                        ui.label(what);
                        ui.end_row();
                    }
                });
            ui.separator();
            ui.horizontal_wrapped(|ui| {
                ui.label("Motion:");
                let sys = if app.runtime.share.host.prefers_reduced_motion() {
                    "as the system asks (reduced)"
                } else {
                    "as the system asks"
                };
                ui.radio_value(&mut app.state.motion, Motion::System, sys);
                ui.radio_value(
                    &mut app.state.motion,
                    Motion::Reduced,
                    "reduced: nothing plays on its own",
                );
                ui.radio_value(&mut app.state.motion, Motion::Full, "full");
            });
        });
    if let Some(r) = shown {
        app.runtime
            .harness
            .landmarks
            .insert("keys window".into(), r.response.rect);
    }
    app.runtime.presenter.help_open = open;
}
