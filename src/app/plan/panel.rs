//! The planning mode's panels: the setup and the Run/Pause/Stop controls
//! (left), the status, the finished plans, the playback and the exports
//! (right).

// The widgets' ranges are the model's own bounds, so a loaded setup is
// shown as it is (a narrower range would clamp it silently) and the
// validation's message names what is too large.
use crate::planning::{
    COORDS, Formulation, MAX_GENERATIONS, MAX_POPULATION, MAX_STAGES, Method, PlanSpec, Solvers,
    Variant, Xi,
};
use crate::robots::pu3rpr::TaskPart;

use super::run::{Planning, Status, method_name};
use crate::app::format::num;
use crate::app::format::small;

/// The left panel in planning mode.
pub(crate) fn controls(app: &mut crate::app::ManipulabApp, ui: &mut egui::Ui) {
    let active = app.planning.is_active();
    ui.heading("Trajectory planning");
    ui.label(
        "PU-3RPR along z = 0.5 + 0.1t, α = πt/18, β = 0 (sec. 8.3); cost V = ∫(½|l̇|² + n/m) dt.",
    );
    ui.horizontal(|ui| {
        for (label, n) in [("Sec. 8.3, n = 0", 0.0), ("Sec. 8.3, n = 1", 1.0)] {
            if ui
                .add_enabled(!active, egui::Button::new(label))
                .on_hover_text("The paper's scenario: β free on 41 levels, 20 stages")
                .clicked()
            {
                app.state.plan = PlanSpec::paper(n);
            }
        }
    });
    let check = Planning::validate(&app.state.plan, &app.state.settings);
    if let Err(msg) = &check {
        ui.colored_label(ui.visuals().error_fg_color, format!("⚠ {msg}"));
    }
    ui.horizontal_wrapped(|ui| {
        let status = app.planning.run.status;
        let run = ui.add_enabled(check.is_ok() && !active, egui::Button::new("Run"));
        app.runtime.harness.landmarks.insert("Run".into(), run.rect);
        if run.clicked() {
            let ctx = ui.ctx().clone();
            app.planning.message = app
                .planning
                .start(&ctx, &app.state.plan, &app.state.settings)
                .err();
        }
        if status == Status::Paused {
            if ui.button("Resume").clicked() {
                app.planning.resume();
            }
        } else if ui
            .add_enabled(status == Status::Running, egui::Button::new("Pause"))
            .clicked()
        {
            app.planning.pause();
        }
        if ui.add_enabled(active, egui::Button::new("Stop")).clicked() {
            app.planning.stop();
        }
        if ui.button("Reset plan").clicked() {
            app.planning.reset_run();
        }
    });
    if let Some(m) = &app.planning.message {
        ui.colored_label(ui.visuals().error_fg_color, format!("⚠ {m}"));
    }
    ui.separator();
    ui.add_enabled_ui(!active, |ui| spec_controls(&mut app.state.plan, ui));
    ui.separator();
    ui.weak("Robot and joint speed limits: the PU-3RPR settings of the Explore mode.");
}

fn spec_controls(s: &mut PlanSpec, ui: &mut egui::Ui) {
    ui.horizontal(|ui| {
        ui.label("Formulation");
        ui.selectable_value(&mut s.formulation, Formulation::R, "R (pose)")
            .on_hover_text("Redundancy in the pose: free coordinates on a meshgrid (Fig. 6a)");
        ui.selectable_value(&mut s.formulation, Formulation::P, "P (printed)")
            .on_hover_text("As printed: null-space term k_d (I − J_f⁺J_f) ξ (eq. 6.2, 8.13)");
    });
    match s.formulation {
        Formulation::R => {
            ui.horizontal(|ui| {
                ui.label("Variant");
                ui.selectable_value(&mut s.variant, Variant::Meshgrid, "meshgrid");
                ui.selectable_value(&mut s.variant, Variant::Gain, "one gain")
                    .on_hover_text("ṙ = k_d ∂m/∂r with one scalar k_d");
            });
            ui.horizontal(|ui| {
                ui.label("Free");
                for (c, name) in COORDS.iter().enumerate() {
                    ui.checkbox(&mut s.free[c], *name).on_hover_text(
                        "Free coordinates are chosen by the planner; the others follow the path",
                    );
                }
            });
            let prescribed: Vec<&str> = (0..3).filter(|&c| !s.free[c]).map(|c| COORDS[c]).collect();
            ui.weak(format!(
                "prescribed: {}",
                if prescribed.is_empty() {
                    "none".into()
                } else {
                    prescribed.join(", ")
                }
            ));
            if s.variant == Variant::Meshgrid {
                for (c, name) in COORDS.iter().enumerate() {
                    if s.free[c] {
                        let unit = if c == 0 { "m" } else { "rad" };
                        ui.horizontal(|ui| {
                            ui.label(format!("{name} range"));
                            ui.add(
                                egui::DragValue::new(&mut s.ranges[c][0])
                                    .speed(0.01)
                                    .max_decimals(4)
                                    .prefix("from "),
                            );
                            ui.add(
                                egui::DragValue::new(&mut s.ranges[c][1])
                                    .speed(0.01)
                                    .max_decimals(4)
                                    .prefix("to ")
                                    .suffix(format!(" {unit}")),
                            );
                        });
                    }
                }
                ui.checkbox(&mut s.fixed_end, "end fixed at the start level");
            }
        }
        Formulation::P => {
            ui.weak("z, α and β all prescribed");
            ui.horizontal(|ui| {
                ui.label("ξ");
                ui.selectable_value(&mut s.xi, Xi::Ones, "(1,1,1,1)");
                ui.selectable_value(&mut s.xi, Xi::Gradient, "∇_l m");
            });
            ui.checkbox(&mut s.per_stage, "one k_d per stage");
        }
    }
    if !s.is_meshgrid() {
        ui.horizontal(|ui| {
            ui.label("k_d range");
            ui.add(
                egui::DragValue::new(&mut s.kd_range[0])
                    .speed(0.01)
                    .max_decimals(4)
                    .prefix("from "),
            );
            ui.add(
                egui::DragValue::new(&mut s.kd_range[1])
                    .speed(0.01)
                    .max_decimals(4)
                    .prefix("to "),
            );
        });
    }
    egui::Grid::new("plan-numbers")
        .num_columns(2)
        .show(ui, |ui| {
            let n = egui::DragValue::new(&mut s.n)
                .speed(0.05)
                .range(0.0..=1e6)
                .max_decimals(4);
            row(ui, "n (weight of n/m)", n);
            row(
                ui,
                "stages N",
                egui::DragValue::new(&mut s.stages).range(0..=MAX_STAGES),
            );
            let levels = if s.is_meshgrid() {
                "levels S"
            } else {
                "k_d levels"
            };
            row(
                ui,
                levels,
                egui::DragValue::new(&mut s.levels).range(0..=usize::from(u16::MAX)),
            );
            let l = ui.label("index m");
            egui::ComboBox::from_id_salt("plan-index")
                .selected_text(part_name(s.part))
                .show_ui(ui, |ui| {
                    for p in [TaskPart::Volume, TaskPart::Axial, TaskPart::Angular] {
                        ui.selectable_value(&mut s.part, p, part_name(p));
                    }
                })
                .response
                .labelled_by(l.id);
            ui.end_row();
            let l = ui.label("method");
            egui::ComboBox::from_id_salt("plan-method")
                .selected_text(solvers_name(s.solvers))
                .show_ui(ui, |ui| {
                    for m in [Solvers::Ga, Solvers::Dp, Solvers::Both, Solvers::Brute] {
                        ui.selectable_value(&mut s.solvers, m, solvers_name(m));
                    }
                })
                .response
                .labelled_by(l.id);
            ui.end_row();
        });
    egui::CollapsingHeader::new("GA parameters")
        .default_open(true)
        .show(ui, |ui| {
            let g = &mut s.ga;
            egui::Grid::new("ga-numbers").num_columns(2).show(ui, |ui| {
                row(
                    ui,
                    "population",
                    egui::DragValue::new(&mut g.population).range(0..=MAX_POPULATION),
                );
                row(
                    ui,
                    "generations",
                    egui::DragValue::new(&mut g.generations).range(0..=MAX_GENERATIONS),
                );
                row(
                    ui,
                    "crossover rate",
                    egui::DragValue::new(&mut g.crossover)
                        .speed(0.01)
                        .range(0.0..=1.0),
                );
                row(
                    ui,
                    "mutation rate",
                    egui::DragValue::new(&mut g.mutation)
                        .speed(0.005)
                        .range(0.0..=1.0),
                );
                row(
                    ui,
                    "elitism",
                    egui::DragValue::new(&mut g.elitism).range(0..=MAX_POPULATION),
                );
                row(
                    ui,
                    "stall generations",
                    egui::DragValue::new(&mut g.stall).range(0..=MAX_GENERATIONS),
                );
                row(ui, "seed", egui::DragValue::new(&mut g.seed));
                row(
                    ui,
                    "refine (levels)",
                    egui::DragValue::new(&mut g.refine).range(0..=100),
                );
            });
            ui.weak(if g.refine == 0 {
                "refine 0: the paper's plain GA (sec. 7)"
            } else {
                "memetic GA-DP: corridor DPs refine the best path when the GA stalls; 0 for the paper's plain GA"
            });
        });
}

/// A grid row: a label and the widget it names (for screen readers too).
fn row(ui: &mut egui::Ui, name: &str, widget: impl egui::Widget) {
    let l = ui.label(name);
    ui.add(widget).labelled_by(l.id);
    ui.end_row();
}

fn part_name(p: TaskPart) -> &'static str {
    match p {
        TaskPart::Volume => "volume (m·rad²/s³)",
        TaskPart::Axial => "axial part (m/s)",
        TaskPart::Angular => "angular part (rad²/s²)",
    }
}

fn solvers_name(s: Solvers) -> &'static str {
    match s {
        Solvers::Ga => "GA-DP",
        Solvers::Dp => "DP (exact)",
        Solvers::Both => "both: DP, then GA-DP",
        Solvers::Brute => "brute force (tiny grids)",
    }
}

/// The status line of the run.
pub fn status_text(p: &Planning) -> String {
    let run = &p.run;
    let running = run
        .job
        .as_ref()
        .map(|j| j.spec.solvers.methods())
        .unwrap_or_default()
        .into_iter()
        .rev()
        .find(|&m| run.curve(m).steps_received() > 0);
    let step = |m: Method| {
        let c = run.curve(m);
        format!("{} step {}/{}", method_name(m), c.steps_received(), c.steps)
    };
    match run.status {
        Status::Idle => "status: idle".into(),
        Status::Running => match running {
            Some(m) => format!("status: running, {}", step(m)),
            None => "status: running, building the meshgrid".into(),
        },
        Status::Paused => match running {
            Some(m) => format!("status: paused, {}", step(m)),
            None => "status: paused".into(),
        },
        Status::Stopped => {
            let confirmed = p.stop_trace.is_some_and(|t| t.confirmed);
            format!(
                "status: stopped after {} steps{}",
                run.events,
                if confirmed { " (worker confirmed)" } else { "" }
            )
        }
        Status::Done => format!("status: done, {} steps", run.events),
    }
}

/// The right panel in planning mode: status, results, playback, export.
pub(crate) fn readouts(app: &mut crate::app::ManipulabApp, ui: &mut egui::Ui) {
    let stable_text = app.runtime.harness.stable_text;
    let p = &mut app.planning;
    ui.heading("Plan");
    ui.label(status_text(p));
    if let Some(name) = p.backend_name() {
        ui.weak(format!("solver runs in: {name}"));
    }
    if let Some(m) = [Method::Ga, Method::Dp, Method::Brute]
        .into_iter()
        .find(|&m| p.run.curve(m).steps_received() > 0 && p.run.plan(m).is_none())
        && p.is_active()
    {
        let c = p.run.curve(m);
        #[allow(clippy::cast_precision_loss)]
        let f = c.steps_received() as f32 / c.steps.max(1) as f32;
        ui.add(egui::ProgressBar::new(f.min(1.0)).text(method_name(m)));
    }
    for e in &p.run.errors {
        ui.colored_label(ui.visuals().error_fg_color, format!("⚠ {e}"));
    }
    for plan in &p.run.plans {
        ui.add_space(4.0);
        ui.strong(format!(
            "{}: V = {}",
            method_name(plan.method),
            num(plan.cost)
        ));
        ui.label(format!("∫ ½|l̇|² dt = {} m²/s", num(plan.kinetic_energy)));
        ui.label(format!("∫ n/m dt = {}", num(plan.manipulability_term)));
        if !plan.kd.is_empty() && plan.kd.len() <= 4 {
            let kd: Vec<String> = plan.kd.iter().map(|&k| num(k)).collect();
            ui.label(format!("k_d = {}", kd.join(", ")));
        }
        let wall = if stable_text {
            "– ms".to_owned()
        } else {
            format!("{:.1} ms", plan.wall_ms)
        };
        ui.label(format!(
            "{} evaluations, {} steps, {wall}",
            plan.evaluations, plan.steps
        ));
        let e = plan.trajectory.tracking_error;
        ui.weak(format!(
            "tracking error: z {} m, α {} rad, β {} rad",
            small(e[0]),
            small(e[1]),
            small(e[2])
        ));
        if let Some(v) = &plan.variant {
            ui.weak(v);
        }
        for r in &plan.remarks {
            ui.colored_label(ui.visuals().warn_fg_color, format!("note: {r}"));
        }
    }
    let mut check_with_dp = false;
    // A finished GA-DP run on a meshgrid without DP beside it: offer the
    // exact check.
    if p.run.plan(Method::Ga).is_some()
        && p.run.plan(Method::Dp).is_none()
        && !p.is_active()
        && !p.run.grids.is_empty()
    {
        ui.add_space(4.0);
        check_with_dp = ui
            .button("DP: run to check")
            .on_hover_text(
                "Runs DP, then GA-DP again with the same seed (the same path), and shows the gap",
            )
            .clicked();
    }
    if let (Some(ga), Some(dp)) = (p.run.plan(Method::Ga), p.run.plan(Method::Dp)) {
        ui.add_space(4.0);
        let gap = ga.cost - dp.cost;
        ui.label(format!(
            "GA-DP − DP = {} ({:.2} %), {} vs {} evaluations",
            num(gap),
            100.0 * gap / dp.cost.abs().max(f64::MIN_POSITIVE),
            ga.evaluations,
            dp.evaluations
        ));
    }
    if p.run.best_path().is_some() {
        ui.separator();
        ui.strong("Playback");
        ui.horizontal(|ui| {
            let label = if p.playback.playing {
                "Pause playback"
            } else {
                "Play path"
            };
            if ui.button(label).clicked() {
                p.playback.playing = !p.playback.playing;
            }
            ui.add(
                egui::Slider::new(&mut p.playback.t, 0.0..=1.0)
                    .text("t")
                    .suffix(" s"),
            );
        });
    }
    if check_with_dp {
        app.state.plan.solvers = Solvers::Both;
        let ctx = ui.ctx().clone();
        app.planning.message = app
            .planning
            .start(&ctx, &app.state.plan, &app.state.settings)
            .err();
    }
    ui.separator();
    crate::app::export_buttons::export_buttons(app, ui);
}
