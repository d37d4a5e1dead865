//! The right panel: the paper's indices beside the conventional ones, per
//! group, the consistent polytope, the axial/angular split, the legend, the
//! exports; and the vertex tooltip's text.

use crate::polytope::{PolytopeIndices, Vertex};

use crate::app::color::rgb;
use crate::app::format::num;
use crate::app::model::{Actuator, Evaluation};
use crate::app::scene::palette;
use crate::app::{ManipulabApp, export_buttons};

fn summary_rows(
    ui: &mut egui::Ui,
    sym_m: &str,
    sym_d: &str,
    s: &PolytopeIndices,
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

pub(crate) fn readouts(app: &mut ManipulabApp, ui: &mut egui::Ui) {
    ui.heading("Indices");
    match &app.derived.evaluation().readout {
        Err(msg) => {
            ui.colored_label(ui.visuals().error_fg_color, format!("⚠ {msg}"));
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
                &r.units.volume,
                &r.units.speed,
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
                        &r.units.volume
                    ));
                });
            }
            if let Some(c) = &r.consistent {
                ui.add_space(4.0);
                ui.horizontal(|ui| {
                    ui.colored_label(rgb(palette::CONSISTENT), "■");
                    ui.strong("Consistent polytope");
                });
                summary_rows(ui, "m_c", "ι_c", c, &r.units.volume, &r.units.speed);
            } else if app.derived.shown().display.consistent {
                ui.label("Consistent polytope: unbounded or empty here");
            }
            if !r.parts.is_empty() {
                ui.add_space(4.0);
            }
            for p in &r.parts {
                let mut title = p.name.to_string();
                if let Some(first) = title.get_mut(..1) {
                    first.make_ascii_uppercase();
                }
                ui.strong(format!("{title} ({})", p.rows));
                ui.label(format!(
                    "m_{} = {} {}",
                    p.name,
                    num(p.indices.volume),
                    p.unit
                ));
                if p.indices.dim > 1 {
                    ui.label(format!("ζ_{} = {}", p.name, num(p.indices.dexterity)));
                }
            }
        }
    }
    ui.separator();
    ui.strong("Clearance");
    let margin = app.derived.shown().bodies.margin();
    match &app.derived.evaluation().clearance {
        Some(c) if c.distance < margin => {
            ui.colored_label(
                ui.visuals().error_fg_color,
                format!(
                    "⚠ interference: {} and {} are {} m apart (margin {} m)",
                    c.pair[0],
                    c.pair[1],
                    num(c.distance),
                    num(margin)
                ),
            );
        }
        Some(c) => {
            ui.label(format!(
                "min clearance {} m, {} – {}",
                num(c.distance),
                c.pair[0],
                c.pair[1]
            ))
            .on_hover_text("the smallest distance between two bodies that can touch (parry3d)");
        }
        None if !app.derived.shown().kind().declares_bodies() => {
            ui.label("this mechanism declares no bodies: nothing to check for interference");
        }
        None if let Some(e) = app.derived.shown().bodies_error() => {
            ui.colored_label(
                ui.visuals().error_fg_color,
                format!("⚠ body sizes: {e}; nothing is checked for interference"),
            );
        }
        None if app
            .derived
            .shown()
            .body_scene()
            .is_some_and(|sc| !sc.bodies.is_empty() && sc.pairs.is_empty()) =>
        {
            ui.label("no pair of its bodies is declared to be checked for interference");
        }
        None => {
            ui.label("no bodies at this pose (invalid geometry or sizes)");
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
    ui.weak("Hover a vertex of the mixed polytope to see the actuator speeds that make it, or any point of a polytope for the largest speed in that direction; click to pin it.");
    ui.separator();
    export_buttons::export_buttons(app, ui);
}

/// Tooltip text for a vertex: its position and each actuator's speed.
pub(crate) fn vertex_text(
    v: &Vertex,
    rows: &[String],
    acts: &[Actuator],
    e: &Evaluation,
) -> String {
    let unit = e.readout.as_ref().map_or("", |r| r.units.speed.as_str());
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vertex_text_names_each_actuator() {
        let s = crate::app::model::Settings::default();
        let e = s.evaluate();
        let v = e.velocity.as_ref().unwrap();
        let t = vertex_text(&v.boundary.vertices[0], &v.rows, &e.actuators, &e);
        assert_eq!(t.lines().count(), 7);
        assert!(t.contains("ḋ1") && t.contains("θ̇3") && t.contains("m/s"));
    }
}
