//! The bottom panel: an index along z (paper Fig. 5 / Table 3) and over a
//! workspace slice at the current z (Fig. 4), computed a slice at a time.

use egui_plot::{Line, Plot, PlotImage, PlotPoint, PlotPoints, Points, VLine};

use crate::app::cache::{Heat, Keyed, show_heat};
use crate::app::color::{heat_image, rgb};
use crate::app::format::num;
use crate::app::model::{Excluded, PlotIndex};
use crate::app::plot_jobs::MAP_SIDE;
use crate::app::scene::palette;
use crate::app::{ManipulabApp, fill};

/// The heat map's texture: the job revision and index it shows, and the
/// value range of its colour scale.
/// The index map's texture: the map's revision and the index it shows.
pub(crate) type MapTexture = Keyed<(u64, PlotIndex), Heat>;

fn map_image(app: &ManipulabApp, index: PlotIndex) -> Option<(egui::ColorImage, f64, f64)> {
    let job = app.derived.jobs().map.as_ref()?;
    let vals: Vec<Result<f64, Excluded>> = job
        .cells
        .iter()
        .map(|c| c.as_ref().map(|i| index.of(i)).map_err(|e| *e))
        .collect();
    Some(heat_image(MAP_SIDE, MAP_SIDE, &vals))
}

pub(crate) fn plots(app: &mut ManipulabApp, ui: &mut egui::Ui) {
    let index = app.state.settings.display.plot_index;
    // ζ for a mixed polytope (several groups), ι for one, as the readouts
    // and the command line name it.
    // As the readouts decide (their indices' groups); the mechanism's
    // actuators only where the pose has no indices.
    let groups = app.derived.evaluation().readout.as_ref().map_or_else(
        |_| {
            let actuators = app.derived.shown().kind().actuators();
            let mut g: Vec<&str> = actuators.iter().map(|a| a.group.as_str()).collect();
            g.dedup();
            g.len()
        },
        |r| r.indices.group_volumes.len(),
    );
    let s = app.derived.shown().clone();
    let (zi, plane) = crate::app::plot_jobs::axes(&s);
    let ranges = s.pose_ranges();
    // One row (wrapped where the window is narrow): the index, the
    // coordinates, the progress.
    ui.horizontal_wrapped(|ui| {
        egui::ComboBox::from_label("plotted")
            .selected_text(index.label_for(groups))
            .show_ui(ui, |ui| {
                for i in PlotIndex::ALL {
                    ui.selectable_value(
                        &mut app.state.settings.display.plot_index,
                        i,
                        i.label_for(groups),
                    );
                }
            });
        coordinate_pickers(app, ui, &ranges, zi, plane);
        for (name, job) in [
            ("along z", &app.derived.jobs().along_z),
            ("map", &app.derived.jobs().map),
        ] {
            if let Some(j) = job
                && !j.is_done()
            {
                ui.add(
                    egui::ProgressBar::new(j.progress())
                        .desired_width(80.0)
                        .text(name),
                );
            }
        }
    });
    // Side by side, or stacked (a narrow window), each as tall as fits.
    let stacked = app.plots_stack();
    let (w, h) = if stacked {
        let fit = (ui.available_height() - 8.0) / 2.0;
        (ui.available_width() - 12.0, fit.max(120.0))
    } else {
        ((ui.available_width() - 8.0) / 2.0, ui.available_height())
    };
    crate::app::plot_row(ui, stacked, |ui| {
        ui.allocate_ui_with_layout(
            egui::vec2(w, h),
            egui::Layout::top_down(egui::Align::LEFT),
            |ui| {
                let pts: Vec<[f64; 2]> = app
                    .derived
                    .jobs()
                    .along_z
                    .as_ref()
                    .map(|j| {
                        j.poses()
                            .iter()
                            .zip(&j.cells)
                            .filter_map(|(p, c)| c.as_ref().ok().map(|i| [p[zi], index.of(i)]))
                            .collect()
                    })
                    .unwrap_or_default();
                let others: Vec<String> = (0..ranges.len())
                    .filter(|&k| k != zi)
                    .map(|k| format!("{} = {}", ranges[k].0, num(s.pose()[k])))
                    .collect();
                ui.label(if others.is_empty() {
                    format!("{} along {}", index.label_for(groups), ranges[zi].0)
                } else {
                    format!(
                        "{} along {} at {}",
                        index.label_for(groups),
                        ranges[zi].0,
                        others.join(", ")
                    )
                });
                let summary = crate::app::a11y::curve_summary(
                    ranges[zi].0.as_str(),
                    index.label_for(groups),
                    &pts,
                );
                let shown = fill::show_plot(
                    ui,
                    app.runtime.device.gpu.as_ref().map(|g| &g.fills),
                    Plot::new("along-z")
                        .custom_x_axes(vec![fill::x_axis(format!(
                            "{} / {}",
                            ranges[zi].0, ranges[zi].1
                        ))])
                        .custom_y_axes(vec![fill::y_axis(index.symbol_for(groups))])
                        .allow_scroll(false),
                    |p| {
                        p.line(
                            Line::new(index.label_for(groups), PlotPoints::from(pts))
                                .color(rgb(palette::MIXED))
                                .width(2.0),
                        );
                        p.vline(VLine::new("current", s.pose()[zi]).color(egui::Color32::GRAY));
                    },
                );
                crate::app::a11y::describe(
                    ui.ctx(),
                    &shown.response,
                    &format!("plot of {} along {}", index.label_for(groups), ranges[zi].0),
                    &summary,
                );
            },
        );
        let Some(plane) = plane else {
            ui.label("No heat map: the task has one coordinate.");
            return;
        };
        ui.allocate_ui_with_layout(
            egui::vec2(w, h),
            egui::Layout::top_down(egui::Align::LEFT),
            |ui| {
                let key = (app.derived.jobs().map_revision, index);
                if !app.derived.map_texture.holds(&key)
                    && let Some(image) = map_image(app, index)
                {
                    let slot = &mut app.derived.map_texture;
                    show_heat(slot, ui.ctx(), "index-map", key, image);
                }
                let range = app.derived.map_texture.get().map(|h| h.range);
                let (ax, ay) = (ranges[plane[0]].clone(), ranges[plane[1]].clone());
                // The coordinates the map holds at the pose.
                let held: Vec<String> = (0..ranges.len())
                    .filter(|k| !plane.contains(k))
                    .map(|k| format!("{} = {}", ranges[k].0, num(s.pose()[k])))
                    .collect();
                let at = if held.is_empty() {
                    format!(" over {} and {}", ranges[plane[0]].0, ranges[plane[1]].0)
                } else {
                    format!(" at {}", held.join(", "))
                };
                let title = match range {
                    Some((lo, hi)) if lo.is_finite() => format!(
                        "{}{at}: {} … {}{}",
                        index.label_for(groups),
                        num(lo),
                        num(hi),
                        if crate::app::color::log_scale(lo, hi) {
                            " (log colour scale)"
                        } else {
                            ""
                        }
                    ),
                    _ => "no reachable pose in this slice".to_owned(),
                };
                let interfering = app.derived.jobs().map.as_ref().is_some_and(|j| {
                    j.cells
                        .iter()
                        .any(|c| matches!(c, Err(Excluded::Interference)))
                });
                ui.horizontal_wrapped(|ui| {
                    if interfering {
                        ui.colored_label(crate::app::color::INTERFERENCE, "■");
                        ui.label("× interference;");
                    }
                    ui.label(&title);
                });
                let shown = fill::show_plot(
                    ui,
                    app.runtime.device.gpu.as_ref().map(|g| &g.fills),
                    Plot::new("map")
                        .data_aspect(1.0)
                        .custom_x_axes(vec![fill::x_axis(format!("{} / {}", ax.0, ax.1))])
                        .custom_y_axes(vec![fill::y_axis(format!("{} / {}", ay.0, ay.1))])
                        .allow_scroll(false),
                    |p| {
                        if let Some(Heat { texture: t, .. }) = app.derived.map_texture.get() {
                            let c =
                                PlotPoint::new(0.5 * (ax.2.0 + ax.2.1), 0.5 * (ay.2.0 + ay.2.1));
                            #[allow(clippy::cast_possible_truncation)]
                            let size =
                                egui::vec2((ax.2.1 - ax.2.0) as f32, (ay.2.1 - ay.2.0) as f32);
                            p.image(PlotImage::new(index.label_for(groups), t.id(), c, size));
                        }
                        // Interference's second cue, beside its colour: a
                        // cross on each such cell.
                        if let Some(j) = app.derived.jobs().map.as_ref() {
                            let crosses: Vec<[f64; 2]> = j
                                .poses()
                                .iter()
                                .zip(&j.cells)
                                .filter(|(_, c)| matches!(c, Err(Excluded::Interference)))
                                .map(|(q, _)| [q[plane[0]], q[plane[1]]])
                                .collect();
                            if !crosses.is_empty() {
                                p.points(
                                    Points::new("interference", crosses)
                                        .shape(egui_plot::MarkerShape::Cross)
                                        .radius(3.0)
                                        .color(crate::app::color::INTERFERENCE_MARK),
                                );
                            }
                        }
                        let cur = s.pose();
                        p.points(
                            Points::new("pose", vec![[cur[plane[0]], cur[plane[1]]]])
                                .radius(4.0)
                                .color(egui::Color32::RED),
                        );
                    },
                );
                let (n_int, n_out, n) = app.derived.jobs().map.as_ref().map_or((0, 0, 0), |j| {
                    let count = |e: Excluded| j.cells.iter().filter(|c| matches!(c, Err(x) if *x == e)).count();
                    (count(Excluded::Interference), count(Excluded::Unreachable), j.cells.len())
                });
                crate::app::a11y::describe(
                    ui.ctx(),
                    &shown.response,
                    &format!("heat map of {} over {} and {}", index.label_for(groups), ax.0, ay.0),
                    &format!(
                        "{title}. Of {n} poses, {n_int} interfere (marked with a cross) and {n_out} are out of reach."
                    ),
                );
                app.runtime
                    .harness
                    .landmarks
                    .insert("heat map".into(), shown.response.rect);
            },
        );
    });
}

/// The plots' coordinates, where the task has more than one: which the
/// index runs along, and which two the heat map spans (the others held at
/// the pose).
fn coordinate_pickers(
    app: &mut ManipulabApp,
    ui: &mut egui::Ui,
    ranges: &[(crate::name::Name, crate::name::Name, (f64, f64))],
    along: usize,
    plane: Option<[usize; 2]>,
) {
    let n = ranges.len();
    if n < 2 {
        return;
    }
    let name = |k: usize| ranges[k].0.to_string();
    {
        let mut a = along;
        let r = egui::ComboBox::from_id_salt("plot-along")
            .width(48.0)
            .selected_text(name(a))
            .show_ui(ui, |ui| {
                for k in 0..n {
                    ui.selectable_value(&mut a, k, name(k));
                }
            })
            .response;
        crate::app::a11y::name(
            ui.ctx(),
            &r,
            "the index plot's coordinate",
            Some(&name(along)),
        );
        r.on_hover_text("the coordinate the index plot runs along");
        ui.label("along;");
        if a != along {
            app.state.settings.display.along = Some(a);
        }
        if let Some([x, y]) = plane
            && n > 2
        {
            let (mut nx, mut ny) = (x, y);
            ui.label("map over");
            for (id, v, other, what) in [
                (
                    "plot-map-x",
                    &mut nx,
                    y,
                    "the heat map's horizontal coordinate",
                ),
                (
                    "plot-map-y",
                    &mut ny,
                    x,
                    "the heat map's vertical coordinate",
                ),
            ] {
                let now = name(*v);
                let r = egui::ComboBox::from_id_salt(id)
                    .width(48.0)
                    .selected_text(now.clone())
                    .show_ui(ui, |ui| {
                        for k in (0..n).filter(|&k| k != other) {
                            ui.selectable_value(v, k, name(k));
                        }
                    })
                    .response;
                crate::app::a11y::name(ui.ctx(), &r, what, Some(&now));
            }
            if [nx, ny] != [x, y] {
                app.state.settings.display.plane = Some([nx, ny]);
            }
        }
    }
}
