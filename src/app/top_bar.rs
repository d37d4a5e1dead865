//! The top bar: the modes, Reset, the theme and the frame time.

use super::{ManipulabApp, Mode};

pub(crate) fn top_bar(app: &mut ManipulabApp, ui: &mut egui::Ui) {
    let narrow = app.is_narrow();
    // A narrow window wraps the bar onto more lines, and opens the side
    // panels as drawers from it.
    ui.horizontal_wrapped(|ui| {
        ui.heading("manipulab");
        if !narrow {
            ui.label("mixed prismatic/revolute velocity performance");
        }
        ui.separator();
        if app.is_short() && app.state.mode != Mode::Concepts {
            let r = ui
                .toggle_value(&mut app.runtime.layout.plots_shown, "Plots")
                .on_hover_text("the plots in the views' place (a short window)");
            app.runtime.harness.landmarks.insert("Plots toggle".into(), r.rect);
        }
        if narrow {
            for (k, label, name) in [
                (0, "Controls", "Controls drawer"),
                (1, "Readouts", "Readouts drawer"),
            ] {
                let r = ui.toggle_value(&mut app.runtime.layout.drawers[k], label);
                app.runtime.harness.landmarks.insert(name.into(), r.rect);
            }
            ui.separator();
        }
        let concepts = ui
            .selectable_value(&mut app.state.mode, Mode::Concepts, "Concepts")
            .on_hover_text("The paper's planar examples (sec. 3, Fig. 1–2): why the ∞-norm, and the mixed polygon");
        app.runtime.harness.landmarks.insert("Concepts".into(), concepts.rect);
        let explore = ui
            .selectable_value(&mut app.state.mode, Mode::Explore, "Explore")
            .on_hover_text("Both mechanisms, their velocity polytopes and indices");
        app.runtime.harness.landmarks.insert("Explore".into(), explore.rect);
        let plan = ui
            .selectable_value(&mut app.state.mode, Mode::Plan, "Plan trajectory")
            .on_hover_text("The PU-3RPR's optimal path by DP and GA-DP (sec. 8.3)");
        app.runtime.harness.landmarks.insert("Plan trajectory".into(), plan.rect);
        ui.separator();
        app.tour_menu(ui);
        if ui
            .button("Reset to defaults")
            .on_hover_text("Restore all settings and both cameras")
            .clicked()
        {
            app.reset();
        }
        let keys = ui
            .button("Keys")
            .on_hover_text("the keyboard's keys, and motion (F1)");
        app.runtime.harness.landmarks.insert("Keys".into(), keys.rect);
        if keys.clicked() {
            app.runtime.presenter.help_open = !app.runtime.presenter.help_open;
        }
        let mut right = |ui: &mut egui::Ui| {
            let scale = ui
                .add(
                    egui::DragValue::new(&mut app.state.ui_scale.0)
                        .range(super::UiScale::RANGE)
                        .speed(0.01)
                        .fixed_decimals(2)
                        .prefix("UI scale ")
                        .suffix("×"),
                )
                .on_hover_text("the size of everything, for a projector (also Ctrl +, Ctrl −, Ctrl 0)");
            app.runtime.harness.landmarks.insert("UI scale".into(), scale.rect);
            let dark = ui.visuals().dark_mode;
            let theme = ui
                .button(if dark { "Light theme" } else { "Dark theme" })
                .on_hover_text("kept in the state, as the UI scale");
            app.runtime.harness.landmarks.insert("theme".into(), theme.rect);
            if theme.clicked() {
                app.state.theme = if dark {
                    super::Theme::Light
                } else {
                    super::Theme::Dark
                };
            }
            if let Some(ms) = app.runtime.harness.stats.median_ms()
                && !app.runtime.harness.stable_text
            {
                ui.add(
                    egui::Label::new(
                        egui::RichText::new(format!("CPU {ms:.1} ms/frame (median)")).weak(),
                    )
                    .wrap_mode(egui::TextWrapMode::Extend),
                );
            }
        };
        if narrow {
            ui.separator();
            right(ui);
        } else {
            // At the right edge, laid out left to right so that Tab goes
            // through it in reading order (a right-to-left layout made
            // egui's focus order right to left): the space before it is
            // corrected each frame by how far its last widget ended from
            // the row's end, and dropped when the group wrapped.
            let room = app.runtime.layout.right_room;
            let row_top = ui.cursor().min.y;
            let target = ui.max_rect().right();
            if room > 0.0 {
                ui.add_space(room);
            }
            let group = ui.horizontal(|ui| {
                right(ui);
                ui.cursor().min.x - ui.spacing().item_spacing.x
            });
            let next = if group.response.rect.min.y > row_top + 1.0 {
                0.0
            } else {
                (room + target - group.inner).max(0.0)
            };
            app.runtime.layout.right_room = next;
            // A change of a few points (the frame time's digits) waits for
            // the next frame, so that the digits never keep the app painting.
            if (next - room).abs() > 8.0 {
                ui.ctx().request_repaint();
            }
        }
    });
}
