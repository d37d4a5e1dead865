//! Mechanism files in the app: opening one (a file picker in the
//! browser, a path natively, a file dropped on the window, the bundled
//! examples, `manipulab app --mechanism FILE`, `?mechanism=URL`), the
//! robot selector that lists them beside the built-ins, and the editor
//! that shows a file's text, marks the line of its error and re-evaluates
//! as the text changes (docs/MECHANISM-FILES.md).

use super::ManipulabApp;
use super::model::Shown;

/// The mechanisms of assets/mechanisms/, bundled: (file name, text).
pub const EXAMPLES: [(&str, &str); 11] = [
    (
        "3rpr.toml",
        include_str!("../../assets/mechanisms/3rpr.toml"),
    ),
    (
        "3rps.toml",
        include_str!("../../assets/mechanisms/3rps.toml"),
    ),
    (
        "3prs.toml",
        include_str!("../../assets/mechanisms/3prs.toml"),
    ),
    (
        "rpc3.toml",
        include_str!("../../assets/mechanisms/rpc3.toml"),
    ),
    (
        "pu3rpr.toml",
        include_str!("../../assets/mechanisms/pu3rpr.toml"),
    ),
    (
        "fivebar-pr.toml",
        include_str!("../../assets/mechanisms/fivebar-pr.toml"),
    ),
    (
        "fivebar-rr.toml",
        include_str!("../../assets/mechanisms/fivebar-rr.toml"),
    ),
    (
        "delta-4.toml",
        include_str!("../../assets/mechanisms/delta-4.toml"),
    ),
    (
        "gough-stewart.toml",
        include_str!("../../assets/mechanisms/gough-stewart.toml"),
    ),
    (
        "hexapod-rus.toml",
        include_str!("../../assets/mechanisms/hexapod-rus.toml"),
    ),
    (
        "hexapod-mixed.toml",
        include_str!("../../assets/mechanisms/hexapod-mixed.toml"),
    ),
];

/// The editor's state: the text being typed, and its error.
#[derive(Default)]
pub(crate) struct Editor {
    /// Shown.
    pub open: bool,
    /// The text as typed (applied to the mechanism when it compiles).
    draft: String,
    /// Which file the draft is of (its name), to start anew on another.
    of: Option<String>,
    /// The draft's error, in one line, and its line in the text.
    error: Option<(String, Option<usize>)>,
    /// A line to bring into view at the next frame (the error's, asked by
    /// its "Go to line" button).
    scroll_to: Option<usize>,
    /// A path typed in the native "Open" field.
    #[cfg(not(target_arch = "wasm32"))]
    path: String,
}

/// The line an error of file `name` names (`name:LINE:COL: …`).
fn error_line(message: &str, name: &str) -> Option<usize> {
    let rest = message.strip_prefix(name)?.strip_prefix(':')?;
    rest.split(':').next()?.trim().parse().ok()
}

impl ManipulabApp {
    /// Open a mechanism file's text and show it (Explore mode); its error,
    /// in one line, when it cannot be read.
    ///
    /// # Errors
    /// The file's error.
    pub fn open_mechanism(&mut self, name: &str, text: &str) -> Result<(), String> {
        match self.state.settings.add_file(name, text) {
            Ok(()) => {
                self.state.mode = super::state::Mode::Explore;
                self.runtime.editor.of = None;
                self.derived.forget_framing(false);
                self.refresh();
                Ok(())
            }
            Err(e) => {
                self.add_notice(&format!("⚠ {e}"));
                Err(e)
            }
        }
    }

    /// Files dropped on the window, natively: each opened as a mechanism
    /// file, read through the bounded reader. (In the browser the page
    /// takes the drop and hands the file to [`Self::open_mechanism`].)
    pub(crate) fn take_dropped_files(&mut self, ctx: &egui::Context) {
        let dropped = ctx.input_mut(|i| std::mem::take(&mut i.raw.dropped_files));
        #[cfg(not(target_arch = "wasm32"))]
        for f in dropped {
            let path = f.path().to_path_buf();
            let name = path.display().to_string();
            match crate::textfile::read_bounded(&path, crate::described::MAX_FILE) {
                Ok(t) => {
                    let _ = self.open_mechanism(&name, &t);
                }
                Err(e) => self.add_notice(&format!("⚠ {name}: {e}")),
            }
        }
        #[cfg(target_arch = "wasm32")]
        drop(dropped);
    }
}

/// The robot selector: the built-ins, the loaded files, the bundled
/// examples and a way to open a file.
pub(crate) fn selector(app: &mut ManipulabApp, ui: &mut egui::Ui) {
    let s = &mut app.state.settings;
    ui.horizontal_wrapped(|ui| {
        for r in Shown::builtins() {
            ui.selectable_value(&mut s.robot, r, r.label());
        }
        let titles: Vec<(u8, String, String)> = s
            .files
            .iter()
            .enumerate()
            .filter_map(|(k, f)| {
                let m = f.kind()?;
                Some((
                    u8::try_from(k).ok()?,
                    crate::mechanism::Mechanism::title(&m).to_owned(),
                    f.name.clone(),
                ))
            })
            .collect();
        for (k, title, name) in titles {
            ui.selectable_value(&mut s.robot, Shown::File(k), title)
                .on_hover_text(format!("mechanism file {name}"));
        }
    });
    ui.horizontal_wrapped(|ui| {
        let mut open: Option<(&str, &str)> = None;
        ui.menu_button("Examples", |ui| {
            for (name, text) in EXAMPLES {
                let title = text
                    .lines()
                    .find_map(|l| l.strip_prefix("name = \""))
                    .map_or(name, |t| t.trim_end_matches('"'));
                if ui.button(title).clicked() {
                    open = Some((name, text));
                    ui.close();
                }
            }
        })
        .response
        .on_hover_text(
            "mechanisms from the literature written as mechanism files (assets/mechanisms/)",
        );
        if let Some((name, text)) = open {
            let _ = app.open_mechanism(name, text);
        }
        if app.runtime.share.host.has_file_picker() {
            // The browser's file picker: the page reads the file and
            // hands it to the app (web/index.html).
            if ui
                .button("Open file…")
                .on_hover_text("a mechanism file (TOML); or drop one on the window")
                .clicked()
            {
                app.runtime.share.host.open_file_picker();
            }
        }
        if app.state.settings.current_file().is_some() {
            let label = if app.runtime.editor.open {
                "Hide the file"
            } else {
                "Edit the file"
            };
            if ui.button(label).clicked() {
                app.runtime.editor.open = !app.runtime.editor.open;
            }
        }
    });
    if app.runtime.share.host.shares_links() {
        left_out(app, ui);
    }
    #[cfg(not(target_arch = "wasm32"))]
    ui.horizontal(|ui| {
        let label = ui.label("File");
        let r = ui
            .add(
                egui::TextEdit::singleline(&mut app.runtime.editor.path)
                    .hint_text("path to a mechanism file")
                    .desired_width(150.0),
            )
            .labelled_by(label.id);
        let go = ui.button("Open").clicked()
            || (r.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter)));
        if go && !app.runtime.editor.path.trim().is_empty() {
            let path = std::path::PathBuf::from(app.runtime.editor.path.trim());
            match crate::textfile::read_bounded(&path, crate::described::MAX_FILE) {
                Ok(text) => {
                    let _ = app.open_mechanism(&path.display().to_string(), &text);
                }
                Err(e) => app.add_notice(&format!("⚠ {}: {e}", path.display())),
            }
        }
    });
}

/// The files the page's link leaves out (too big for an address): said,
/// and each offered as a download to send with the link.
fn left_out(app: &mut ManipulabApp, ui: &mut egui::Ui) {
    let files: Vec<(String, usize, super::model::FileText)> = app
        .link_leaves_out()
        .iter()
        .filter_map(|&(k, chars)| {
            let f = app.state.settings.files.get(k)?;
            Some((f.name.clone(), chars, f.text.clone()))
        })
        .collect();
    for (name, chars, text) in files {
        let short = name.rsplit(['/', '\\']).next().unwrap_or(&name).to_owned();
        ui.horizontal_wrapped(|ui| {
            ui.colored_label(
                ui.visuals().warn_fg_color,
                format!(
                    "⚠ The link names {short} without its text: {} characters, and a link carries at most {}.",
                    super::format::count(chars),
                    super::format::count(super::persist::MAX_LINK_CHARS),
                ),
            );
            if ui
                .button(format!("Save {short}"))
                .on_hover_text("the file itself, to send with the link")
                .clicked()
            {
                app.save_text(&short, "application/toml", &text);
            }
        });
    }
}

/// The editor window of the mechanism file shown: its text, the line of
/// its error marked, re-evaluated as the text changes.
pub(crate) fn editor(app: &mut ManipulabApp, ctx: &egui::Context) {
    if !app.runtime.editor.open {
        return;
    }
    let Some(file) = app.state.settings.current_file().cloned() else {
        app.runtime.editor.open = false;
        return;
    };
    let ed = &mut app.runtime.editor;
    if ed.of.as_deref() != Some(file.name.as_str()) {
        ed.of = Some(file.name.clone());
        ed.draft = file.text.to_string();
        ed.error = None;
    }
    let mut open = true;
    let mut changed = false;
    let error_at = ed.error.as_ref().and_then(|(_, l)| *l);
    egui::Window::new(format!("Mechanism file: {}", file.name))
        .open(&mut open)
        .default_size([520.0, 560.0])
        .vscroll(false)
        .show(ctx, |ui| {
            let ed = &mut app.runtime.editor;
            match &ed.error {
                Some((e, line)) => {
                    ui.colored_label(ui.visuals().error_fg_color, format!("⚠ {e}"));
                    ui.horizontal_wrapped(|ui| {
                        ui.label("The views show the file's last text that compiled.");
                        if let Some(n) = *line
                            && ui.button(format!("Go to line {n}")).clicked()
                        {
                            ed.scroll_to = Some(n);
                        }
                    });
                }
                None => {
                    ui.label(
                        "Compiled: the views show this text. The format: docs/MECHANISM-FILES.md.",
                    );
                }
            }
            ui.separator();
            let mut layouter = |ui: &egui::Ui, text: &dyn egui::TextBuffer, wrap: f32| {
                let mut job = egui::text::LayoutJob::default();
                let font = egui::TextStyle::Monospace.resolve(ui.style());
                let color = ui.visuals().text_color();
                let mark = egui::Color32::from_rgba_unmultiplied(220, 50, 40, 70);
                for (k, line) in text.as_str().split_inclusive('\n').enumerate() {
                    let mut format = egui::TextFormat::simple(font.clone(), color);
                    if error_at == Some(k + 1) {
                        format.background = mark;
                    }
                    job.append(line, 0.0, format);
                }
                job.wrap.max_width = wrap;
                ui.fonts_mut(|f| f.layout_job(job))
            };
            let label = ui.label("The file's text (TOML):");
            egui::ScrollArea::vertical().show(ui, |ui| {
                let out = egui::TextEdit::multiline(&mut ed.draft)
                    .code_editor()
                    .desired_width(f32::INFINITY)
                    .desired_rows(30)
                    .layouter(&mut layouter)
                    .show(ui);
                if let Some(n) = ed.scroll_to.take() {
                    // The first character of line n, where the galley has it.
                    let at: usize = ed
                        .draft
                        .split_inclusive('\n')
                        .take(n.saturating_sub(1))
                        .map(|l| l.chars().count())
                        .sum();
                    let rect = out
                        .galley
                        .pos_from_cursor(egui::text::CCursor::new(at))
                        .translate(out.galley_pos.to_vec2());
                    ui.scroll_to_rect(rect, Some(egui::Align::Center));
                    app.runtime
                        .harness
                        .landmarks
                        .insert("editor line shown".into(), rect);
                }
                let r = out.response.response.clone().labelled_by(label.id);
                app.runtime
                    .harness
                    .landmarks
                    .insert("mechanism editor".into(), r.rect);
                changed = r.changed();
            });
        });
    if changed {
        let draft = app.runtime.editor.draft.clone();
        app.runtime.editor.error = match app.state.settings.edit_file(&draft) {
            Ok(()) => None,
            Err(e) => {
                let line = error_line(&e, &file.name);
                Some((e, line))
            }
        };
        app.refresh();
    }
    if !open {
        app.runtime.editor.open = false;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_examples_compile_and_errors_name_their_line() {
        for (name, text) in EXAMPLES {
            assert!(
                crate::described::Described::from_text(text, name).is_ok(),
                "{name}"
            );
        }
        assert_eq!(error_line("m.toml:12:3: unknown name", "m.toml"), Some(12));
        assert_eq!(error_line("m.toml: group: wrong", "m.toml"), None);
    }

    /// A task of one coordinate (a linear axis driven by one slider): its
    /// measure is a length (the slider's range of speeds times dx/ds),
    /// its view a segment, its plot along its one coordinate, and no map.
    #[test]
    fn a_task_of_one_coordinate_has_a_length_and_no_map() {
        let text = r#"
name = "Linear axis"
id = "axis"
source = "A test's own: a carriage on a rail"
description = "A carriage on a rail, driven by a slider geared 2:1."

[[task]]
name = "x"
unit = "m"
kind = "axial"
range = [-0.5, 0.5]

[[group]]
name = "slider"
kind = "prismatic"
actuator = [
    { name = "ṡ", joint = "slider", coordinate = "2 * x", speed = 0.5 },
]

[[draw]]
sphere = "[x, 0, 0]"
size = 0.02
"#;
        let mut s = crate::app::model::Settings::default();
        s.add_file("axis.toml", text).unwrap();
        assert_eq!(s.pose().len(), 1);
        let e = s.evaluate();
        let r = e.readout.as_ref().unwrap();
        // ẋ = ṡ / 2 over ṡ ∈ ±0.5: a segment of length 0.5.
        assert!((r.indices.summary.volume - 0.5).abs() < 1e-12, "{r:?}");
        assert!((r.indices.summary.mu_min - 0.25).abs() < 1e-12);
        let v = e.velocity.as_ref().unwrap();
        assert_eq!(v.rows.len(), 1);
        assert_eq!(v.mixed_mesh.edges.len(), 1);
        assert_eq!(crate::app::plot_jobs::axes(&s), (0, None));
        let mut jobs = crate::app::plot_jobs::PlotJobs::default();
        jobs.sync(&s);
        jobs.finish();
        assert!(jobs.map.is_none());
        assert!(
            jobs.along_z
                .as_ref()
                .unwrap()
                .cells
                .iter()
                .all(Result::is_ok)
        );
    }

    /// Every bundled file opens and evaluates, whatever its count of task
    /// coordinates (2, 3, 4, 6): one pose value per coordinate, readouts
    /// equal to the core's per-pose entry (the command line's `index`),
    /// each part's, a velocity view of at most 3 rows (a projection, said
    /// so, above 3), and plots over coordinates it has.
    #[test]
    fn every_example_opens_whatever_its_count_of_coordinates() {
        use crate::indices::PolytopeKind;
        use crate::mechanism::Measure;
        for (name, text) in EXAMPLES {
            let mut s = crate::app::model::Settings::default();
            s.add_file(name, text).unwrap();
            let m = s.mechanism().unwrap();
            let n = m.task().len();
            assert_eq!(s.pose().len(), n, "{name}");
            assert_eq!(s.pose_ranges().len(), n, "{name}");
            let e = s.evaluate();
            let r = e.readout.as_ref().unwrap_or_else(|e| panic!("{name}: {e}"));
            let limits = s.limits();
            let measure = Measure::new(&*m, &limits, PolytopeKind::Sum, None).unwrap();
            let want = m.indices(&s.pose(), &measure).unwrap();
            let rel = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs());
            assert!(rel(r.indices.summary.volume, want.summary.volume), "{name}");
            assert!(rel(r.indices.summary.mu_min, want.summary.mu_min), "{name}");
            assert!(rel(r.indices.summary.mu_max, want.summary.mu_max), "{name}");
            assert_eq!(r.parts.len(), m.parts().len(), "{name}");
            let v = e.velocity.as_ref().unwrap();
            assert_eq!(v.rows.len(), n.min(3), "{name}");
            assert_eq!(v.projection.is_some(), n > 3, "{name}");
            assert!(v.mixed.volume() > 0.0, "{name}");
            if n > 3 {
                // The view's polytope is the projection of the whole's on
                // its rows: its volume is that part's.
                let rows = &s.view_parts()[0].1;
                let part = m
                    .parts()
                    .iter()
                    .position(|p| p.rows[..] == rows[..])
                    .unwrap();
                assert!(
                    rel(v.mixed.volume(), r.parts[part].indices.volume),
                    "{name}"
                );
            }
            // Picking a direction: the largest speed along ẋ in the view's
            // polytope (the part's, above 3), the mixed polytope's support.
            let pick = crate::app::explore::pick::exit(
                v,
                crate::app::explore::pick::PickTarget::Mixed,
                [1.0, 0.0, 0.0],
            )
            .unwrap_or_else(|| panic!("{name}: no exit along the first row"));
            assert!(
                pick.speed > 0.0 && pick.speed <= v.mixed.support([1.0, 0.0, 0.0]) * (1.0 + 1e-12)
            );
            let (along, plane) = crate::app::plot_jobs::axes(&s);
            assert!(along < n && plane.is_none_or(|[a, b]| a < n && b < n && a != b));
            let mut jobs = crate::app::plot_jobs::PlotJobs::default();
            jobs.sync(&s);
            jobs.finish();
            let z = jobs.along_z.as_ref().unwrap();
            assert!(
                z.cells.iter().any(Result::is_ok),
                "{name}: no pose along {along} measured"
            );
        }
    }
}
