//! The planning mode's plots: the cost per generation, the joints, the
//! energy and `m` along the best path, and the meshgrid (paper Fig. 6a,
//! 8, 9).

use egui_plot::{HLine, Legend, Line, Plot, PlotImage, PlotPoint, PlotPoints, Points, VLine};

use crate::planning::{COORDS, Method};
use crate::worker::GridView;

use crate::app::color::heat_image;
use crate::app::format::num;
use crate::app::model::Excluded;
use crate::app::{a11y, fill};

/// At most about 2000 points of a long curve (every k-th and the last),
/// finite values only: plotting 50 000 generations would cost frames.
fn thin(points: &[[f64; 3]], i: usize) -> Vec<[f64; 2]> {
    let k = points.len().div_ceil(2000).max(1);
    let last = points.len().saturating_sub(1);
    points
        .iter()
        .enumerate()
        .filter(|&(j, q)| (j % k == 0 || j == last) && q[i].is_finite())
        .map(|(_, q)| [q[0], q[i]])
        .collect()
}

fn line(name: &str, pts: Vec<[f64; 2]>, color: egui::Color32) -> Line<'static> {
    Line::new(name.to_owned(), PlotPoints::from(pts))
        .color(color)
        .width(1.5)
}

fn grid_image(g: &GridView) -> egui::ColorImage {
    // x: stage, y: level.
    let (w, h) = (g.times.len(), g.values.len());
    let vals: Vec<Result<f64, Excluded>> = (0..w * h)
        .map(|c| {
            g.m.get(c % w)
                .and_then(|stage| stage.get(c / w))
                .copied()
                .flatten()
                .ok_or(Excluded::Unreachable)
        })
        .collect();
    heat_image(w, h, &vals).0
}

/// The bottom panel in planning mode: progress and the best path (paper
/// Fig. 6a, 8, 9).
pub(crate) fn plots(app: &mut crate::app::ManipulabApp, ui: &mut egui::Ui) {
    // Five side by side, or stacked (a narrow window).
    let stacked = app.plots_stack();
    let p = &mut app.planning;
    let grid_texture = &mut app.derived.plan_grid;
    let fills = app.runtime.device.gpu.as_ref().map(|g| &g.fills);
    // Five cells and the four gaps between them in the width there is (a
    // fifth of the width less a fixed margin overran it by the gaps).
    let gap = ui.spacing().item_spacing.x;
    let (w, h) = if stacked {
        (ui.available_width() - 12.0, 200.0)
    } else {
        (
            ((ui.available_width() - 4.0 * gap) / 5.0).floor().max(1.0),
            ui.available_height(),
        )
    };
    let cell = |ui: &mut egui::Ui, title: &str, add: &mut dyn FnMut(&mut egui::Ui)| {
        ui.allocate_ui_with_layout(
            egui::vec2(w, h),
            egui::Layout::top_down(egui::Align::LEFT),
            |ui| {
                // A long title or the meshgrid's buttons wrap or are cut
                // at the cell's edge: they do not widen it.
                ui.set_max_width(w);
                ui.add(egui::Label::new(title).truncate());
                add(ui);
            },
        );
    };
    let path = p.run.best_path().cloned();
    let t_now = p.playback.t;
    let palette = [
        egui::Color32::from_rgb(230, 140, 30),
        egui::Color32::from_rgb(60, 140, 220),
        egui::Color32::from_rgb(90, 180, 90),
        egui::Color32::from_rgb(200, 70, 160),
    ];
    let shown = p.grid_shown.min(p.run.grids.len().saturating_sub(1));
    if let Some(g) = p.run.grids.get(shown) {
        let ctx = ui.ctx();
        grid_texture.get_or_update((p.id, shown), |_| {
            ctx.load_texture("meshgrid", grid_image(g), egui::TextureOptions::NEAREST)
        });
    }
    crate::app::plot_row(ui, stacked, |ui| {
        cell(ui, "cost V per generation", &mut |ui| {
            let run = &p.run;
            let best: Vec<[f64; 2]> = run.ga.all_points().map(|q| [q[0], q[1]]).collect();
            let mut summary = a11y::curve_summary("generation", "GA-DP's best V", &best);
            if let Some(dp) = run.plan(Method::Dp) {
                summary.push_str(&format!(" DP's optimum: V = {}.", num(dp.cost)));
            }
            let shown = fill::show_plot(
                ui,
                fills,
                Plot::new("plan-cost")
                    .legend(Legend::default())
                    .custom_x_axes(vec![fill::x_axis("generation")])
                    .custom_y_axes(vec![fill::y_axis("V")])
                    .allow_scroll(false),
                |pl| {
                    let ga: Vec<[f64; 3]> = run.ga.all_points().copied().collect();
                    pl.line(line("GA-DP best", thin(&ga, 1), palette[0]).width(2.0));
                    pl.line(line("GA-DP mean", thin(&ga, 2), palette[1]));
                    if let Some(dp) = run.plan(Method::Dp) {
                        pl.hline(
                            HLine::new("DP optimum", dp.cost)
                                .color(palette[2])
                                .width(1.5),
                        );
                    }
                    if let Some(b) = run.plan(Method::Brute) {
                        pl.hline(HLine::new("brute force", b.cost).color(palette[3]));
                    }
                },
            );
            a11y::describe(
                ui.ctx(),
                &shown.response,
                "plot of the cost V per generation",
                &summary,
            );
        });
        let times = path.as_ref().map(|t| t.t.clone()).unwrap_or_default();
        cell(ui, "joints along the best path", &mut |ui| {
            let joints: Vec<String> = path.as_ref().map_or_else(Vec::new, |tr| {
                ["l1", "l2", "l3", "d"]
                    .iter()
                    .enumerate()
                    .map(|(j, name)| {
                        let pts: Vec<[f64; 2]> = times
                            .iter()
                            .zip(&tr.joints)
                            .map(|(&t, l)| [t, l[j]])
                            .collect();
                        a11y::curve_summary("t", name, &pts)
                    })
                    .collect()
            });
            let shown = fill::show_plot(
                ui,
                fills,
                Plot::new("plan-joints")
                    .legend(Legend::default())
                    .custom_x_axes(vec![fill::x_axis("t / s")])
                    .custom_y_axes(vec![fill::y_axis("m")])
                    .allow_scroll(false),
                |pl| {
                    if let Some(tr) = &path {
                        for (j, name) in ["l1", "l2", "l3", "d"].iter().enumerate() {
                            let pts = times
                                .iter()
                                .zip(&tr.joints)
                                .map(|(&t, l)| [t, l[j]])
                                .collect();
                            pl.line(line(name, pts, palette[j]));
                        }
                        pl.vline(VLine::new("", t_now).color(egui::Color32::GRAY));
                    }
                },
            );
            let summary = if joints.is_empty() {
                "No plan yet.".to_owned()
            } else {
                joints.join(" ")
            };
            a11y::describe(
                ui.ctx(),
                &shown.response,
                "plot of the joints along the best path",
                &summary,
            );
        });
        cell(ui, "V and ½|l̇|² along the path", &mut |ui| {
            let v_pts: Vec<[f64; 2]> = path.as_ref().map_or_else(Vec::new, |tr| {
                times
                    .iter()
                    .zip(&tr.cumulative_cost)
                    .map(|(&t, &c)| [t, c])
                    .collect()
            });
            let shown = fill::show_plot(
                ui,
                fills,
                Plot::new("plan-energy")
                    .legend(Legend::default())
                    .custom_x_axes(vec![fill::x_axis("t / s")])
                    // Two quantities, named by the legend; the ticks as
                    // every other plot's (egui_plot's own chose decimals by
                    // the range: "0.1" on the 0.05 line, "-0").
                    .custom_y_axes(vec![fill::y_axis("")])
                    .allow_scroll(false),
                |pl| {
                    if let Some(tr) = &path {
                        let v = times
                            .iter()
                            .zip(&tr.cumulative_cost)
                            .map(|(&t, &c)| [t, c])
                            .collect();
                        pl.line(line("V (cumulative)", v, palette[0]).width(2.0));
                        let ke = times
                            .iter()
                            .zip(&tr.rates)
                            .map(|(&t, r)| [t, 0.5 * r.iter().map(|x| x * x).sum::<f64>()])
                            .collect();
                        pl.line(line("½|l̇|² (pseudo kinetic energy)", ke, palette[1]));
                        pl.vline(VLine::new("", t_now).color(egui::Color32::GRAY));
                    }
                },
            );
            a11y::describe(
                ui.ctx(),
                &shown.response,
                "plot of the cumulative cost V along the path",
                &a11y::curve_summary("t", "V", &v_pts),
            );
        });
        cell(ui, "m along the path", &mut |ui| {
            let m_pts: Vec<[f64; 2]> = path.as_ref().map_or_else(Vec::new, |tr| {
                times
                    .iter()
                    .zip(&tr.manipulability)
                    .map(|(&t, &m)| [t, m])
                    .collect()
            });
            let shown = fill::show_plot(
                ui,
                fills,
                Plot::new("plan-m")
                    .custom_x_axes(vec![fill::x_axis("t / s")])
                    .custom_y_axes(vec![fill::y_axis("m")])
                    .allow_scroll(false),
                |pl| {
                    if let Some(tr) = &path {
                        let m = times
                            .iter()
                            .zip(&tr.manipulability)
                            .map(|(&t, &m)| [t, m])
                            .collect();
                        pl.line(line("m", m, palette[2]).width(2.0));
                        pl.vline(VLine::new("", t_now).color(egui::Color32::GRAY));
                    }
                },
            );
            a11y::describe(
                ui.ctx(),
                &shown.response,
                "plot of m along the best path",
                &a11y::curve_summary("t", "m", &m_pts),
            );
        });
        let title = match p.run.grids.get(shown) {
            Some(g) if p.run.grids.len() > 1 => {
                format!(
                    "meshgrid: m over t and {} (others at the start)",
                    COORDS[g.coord]
                )
            }
            Some(g) => format!("meshgrid: m over t and {} (Fig. 6a)", COORDS[g.coord]),
            None => "meshgrid (R, meshgrid only)".into(),
        };
        let mut pick = shown;
        let coords: Vec<usize> = p.run.grids.iter().map(|g| g.coord).collect();
        cell(ui, &title, &mut |ui| {
            if coords.len() > 1 {
                ui.horizontal_wrapped(|ui| {
                    for (i, &c) in coords.iter().enumerate() {
                        ui.selectable_value(&mut pick, i, format!("show {}", COORDS[c]));
                    }
                });
            }
            let grid = p.run.grids.get(shown);
            let summary = grid.map_or_else(
                || "No meshgrid: it is kept by the R and meshgrid-only runs.".to_owned(),
                |g| {
                    let m: Vec<f64> = g.m.iter().flatten().flatten().copied().collect();
                    let (lo, hi) = m
                        .iter()
                        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
                    let range = if m.is_empty() {
                        "no reachable node".to_owned()
                    } else {
                        format!("m from {} to {} at its {} reachable nodes", num(lo), num(hi), m.len())
                    };
                    format!(
                        "m over {} stages in t and {} levels of {}: {range}; the best path drawn over it.",
                        g.times.len(),
                        g.values.len(),
                        COORDS[g.coord]
                    )
                },
            );
            let shown = fill::show_plot(
                ui,
                fills,
                Plot::new("plan-grid")
                    .custom_x_axes(vec![fill::x_axis("t / s")])
                    .custom_y_axes(vec![fill::y_axis(grid.map_or("", |g| COORDS[g.coord]))])
                    .allow_scroll(false),
                |pl| {
                    let Some(g) = grid else { return };
                    if let (Some(tex), Some(&t1), Some(&v0), Some(&v1)) = (
                        grid_texture.get(),
                        g.times.last(),
                        g.values.first(),
                        g.values.last(),
                    ) {
                        let (nt, nv) = (g.times.len().max(2) as f64, g.values.len().max(2) as f64);
                        // Cells centred on the nodes.
                        let (dt, dv) = (t1 / (nt - 1.0), (v1 - v0) / (nv - 1.0));
                        #[allow(clippy::cast_possible_truncation)]
                        let size = egui::vec2((t1 + dt) as f32, (v1 - v0 + dv) as f32);
                        pl.image(PlotImage::new(
                            "m",
                            tex.id(),
                            PlotPoint::new(0.5 * t1, 0.5 * (v0 + v1)),
                            size,
                        ));
                    }
                    if let Some(tr) = &path {
                        let pts: Vec<[f64; 2]> = times
                            .iter()
                            .zip(&tr.poses)
                            .map(|(&t, x)| [t, x[g.coord]])
                            .collect();
                        pl.line(line("best path", pts.clone(), egui::Color32::WHITE).width(2.0));
                        pl.points(
                            Points::new("nodes", pts)
                                .radius(2.5)
                                .color(egui::Color32::WHITE),
                        );
                    }
                },
            );
            a11y::describe(ui.ctx(), &shown.response, "plot of the meshgrid", &summary);
        });
        p.grid_shown = pick;
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_curves_are_thinned_to_about_2000_points() {
        let pts: Vec<[f64; 3]> = (0..50_000).map(|j| [j as f64, 1.0, f64::NAN]).collect();
        let t = thin(&pts, 1);
        assert!((2000..=2001).contains(&t.len()), "{}", t.len());
        assert_eq!(t.last(), Some(&[49_999.0, 1.0]));
        assert!(thin(&pts, 2).is_empty(), "NaN is left out");
        assert_eq!(thin(&pts[..10], 1).len(), 10);
    }
}
