//! The export buttons of the right panel: the index tables and the plans
//! (CSV, JSON), the 3D views (PNG). Each text is built only on a click.

use super::{ManipulabApp, Mode, View, export};

/// Export buttons: the index tables, the plans, the 3D views.
pub(crate) fn export_buttons(app: &mut ManipulabApp, ui: &mut egui::Ui) {
    egui::CollapsingHeader::new("Export")
        .default_open(true)
        .show(ui, |ui| {
            let kind = app.derived.shown().kind();
            let coords: Vec<String> = kind
                .task()
                .iter()
                .map(|t| format!("{}_{}", ascii_name(t.name.as_str()), t.unit))
                .collect();
            let coords: Vec<&str> = coords.iter().map(String::as_str).collect();
            let robot = kind.id();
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
                    app.runtime
                        .harness
                        .landmarks
                        .insert(short.to_owned(), b.rect);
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
                            export::index_json(job, &coords)
                        } else {
                            export::index_csv(job, &coords)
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
                    app.runtime
                        .harness
                        .landmarks
                        .insert(label.to_owned(), b.rect);
                    if b.clicked() {
                        app.request_png(ui.ctx(), view);
                    }
                }
            });
            if let Some(msg) = &app.runtime.share.export_message {
                ui.weak(msg);
            }
        });
}

/// A coordinate's name in ASCII, for a CSV header (`α` → `alpha`).
fn ascii_name(name: &str) -> String {
    name.chars()
        .map(|c| match c {
            'α' => "alpha".to_owned(),
            'β' => "beta".to_owned(),
            'γ' => "gamma".to_owned(),
            'θ' => "theta".to_owned(),
            'φ' => "phi".to_owned(),
            'ψ' => "psi".to_owned(),
            c => c.to_string(),
        })
        .collect()
}
