//! The left panel: robot, actuation, pose, joint speed limits (per group
//! and per actuator), geometry, the paper's presets, the velocity view.

use crate::limits::Limit;
use crate::robots::rpc3::Actuation;

use crate::app::ManipulabApp;
use crate::app::model::{Preset, RobotKind};

fn limit_row(ui: &mut egui::Ui, label: &str, unit: &str, lim: &mut Limit) -> bool {
    let mut changed = false;
    ui.label(crate::app::marked(label));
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

pub(crate) fn controls(app: &mut ManipulabApp, ui: &mut egui::Ui) {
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

    egui::CollapsingHeader::new("Bodies (interference)")
        .id_salt("bodies")
        .show(ui, |ui| {
            let drag = |ui: &mut egui::Ui, label: &str, v: &mut f64| {
                ui.label(label);
                ui.add(
                    egui::DragValue::new(v)
                        .speed(0.001)
                        .range(0.0..=1.0)
                        .max_decimals(4),
                );
                ui.label("m");
                ui.end_row();
            };
            let b = &mut s.bodies;
            egui::Grid::new("bodies").num_columns(3).show(ui, |ui| {
                match s.robot {
                    RobotKind::Rpc3 => drag(ui, "leg radius", &mut b.leg_radius),
                    RobotKind::Pu3rpr => {
                        drag(ui, "cable radius", &mut b.cable_radius);
                        drag(ui, "barrel radius", &mut b.barrel_radius);
                        drag(ui, "barrel length", &mut b.barrel_length);
                        drag(ui, "rod radius", &mut b.rod_radius);
                    }
                }
                drag(ui, "base thickness", &mut b.base_thickness);
                drag(ui, "platform thickness", &mut b.platform_thickness);
                drag(ui, "joint length", &mut b.joint_length);
                drag(ui, "margin", &mut b.margin);
            });
            ui.weak("A pose interferes when two bodies come closer than the margin; the maps, the GMI and the planner leave it out.");
            if ui.button("default sizes").clicked() {
                *b = crate::interference::BodySizes::default();
            }
        });

    {
        let open = &mut app.state.atlas.open;
        let b = ui.toggle_value(open, "Design atlas…");
        app.runtime.landmarks.insert("atlas button".into(), b.rect);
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
