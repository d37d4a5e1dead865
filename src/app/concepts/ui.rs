//! The Concepts mode's panels: the example's Jacobian blocks and limits
//! (left), its indices with what they say (right), and the figure (centre).

use egui_plot::{
    Arrows, Legend, Line, LineStyle, Plot, PlotPoints, Points, Polygon as PlotPolygon,
};

use super::{ConceptSettings, Example, M2};
use crate::app::color::rgb;
use crate::app::fill;
use crate::app::format::num;
use crate::app::scene::palette;
use crate::limits::Limit;

/// A 2 × 2 block as a grid of drag values, each named `J[r,c]` for screen
/// readers and tests.
fn matrix_editor(ui: &mut egui::Ui, id: &str, name: &str, m: &mut M2) {
    egui::Grid::new(id).num_columns(3).show(ui, |ui| {
        for (r, row) in m.iter_mut().enumerate() {
            ui.label(if r == 0 { name } else { "" });
            for (c, v) in row.iter_mut().enumerate() {
                let cell = format!("{name}[{},{}]", r + 1, c + 1);
                let enabled = ui.is_enabled();
                let r = ui.add(egui::DragValue::new(v).speed(0.01).max_decimals(3));
                let value = *v;
                r.on_hover_text(&cell).widget_info(|| egui::WidgetInfo {
                    label: Some(cell.clone()),
                    ..egui::WidgetInfo::drag_value(enabled, value)
                });
            }
            ui.end_row();
        }
    });
}

fn limits_editor(ui: &mut egui::Ui, names: [&str; 2], unit: &str, lims: &mut [Limit; 2]) {
    egui::Grid::new(names[0]).num_columns(3).show(ui, |ui| {
        for (name, l) in names.iter().zip(lims.iter_mut()) {
            ui.label(crate::app::marked(name));
            let enabled = ui.is_enabled();
            for (end, v) in [("min", &mut l.min), ("max", &mut l.max)] {
                let label = format!("{name} {end}");
                let r = ui.add(
                    egui::DragValue::new(v)
                        .speed(0.01)
                        .prefix(format!("{end} "))
                        .suffix(format!(" {unit}")),
                );
                let value = *v;
                r.widget_info(|| egui::WidgetInfo {
                    label: Some(label.clone()),
                    ..egui::WidgetInfo::drag_value(enabled, value)
                });
            }
            ui.end_row();
        }
    });
}

/// Left panel in the Concepts mode.
pub(crate) fn controls(app: &mut crate::app::ManipulabApp, ui: &mut egui::Ui) {
    let s = &mut app.state.concepts;
    let sweep = &mut app.animation.concepts_sweep;
    ui.heading("Concepts (sec. 3)");
    ui.label(crate::app::marked(
        "A planar task, ẋ = J q̇: why the ∞-norm and the mixed polytope.",
    ));
    ui.horizontal_wrapped(|ui| {
        ui.selectable_value(&mut s.example, Example::Cartesian, "Cartesian robot, J = I");
        ui.selectable_value(&mut s.example, Example::Mixed, "Mixed actuation (eq. 3.4)");
    });
    ui.separator();
    match s.example {
        Example::Cartesian => {
            matrix_editor(ui, "concepts-j", "J", &mut s.j);
            ui.label("Joint speed limits");
            limits_editor(ui, ["q̇1", "q̇2"], "m/s", &mut s.limits);
        }
        Example::Mixed => {
            matrix_editor(ui, "concepts-jq", "J_q", &mut s.jq);
            limits_editor(ui, ["q̇1", "q̇2"], "m/s", &mut s.q_limits);
            matrix_editor(ui, "concepts-jt", "J_θ", &mut s.jtheta);
            limits_editor(ui, ["θ̇1", "θ̇2"], "rad/s", &mut s.theta_limits);
            ui.separator();
            ui.checkbox(
                &mut s.sweep,
                "sweep: slide the rotary polygon around the linear one",
            );
            if s.sweep {
                ui.horizontal(|ui| {
                    ui.checkbox(&mut sweep.playing, "play");
                    ui.add(egui::Slider::new(&mut sweep.phase, 0.0..=1.0).text("phase"));
                });
            }
        }
    }
    ui.separator();
    if ui.button("Reset the example").clicked() {
        let example = s.example;
        *s = ConceptSettings {
            example,
            ..ConceptSettings::default()
        };
    }
}

/// Right panel in the Concepts mode: the indices, with what they say.
pub(crate) fn readouts(app: &mut crate::app::ManipulabApp, ui: &mut egui::Ui) {
    let s = &app.state.concepts;
    ui.heading("Indices");
    let f = match app.derived.figure(s, app.animation.concepts_sweep.phase) {
        Ok(f) => f,
        Err(e) => {
            ui.colored_label(ui.visuals().error_fg_color, format!("⚠ {e}"));
            return;
        }
    };
    let i = &f.indices;
    let sm = &i.summary;
    let polytope = match s.example {
        Example::Cartesian => "∞-norm polygon (eq. 3.1–3.3)",
        Example::Mixed => "Mixed polygon (eq. 3.4–3.5)",
    };
    ui.strong(polytope);
    ui.label(format!("m = {} (m/s)² (area)", num(sm.volume)));
    ui.label(format!("μmin = {} m/s", num(sm.mu_min)));
    ui.label(format!("μmax = {} m/s", num(sm.mu_max)));
    let dex = match s.example {
        Example::Cartesian => "ι",
        Example::Mixed => "ζ",
    };
    ui.label(format!("{dex} = μmin/μmax = {}", num(sm.dexterity)));
    if !sm.origin_inside {
        ui.weak("The origin is on the boundary: some direction cannot be moved in at all.");
    }
    if s.example == Example::Mixed {
        for gv in &i.group_volumes {
            ui.label(format!("{}: area {} (m/s)²", gv.name, num(gv.volume)));
        }
    }
    ui.add_space(6.0);
    ui.strong("2-norm ellipse (eq. 2.1, 2.3)");
    ui.label(format!("w = {}", num(i.yoshikawa)));
    ui.label(format!("κ⁻¹ = {}", num(i.inv_condition)));
    let isotropic = (i.inv_condition - 1.0).abs() < 1e-9;
    ui.add_space(6.0);
    let note = match s.example {
        Example::Cartesian if isotropic => format!(
            "The ellipse is a circle, so κ⁻¹ = 1 calls the robot isotropic. But the joints \
             move independently (∞-norm): the end effector reaches μmax = {} m/s along a \
             diagonal and only μmin = {} m/s along an axis, ι = {}.",
            num(sm.mu_max),
            num(sm.mu_min),
            num(sm.dexterity)
        ),
        Example::Cartesian => "κ⁻¹ and ι disagree: the ellipse assumes the joint speeds share one \
                               2-norm budget; the polygon lets each joint run at its own limit."
            .to_owned(),
        Example::Mixed => "J = [J_q J_θ] mixes m/s and rad/s, so its ellipse (and w, κ⁻¹) depends \
                           on the choice of units. Each group's polygon has one unit; their \
                           Minkowski sum, the rotary polygon slid around the linear one, is the \
                           set of reachable velocities: its area is m, and ζ compares its nearest \
                           and farthest boundary points."
            .to_owned(),
    };
    ui.label(note);
    if s.example == Example::Cartesian && isotropic {
        ui.weak("isotropic by the 2-norm, not by the ∞-norm");
    }
}

/// The central plot: polygons, ellipse, the μmin and μmax circles, sweep.
pub(crate) fn view(app: &mut crate::app::ManipulabApp, ui: &mut egui::Ui) {
    let s = &app.state.concepts;
    let Ok(f) = app.derived.figure(s, app.animation.concepts_sweep.phase) else {
        ui.centered_and_justified(|ui| ui.weak("no figure for these settings"));
        return;
    };
    let closed = |p: &[[f64; 2]]| {
        let mut v = p.to_vec();
        if let Some(first) = p.first() {
            v.push(*first);
        }
        v
    };
    let circle = |r: f64| -> Vec<[f64; 2]> {
        (0..=96)
            .map(|k| {
                let t = std::f64::consts::TAU * f64::from(k) / 96.0;
                [r * t.cos(), r * t.sin()]
            })
            .collect()
    };
    let sm = f.indices.summary;
    let fg = ui.visuals().strong_text_color();
    let shown = fill::show_plot(
        ui,
        app.runtime.device.gpu.as_ref().map(|g| &g.fills),
        Plot::new("concepts")
            .data_aspect(1.0)
            .legend(Legend::default())
            .custom_x_axes(vec![fill::x_axis("ẋ1 / (m/s)")])
            .custom_y_axes(vec![fill::y_axis("ẋ2 / (m/s)")])
            .allow_scroll(false),
        |p| {
            let whole = match s.example {
                Example::Cartesian => "∞-norm polygon",
                Example::Mixed => "mixed polygon",
            };
            p.polygon(
                PlotPolygon::new(whole, PlotPoints::from(f.polygon.clone()))
                    .fill_color(rgb(palette::MIXED).gamma_multiply(0.25))
                    .stroke(egui::Stroke::new(2.0, rgb(palette::MIXED))),
            );
            if s.example == Example::Mixed {
                for (k, (name, poly)) in f.groups.iter().enumerate() {
                    let c = rgb(palette::group(k));
                    p.polygon(
                        PlotPolygon::new(format!("{name} group"), PlotPoints::from(poly.clone()))
                            .fill_color(c.gamma_multiply(0.3))
                            .stroke(egui::Stroke::new(1.5, c)),
                    );
                }
                if let Some((c, poly, trail)) = &f.sweep {
                    let blue = rgb(palette::group(1));
                    for (k, t) in trail.iter().enumerate() {
                        #[allow(clippy::cast_precision_loss)]
                        let fade = 0.5 * (1.0 - k as f32 / trail.len() as f32);
                        p.line(
                            Line::new("sweep", PlotPoints::from(closed(t)))
                                .color(blue.gamma_multiply(fade))
                                .width(1.0),
                        );
                    }
                    p.polygon(
                        PlotPolygon::new("sweep", PlotPoints::from(poly.clone()))
                            .fill_color(blue.gamma_multiply(0.45))
                            .stroke(egui::Stroke::new(2.0, blue)),
                    );
                    p.points(Points::new("sweep", vec![*c]).radius(4.0).color(blue));
                }
            }
            p.line(
                Line::new("2-norm ellipse", PlotPoints::from(closed(&f.ellipse)))
                    .color(rgb(palette::ELLIPSOID))
                    .width(2.0),
            );
            for (name, r) in [("μmin", sm.mu_min), ("μmax", sm.mu_max)] {
                if r > 0.0 {
                    p.line(
                        Line::new(name, PlotPoints::from(circle(r)))
                            .color(egui::Color32::GRAY)
                            .style(LineStyle::dashed_dense())
                            .width(1.0),
                    );
                }
            }
            p.points(Points::new("origin", vec![[0.0, 0.0]]).radius(3.0));
            if let Some((near, far)) = f.extremes {
                p.arrows(
                    Arrows::new(
                        "|ṙ|min, |ṙ|max",
                        vec![[0.0, 0.0], [0.0, 0.0]],
                        vec![near, far],
                    )
                    .color(fg)
                    .tip_length(10.0),
                );
            }
        },
    );
    crate::app::a11y::describe(
        ui.ctx(),
        &shown.response,
        "plot of the planar velocity polygon",
        &format!(
            "The {} in the plane of (ẋ1, ẋ2): area m = {}, μmin = {}, μmax = {} (m/s).",
            match s.example {
                Example::Cartesian => "∞-norm polygon of J = I",
                Example::Mixed => "mixed polygon of the two groups",
            },
            num(sm.volume),
            num(sm.mu_min),
            num(sm.mu_max)
        ),
    );
    app.runtime
        .harness
        .landmarks
        .insert("concepts plot".into(), shown.response.rect);
}
