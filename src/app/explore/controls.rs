//! The left panel: robot, actuation, pose, joint speed limits (per group
//! and per actuator), geometry, the paper's presets, the velocity view.

use crate::limits::Limit;
use crate::mechanism::Actuator;

use crate::app::ManipulabApp;
use crate::app::model::Preset;

fn limit_row(ui: &mut egui::Ui, label: &str, unit: &str, lim: &mut Limit) -> bool {
    let mut changed = false;
    ui.label(crate::app::marked(label));
    let ctx = ui.ctx().clone();
    for (end, v) in [("min", &mut lim.min), ("max", &mut lim.max)] {
        let r = ui.add(
            egui::DragValue::new(v)
                .speed(0.01)
                .max_decimals(4)
                .prefix(format!("{end} ")),
        );
        // "prismatic (all) min (m/s)", not "min" for every row.
        crate::app::a11y::name(&ctx, &r, &format!("{label} {end} ({unit})"), None);
        changed |= r.changed();
    }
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
    lims: &mut [&mut Limit],
) {
    let Some(first) = lims.first().map(|l| **l) else {
        return;
    };
    egui::Grid::new(format!("{id}-group"))
        .num_columns(4)
        .show(ui, |ui| {
            let mut g = first;
            if limit_row(ui, group, unit, &mut g) {
                for l in lims.iter_mut() {
                    **l = g;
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

/// The contiguous groups of `actuators`: (name, first, end).
fn groups_of(actuators: &[Actuator]) -> Vec<(&str, usize, usize)> {
    let mut groups: Vec<(&str, usize, usize)> = Vec::new();
    for (i, a) in actuators.iter().enumerate() {
        match groups.last_mut() {
            Some((g, _, end)) if *g == a.group => *end = i + 1,
            _ => groups.push((a.group.as_str(), i, i + 1)),
        }
    }
    groups
}

pub(crate) fn controls(app: &mut ManipulabApp, ui: &mut egui::Ui) {
    ui.heading("Robot");
    crate::app::mechanism_file::selector(app, ui);
    let s = &mut app.state.settings;
    let kind = s.kind();
    let actuators = kind.actuators();
    let groups = groups_of(&actuators);
    // A built-in's variants, each a row of its values (a file has none:
    // its design carries its whole text).
    let variants = if s.robot.builtin().is_some() {
        kind.variants()
    } else {
        &[]
    };
    if !variants.is_empty() {
        for v in variants {
            let current = s.variant(v.name);
            ui.horizontal(|ui| {
                let mut name = v.name.to_owned();
                if let Some(first) = name.get_mut(..1) {
                    first.make_ascii_uppercase();
                }
                ui.label(name);
                for value in v.values {
                    if ui
                        .selectable_label(current.as_deref() == Some(*value), *value)
                        .clicked()
                    {
                        s.set_variant(v.name, value);
                    }
                }
            });
        }
    } else {
        let each: Vec<String> = groups
            .iter()
            .map(|(g, a, b)| format!("{} {g}", b - a))
            .collect();
        let redundant = if actuators.len() > kind.task().len() {
            " (redundant)"
        } else {
            ""
        };
        ui.label(format!("Actuation: {}{redundant}", each.join(" + ")));
    }

    ui.separator();
    ui.heading("Pose");
    let ranges = s.pose_ranges();
    let pose = s.pose_mut();
    for (k, (name, unit, (lo, hi))) in ranges.iter().enumerate() {
        // The rail, its number field and the label, as egui's slider lays
        // them out, each named with its unit (egui's own field is not
        // reachable to name).
        let r = ui
            .horizontal(|ui| {
                let r = ui.add(
                    egui::Slider::new(&mut pose[k], *lo..=*hi)
                        .show_value(false)
                        .clamping(egui::SliderClamping::Never),
                );
                let v = pose[k];
                let value = format!("{} {unit}", crate::app::format::num(v));
                crate::app::a11y::name(ui.ctx(), &r, name, Some(&value));
                let speed = (hi - lo).abs() / f64::from(r.rect.width().max(1.0));
                let f = ui.add(
                    egui::DragValue::new(&mut pose[k])
                        .speed(speed)
                        .max_decimals(4)
                        .suffix(format!(" {unit}")),
                );
                crate::app::a11y::name(ui.ctx(), &f, &format!("{name} ({unit})"), None);
                ui.label(name.as_str());
            })
            .response;
        app.runtime
            .harness
            .landmarks
            .insert(format!("slider {name}"), r.rect);
    }

    ui.separator();
    ui.heading("Joint speed limits");
    {
        // The actuation may have changed above.
        let kind = s.kind();
        let actuators = kind.actuators();
        let mut limits = s.limits_mut();
        for (group, first, end) in groups_of(&actuators) {
            let names: Vec<String> = actuators[first..end]
                .iter()
                .map(|a| a.name.clone())
                .collect();
            let unit = actuators[first].kind.unit();
            let id = format!("{}-{group}", kind.id());
            if end - first > 1 {
                let label = format!("{group} (all)");
                if let Some(group) = limits.get_mut(first..end) {
                    group_limits(ui, &id, &label, &names, unit, group);
                }
            } else if let Some(l) = limits.get_mut(first) {
                egui::Grid::new(id).num_columns(4).show(ui, |ui| {
                    limit_row(ui, &format!("{group} {}", names[0]), unit, l);
                });
            }
        }
    }

    egui::CollapsingHeader::new("Geometry").show(ui, |ui| {
        let drag = |ui: &mut egui::Ui, label: &str, v: &mut f64, unit: &str| {
            ui.label(label);
            let r = ui.add(egui::DragValue::new(v).speed(0.005).max_decimals(4));
            crate::app::a11y::name(ui.ctx(), &r, &format!("{label} ({unit})"), None);
            ui.label(unit);
            ui.end_row();
        };
        egui::Grid::new("geometry").num_columns(3).show(ui, |ui| {
            // The speeds that are parameters are the limits above.
            for name in kind.params() {
                if kind.speed_param(name.as_str()).is_some() {
                    continue;
                }
                let (label, unit) = kind
                    .param_spec(name.as_str())
                    .map_or_else(Default::default, |p| (p.label, p.unit));
                let Some(mut v) = s.param(name.as_str()) else {
                    continue;
                };
                drag(ui, &label, &mut v, &unit);
                if s.param(name.as_str()) != Some(v) {
                    s.set_param(name.as_str(), v);
                }
            }
        });
    });

    egui::CollapsingHeader::new("Bodies (interference)")
        .id_salt("bodies")
        .show(ui, |ui| {
            let drag = |ui: &mut egui::Ui, label: &str, about: &str, v: &mut f64| {
                ui.label(label).on_hover_text(about);
                let r = ui.add(
                    egui::DragValue::new(v)
                        .speed(0.001)
                        .range(0.0..=1.0)
                        .max_decimals(4),
                );
                crate::app::a11y::name(ui.ctx(), &r, &format!("{label} (m)"), None);
                r.on_hover_text(about);
                ui.label("m");
                ui.end_row();
            };
            let b = &mut s.bodies;
            egui::Grid::new("bodies").num_columns(3).show(ui, |ui| {
                // The mechanism's own sizes; one set stays set (a value is
                // written only when the user changes it).
                for size in kind.body_sizes() {
                    let mut v = b.value(size);
                    let before = v;
                    drag(ui, &size.name.replace('_', " "), &size.about, &mut v);
                    if v != before {
                        // The drag's range keeps it a valid length.
                        let _ = b.set(&size.name, v);
                    }
                }
            });
            ui.weak("A pose interferes when two bodies come closer than the margin; the maps, the GMI and the planner leave it out.");
            if ui.button("default sizes").clicked() {
                for size in kind.body_sizes() {
                    b.remove(&size.name);
                }
            }
        });

    {
        let open = &mut app.state.atlas.open;
        let b = ui.toggle_value(open, "Design atlas…");
        app.runtime
            .harness
            .landmarks
            .insert("atlas button".into(), b.rect);
        b.on_hover_text("two geometry parameters over ranges: GMI, worst ζ and the free workspace of each design, computed in the background");
    }

    ui.separator();
    ui.heading("Presets (paper)");
    for p in Preset::ALL {
        if ui.button(p.label()).clicked() {
            p.apply(s);
        }
    }

    ui.separator();
    ui.heading("Velocity view");
    // More than 3 task coordinates: the view is a projection, on a part.
    if s.kind().task().len() > 3 {
        let parts = s.view_parts();
        let k = if s.display.projection < parts.len() {
            s.display.projection
        } else {
            0
        };
        let mut chosen = k;
        ui.horizontal(|ui| {
            ui.label("projected on");
            let now = parts.get(k).map_or("", |p| p.0.as_str());
            let r = egui::ComboBox::from_id_salt("view-projection")
                .selected_text(now)
                .show_ui(ui, |ui| {
                    for (j, (name, _)) in parts.iter().enumerate() {
                        ui.selectable_value(&mut chosen, j, name);
                    }
                })
                .response;
            crate::app::a11y::name(ui.ctx(), &r, "the velocity view's part", Some(now));
            r.on_hover_text("the task has more than 3 coordinates: the view shows the polytopes' projection on one part of it (the readouts above are of the whole and of each part)");
        });
        s.display.projection = chosen;
    }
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
