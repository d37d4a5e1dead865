//! The panels: controls (left), readouts (right), plots (bottom), top bar.

use egui_plot::{Line, Plot, PlotImage, PlotPoint, PlotPoints, Points, VLine};

use crate::limits::Limit;
use crate::polytope::{Summary, Vertex};
use crate::robots::rpc3::Actuation;

use super::export;
use super::model::{Evaluation, PlotIndex, Preset, RobotKind};
use super::plot_jobs::MAP_SIDE;

/// The heat map's texture: the job revision and index it shows, and the
/// value range of its colour scale.
pub(super) type MapTexture = ((u64, PlotIndex), egui::TextureHandle, (f64, f64));
use super::color::{heat_image, rgb};
use super::fill;
use super::format::num;
use super::scene::palette;
use super::{ManipulabApp, Mode, View};

pub(super) fn top_bar(app: &mut ManipulabApp, ui: &mut egui::Ui) {
    ui.horizontal(|ui| {
        ui.heading("manipulab");
        ui.label("mixed prismatic/revolute velocity performance");
        ui.separator();
        let concepts = ui
            .selectable_value(&mut app.state.mode, Mode::Concepts, "Concepts")
            .on_hover_text("The paper's planar examples (sec. 3, Fig. 1–2): why the ∞-norm, and the mixed polygon");
        app.runtime.landmarks.insert("Concepts".into(), concepts.rect);
        let explore = ui
            .selectable_value(&mut app.state.mode, Mode::Explore, "Explore")
            .on_hover_text("Both mechanisms, their velocity polytopes and indices");
        app.runtime.landmarks.insert("Explore".into(), explore.rect);
        let plan = ui
            .selectable_value(&mut app.state.mode, Mode::Plan, "Plan trajectory")
            .on_hover_text("The PU-3RPR's optimal path by DP and GA-DP (sec. 8.3)");
        app.runtime.landmarks.insert("Plan trajectory".into(), plan.rect);
        if plan.clicked() {
            app.state.settings.robot = RobotKind::Pu3rpr;
        }
        ui.separator();
        if ui
            .button("Reset to defaults")
            .on_hover_text("Restore all settings and both cameras")
            .clicked()
        {
            app.reset();
        }
        ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
            let dark = ui.visuals().dark_mode;
            if ui
                .button(if dark { "Light theme" } else { "Dark theme" })
                .clicked()
            {
                ui.ctx().set_theme(if dark {
                    egui::Theme::Light
                } else {
                    egui::Theme::Dark
                });
            }
            if let Some(ms) = app.runtime.stats.median_ms()
                && !app.runtime.stable_text
            {
                ui.weak(format!("CPU {ms:.1} ms/frame (median)"));
            }
        });
    });
}

fn limit_row(ui: &mut egui::Ui, label: &str, unit: &str, lim: &mut Limit) -> bool {
    let mut changed = false;
    ui.label(super::marked(label));
    changed |= ui
        .add(
            egui::DragValue::new(&mut lim.min)
                .speed(0.01)
                .max_decimals(4)
                .prefix("min "),
        )
        .changed();
    changed |= ui
        .add(
            egui::DragValue::new(&mut lim.max)
                .speed(0.01)
                .max_decimals(4)
                .prefix("max "),
        )
        .changed();
    ui.label(unit);
    ui.end_row();
    changed
}

/// A group row edits all the group's actuators at once; the per-actuator
/// rows below it edit one each.
fn group_limits(
    ui: &mut egui::Ui,
    id: &str,
    group: &str,
    names: &[String],
    unit: &str,
    lims: &mut [Limit],
) {
    let Some(first) = lims.first().copied() else {
        return;
    };
    egui::Grid::new(format!("{id}-group"))
        .num_columns(4)
        .show(ui, |ui| {
            let mut g = first;
            if limit_row(ui, group, unit, &mut g) {
                for l in lims.iter_mut() {
                    *l = g;
                }
            }
        });
    egui::CollapsingHeader::new(format!(
        "{}: per actuator",
        group.trim_end_matches(" (all)")
    ))
    .id_salt(format!("{id}-each"))
    .show(ui, |ui| {
        egui::Grid::new(format!("{id}-grid"))
            .num_columns(4)
            .show(ui, |ui| {
                for (n, l) in names.iter().zip(lims.iter_mut()) {
                    limit_row(ui, n, unit, l);
                }
            });
    });
}

pub(super) fn controls(app: &mut ManipulabApp, ui: &mut egui::Ui) {
    let s = &mut app.state.settings;
    ui.heading("Robot");
    ui.horizontal(|ui| {
        ui.selectable_value(&mut s.robot, RobotKind::Rpc3, RobotKind::Rpc3.label());
        ui.selectable_value(&mut s.robot, RobotKind::Pu3rpr, RobotKind::Pu3rpr.label());
    });
    if s.robot == RobotKind::Rpc3 {
        ui.horizontal(|ui| {
            ui.label("Actuation");
            for a in Actuation::ALL {
                ui.selectable_value(&mut s.actuation, a, a.to_string());
            }
        });
    } else {
        ui.label("Actuation: 3 cables + 1 cylinder (redundant)");
    }

    ui.separator();
    ui.heading("Pose");
    let ranges = s.pose_ranges();
    let pose = s.pose_mut();
    for (k, (name, unit, (lo, hi))) in ranges.iter().enumerate() {
        let r = ui.add(
            egui::Slider::new(&mut pose[k], *lo..=*hi)
                .text(*name)
                .suffix(format!(" {unit}"))
                .max_decimals(4)
                .clamping(egui::SliderClamping::Never),
        );
        app.runtime
            .landmarks
            .insert(format!("slider {name}"), r.rect);
    }

    ui.separator();
    ui.heading("Joint speed limits");
    match s.robot {
        RobotKind::Rpc3 => {
            let prismatic = matches!(s.actuation, Actuation::Prismatic | Actuation::Mixed);
            let revolute = matches!(s.actuation, Actuation::Revolute | Actuation::Mixed);
            if prismatic {
                let names: Vec<String> = (1..=3).map(|i| format!("ḋ{i}")).collect();
                group_limits(
                    ui,
                    "rpc3-p",
                    "prismatic (all)",
                    &names,
                    "m/s",
                    &mut s.rpc3_prismatic,
                );
            }
            if revolute {
                let names: Vec<String> = (1..=3).map(|i| format!("θ̇{i}")).collect();
                group_limits(
                    ui,
                    "rpc3-r",
                    "revolute (all)",
                    &names,
                    "rad/s",
                    &mut s.rpc3_revolute,
                );
            }
        }
        RobotKind::Pu3rpr => {
            let names: Vec<String> = (1..=3).map(|i| format!("l̇{i}")).collect();
            group_limits(ui, "pu-c", "cables (all)", &names, "m/s", &mut s.pu_cables);
            egui::Grid::new("pu-cyl").num_columns(4).show(ui, |ui| {
                limit_row(ui, "cylinder ḋ", "m/s", &mut s.pu_cylinder);
            });
        }
    }

    egui::CollapsingHeader::new("Geometry").show(ui, |ui| {
        let drag = |ui: &mut egui::Ui, label: &str, v: &mut f64, unit: &str| {
            ui.label(label);
            ui.add(egui::DragValue::new(v).speed(0.005).max_decimals(4));
            ui.label(unit);
            ui.end_row();
        };
        egui::Grid::new("geometry")
            .num_columns(3)
            .show(ui, |ui| match s.robot {
                RobotKind::Rpc3 => {
                    let g = &mut s.rpc3_geometry;
                    drag(ui, "base radius r_a", &mut g.r_a, "m");
                    drag(ui, "platform radius r_b", &mut g.r_b, "m");
                    drag(ui, "leg min", &mut g.leg_min, "m");
                    drag(ui, "leg max", &mut g.leg_max, "m");
                }
                RobotKind::Pu3rpr => {
                    let g = &mut s.pu_geometry;
                    drag(ui, "anchor radius", &mut g.base_radius, "m");
                    drag(ui, "platform radius", &mut g.platform_radius, "m");
                    drag(ui, "cable min", &mut g.cable_length[0], "m");
                    drag(ui, "cable max", &mut g.cable_length[1], "m");
                    drag(ui, "cylinder min", &mut g.cylinder_length[0], "m");
                    drag(ui, "cylinder max", &mut g.cylinder_length[1], "m");
                }
            });
    });

    ui.separator();
    ui.heading("Presets (paper)");
    for p in Preset::ALL {
        if ui.button(p.label()).clicked() {
            p.apply(s);
        }
    }

    ui.separator();
    ui.heading("Velocity view");
    let d = &mut s.display;
    ui.checkbox(&mut d.groups, "actuator groups' zonotopes");
    ui.checkbox(&mut d.mixed, "mixed polytope (Minkowski sum)");
    ui.checkbox(&mut d.ellipsoid, "2-norm ellipsoid");
    ui.checkbox(&mut d.consistent, "kinematically consistent polytope");
    ui.checkbox(&mut d.sweep, "sweep: slide one zonotope over the other");
    if d.sweep {
        let sweep = &mut app.animation.velocity_sweep;
        ui.horizontal(|ui| {
            ui.checkbox(&mut sweep.playing, "play");
            ui.add(egui::Slider::new(&mut sweep.phase, 0.0..=1.0).text("phase"));
        });
    }
}

fn summary_rows(
    ui: &mut egui::Ui,
    sym_m: &str,
    sym_d: &str,
    s: &Summary,
    vol_unit: &str,
    speed_unit: &str,
) {
    ui.label(format!("{sym_m} = {} {vol_unit}", num(s.volume)))
        .on_hover_text("manipulability: the polytope's volume (eq. 3.4)");
    ui.label(format!("μmin = {} {speed_unit}", num(s.mu_min)))
        .on_hover_text("distance from the origin to the boundary (eq. 3.1)");
    ui.label(format!("μmax = {} {speed_unit}", num(s.mu_max)))
        .on_hover_text("largest distance from the origin (eq. 3.2)");
    ui.label(format!("{sym_d} = {}", num(s.dexterity)))
        .on_hover_text("dexterity μmin/μmax (eq. 3.3, 3.5)");
}

pub(super) fn readouts(app: &mut ManipulabApp, ui: &mut egui::Ui) {
    ui.heading("Indices");
    match &app.derived.evaluation().readout {
        Err(msg) => {
            ui.colored_label(egui::Color32::from_rgb(220, 50, 40), format!("⚠ {msg}"));
            ui.label("No indices at this pose.");
        }
        Ok(r) => {
            let multi = r.indices.group_volumes.len() > 1;
            ui.strong(if multi {
                "Mixed polytope"
            } else {
                "Velocity polytope"
            });
            summary_rows(
                ui,
                "m",
                if multi { "ζ" } else { "ι" },
                &r.indices.summary,
                r.units.volume,
                r.units.speed,
            );
            ui.label(format!(
                "{} vertices, {} facets",
                r.indices.summary.vertices, r.indices.summary.facets
            ));
            ui.add_space(4.0);
            ui.strong("Conventional (2-norm)");
            ui.label(format!("w = {}", num(r.indices.yoshikawa)))
                .on_hover_text("Yoshikawa: √det(J_s J_sᵀ) of the limit-scaled Jacobian");
            ui.label(format!("κ⁻¹ = {}", num(r.indices.inv_condition)))
                .on_hover_text("inverse condition number σmin/σmax of J_s (eq. 2.3)");
            ui.add_space(4.0);
            ui.strong("Per group");
            for (k, g) in r.indices.group_volumes.iter().enumerate() {
                ui.horizontal(|ui| {
                    ui.colored_label(rgb(palette::group(k)), "■");
                    ui.label(format!(
                        "{}: m = {} {}",
                        g.name,
                        num(g.volume),
                        r.units.volume
                    ));
                });
            }
            if let Some(c) = &r.consistent {
                ui.add_space(4.0);
                ui.horizontal(|ui| {
                    ui.colored_label(rgb(palette::CONSISTENT), "■");
                    ui.strong("Consistent polytope");
                });
                summary_rows(ui, "m_c", "ι_c", c, r.units.volume, r.units.speed);
            } else if app.derived.shown().display.consistent {
                ui.label("Consistent polytope: unbounded or empty here");
            }
            if let (Some(ax), Some(an)) = (&r.axial, &r.angular) {
                ui.add_space(4.0);
                ui.strong("Axial (ż)");
                ui.label(format!("m_axial = {} m/s", num(ax.volume)));
                ui.strong("Angular (α̇, β̇)");
                ui.label(format!("m_angular = {} rad²/s²", num(an.volume)));
                ui.label(format!("ζ_angular = {}", num(an.dexterity)));
            }
        }
    }
    ui.separator();
    ui.label("Legend");
    let legend = |ui: &mut egui::Ui, c: (u8, u8, u8), t: &str| {
        ui.horizontal(|ui| {
            ui.colored_label(rgb(c), "■");
            ui.label(t);
        });
    };
    if let Some(v) = &app.derived.evaluation().velocity {
        for (k, g) in v.groups.iter().enumerate() {
            legend(ui, palette::group(k), &format!("{} zonotope", g.name));
        }
    }
    legend(ui, palette::MIXED, "mixed polytope");
    legend(ui, palette::ELLIPSOID, "2-norm ellipsoid");
    legend(ui, palette::CONSISTENT, "consistent polytope");
    ui.weak("Hover a vertex of the mixed polytope to see the actuator speeds that make it.");
    ui.separator();
    export_buttons(app, ui);
}

/// Tooltip text for a vertex: its position and each actuator's speed.
pub(super) fn vertex_text(
    v: &Vertex,
    rows: &[String],
    acts: &[super::model::Actuator],
    e: &Evaluation,
) -> String {
    let unit = e.readout.as_ref().map_or("", |r| r.units.speed);
    let coords: Vec<String> = rows
        .iter()
        .zip(v.point)
        .map(|(r, x)| format!("{r} = {}", num(x)))
        .collect();
    let mut s = format!("vertex {} {unit}\n", coords.join(", "));
    for (a, &sg) in acts.iter().zip(&v.signs) {
        let (val, which) = match sg {
            1 => (a.limit.max, "max"),
            -1 => (a.limit.min, "min"),
            _ => (a.limit.mid(), "any"),
        };
        s.push_str(&format!(
            "{:>4} = {:>+8.4} {} ({which})\n",
            a.name, val, a.unit
        ));
    }
    s.trim_end().to_owned()
}

fn map_image(app: &ManipulabApp, index: PlotIndex) -> Option<(egui::ColorImage, f64, f64)> {
    let job = app.derived.jobs().map.as_ref()?;
    let vals: Vec<Option<f64>> = job
        .cells
        .iter()
        .map(|c| c.as_ref().map(|i| index.of(i)))
        .collect();
    Some(heat_image(MAP_SIDE, MAP_SIDE, &vals))
}

/// Export buttons: the index tables, the plans, the 3D views.
pub(super) fn export_buttons(app: &mut ManipulabApp, ui: &mut egui::Ui) {
    egui::CollapsingHeader::new("Export")
        .default_open(true)
        .show(ui, |ui| {
            let coords = match app.derived.shown().robot {
                RobotKind::Rpc3 => ["x_m", "y_m", "z_m"],
                RobotKind::Pu3rpr => ["z_m", "alpha_rad", "beta_rad"],
            };
            let robot = match app.derived.shown().robot {
                RobotKind::Rpc3 => "rpc3",
                RobotKind::Pu3rpr => "pu3rpr",
            };
            // What can be saved; the text is only built on a click.
            #[derive(Clone, Copy)]
            enum Table {
                Index(bool, bool),
                Plan(usize, bool),
            }
            let mut tables: Vec<(String, Table)> = Vec::new();
            for (k, (what, job)) in [
                ("along-z", &app.derived.jobs().along_z),
                ("map", &app.derived.jobs().map),
            ]
            .into_iter()
            .enumerate()
            {
                if app.state.mode == Mode::Explore
                    && job.as_ref().is_some_and(super::plot_jobs::PlotJob::is_done)
                {
                    for json in [false, true] {
                        let ext = if json { "json" } else { "csv" };
                        tables.push((
                            format!("manipulab-{robot}-{what}.{ext}"),
                            Table::Index(k == 1, json),
                        ));
                    }
                }
            }
            if app.state.mode == Mode::Plan {
                for (k, plan) in app.planning.run.plans.iter().enumerate() {
                    for json in [false, true] {
                        let ext = if json { "json" } else { "csv" };
                        tables.push((
                            format!("manipulab-plan-{}.{ext}", plan.method),
                            Table::Plan(k, json),
                        ));
                    }
                }
            }
            if tables.is_empty() {
                ui.weak("Tables appear here once the plots (or plans) are complete.");
            }
            let mut save = None;
            ui.horizontal_wrapped(|ui| {
                for (name, table) in &tables {
                    let short = name.trim_start_matches("manipulab-");
                    let b = ui.small_button(short).on_hover_text(format!("Save {name}"));
                    app.runtime.landmarks.insert(short.to_owned(), b.rect);
                    if b.clicked() {
                        save = Some((name.clone(), *table));
                    }
                }
            });
            let save = save.and_then(|(name, table)| {
                let mime = |json| if json { "application/json" } else { "text/csv" };
                match table {
                    Table::Index(map, json) => {
                        let jobs = app.derived.jobs();
                        let job = if map {
                            jobs.map.as_ref()
                        } else {
                            jobs.along_z.as_ref()
                        }?;
                        let text = if json {
                            export::index_json(job, coords)
                        } else {
                            export::index_csv(job, coords)
                        };
                        Some((name, text, mime(json)))
                    }
                    Table::Plan(k, json) => {
                        let plan = app.planning.run.plans.get(k)?;
                        let job = app.planning.run.job.as_ref()?;
                        let text = if json {
                            crate::document::plan_json(&job.spec, &job.robot, &job.limits, plan)
                        } else {
                            export::plan_csv(plan)
                        };
                        Some((name, text, mime(json)))
                    }
                }
            });
            if let Some((name, text, mime)) = save {
                app.save_text(&name, mime, &text);
            }
            ui.horizontal(|ui| {
                for (label, view) in [
                    ("robot view PNG", View::Robot),
                    ("velocity view PNG", View::Velocity),
                ] {
                    let b = ui.small_button(label);
                    app.runtime.landmarks.insert(label.to_owned(), b.rect);
                    if b.clicked() {
                        app.request_png(ui.ctx(), view);
                    }
                }
            });
            if let Some(msg) = &app.runtime.export_message {
                ui.weak(msg);
            }
        });
}

pub(super) fn plots(app: &mut ManipulabApp, ui: &mut egui::Ui) {
    let index = app.state.settings.display.plot_index;
    ui.horizontal(|ui| {
        egui::ComboBox::from_label("plotted")
            .selected_text(index.label())
            .show_ui(ui, |ui| {
                for i in PlotIndex::ALL {
                    ui.selectable_value(&mut app.state.settings.display.plot_index, i, i.label());
                }
            });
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
    let s = app.derived.shown().clone();
    let (zi, plane) = super::plot_jobs::axes(s.robot);
    let ranges = s.pose_ranges();
    let w = (ui.available_width() - 8.0) / 2.0;
    let h = ui.available_height();
    ui.horizontal(|ui| {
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
                            .filter_map(|(p, c)| c.as_ref().map(|i| [p[zi], index.of(i)]))
                            .collect()
                    })
                    .unwrap_or_default();
                let others: Vec<String> = (0..3)
                    .filter(|&k| k != zi)
                    .map(|k| format!("{} = {}", ranges[k].0, num(s.pose()[k])))
                    .collect();
                ui.label(format!(
                    "{} along {} at {}",
                    index.label(),
                    ranges[zi].0,
                    others.join(", ")
                ));
                fill::show_plot(
                    ui,
                    app.runtime.gpu.as_ref().map(|g| &g.fills),
                    Plot::new("along-z")
                        .x_axis_label(format!("{} / {}", ranges[zi].0, ranges[zi].1))
                        .y_axis_label(index.label())
                        .allow_scroll(false),
                    |p| {
                        p.line(
                            Line::new(index.label(), PlotPoints::from(pts))
                                .color(rgb(palette::MIXED))
                                .width(2.0),
                        );
                        p.vline(VLine::new("current", s.pose()[zi]).color(egui::Color32::GRAY));
                    },
                );
            },
        );
        ui.allocate_ui_with_layout(
            egui::vec2(w, h),
            egui::Layout::top_down(egui::Align::LEFT),
            |ui| {
                let key = (app.derived.jobs().map_revision, index);
                if app
                    .derived
                    .map_texture
                    .as_ref()
                    .is_none_or(|(k, _, _)| *k != key)
                    && let Some((img, lo, hi)) = map_image(app, index)
                {
                    match &mut app.derived.map_texture {
                        Some((k, t, r)) => {
                            t.set(img, egui::TextureOptions::NEAREST);
                            *k = key;
                            *r = (lo, hi);
                        }
                        None => {
                            let t = ui.ctx().load_texture(
                                "index-map",
                                img,
                                egui::TextureOptions::NEAREST,
                            );
                            app.derived.map_texture = Some((key, t, (lo, hi)));
                        }
                    }
                }
                let range = app.derived.map_texture.as_ref().map(|(_, _, r)| *r);
                let (ax, ay) = (ranges[plane[0]], ranges[plane[1]]);
                let title = match range {
                    Some((lo, hi)) if lo.is_finite() => format!(
                        "{} at {} = {}: {} … {}",
                        index.label(),
                        ranges[zi].0,
                        num(s.pose()[zi]),
                        num(lo),
                        num(hi)
                    ),
                    _ => "no reachable pose in this slice".to_owned(),
                };
                ui.label(&title);
                let shown = fill::show_plot(
                    ui,
                    app.runtime.gpu.as_ref().map(|g| &g.fills),
                    Plot::new("map")
                        .data_aspect(1.0)
                        .x_axis_label(format!("{} / {}", ax.0, ax.1))
                        .y_axis_label(format!("{} / {}", ay.0, ay.1))
                        .allow_scroll(false),
                    |p| {
                        if let Some((_, t, _)) = &app.derived.map_texture {
                            let c =
                                PlotPoint::new(0.5 * (ax.2.0 + ax.2.1), 0.5 * (ay.2.0 + ay.2.1));
                            #[allow(clippy::cast_possible_truncation)]
                            let size =
                                egui::vec2((ax.2.1 - ax.2.0) as f32, (ay.2.1 - ay.2.0) as f32);
                            p.image(PlotImage::new(index.label(), t.id(), c, size));
                        }
                        let cur = s.pose();
                        p.points(
                            Points::new("pose", vec![[cur[plane[0]], cur[plane[1]]]])
                                .radius(4.0)
                                .color(egui::Color32::RED),
                        );
                    },
                );
                app.runtime
                    .landmarks
                    .insert("heat map".into(), shown.response.rect);
            },
        );
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vertex_text_names_each_actuator() {
        let s = super::super::model::Settings::default();
        let e = s.evaluate();
        let v = e.velocity.as_ref().unwrap();
        let t = vertex_text(&v.boundary.vertices[0], &v.rows, &e.actuators, &e);
        assert_eq!(t.lines().count(), 7);
        assert!(t.contains("ḋ1") && t.contains("θ̇3") && t.contains("m/s"));
    }
}
