//! Presenting: the guided tour's panel and steps, and the keys a
//! presenter's clicker and keyboard send (PageDown/PageUp and the arrows
//! step the tour, `F` toggles full screen).

use super::ManipulabApp;
use super::tour::{self, Tour};

/// A tour being given: the tour and where it stands.
pub(super) struct TourRun {
    pub(super) tour: Tour,
    /// The step shown (0-based).
    pub(super) step: usize,
    /// The step is still to be entered (its state applied, its plan
    /// started) on the next frame.
    pending: bool,
}

impl ManipulabApp {
    /// Start `tour` at `step` (0-based; past the end is the last step).
    /// The step is entered on the next frame.
    pub fn start_tour(&mut self, tour: Tour, step: usize) {
        let step = step.min(tour.steps.len().saturating_sub(1));
        self.runtime.presenter.tour = Some(TourRun {
            tour,
            step,
            pending: true,
        });
    }

    /// The tour being given and its step (0-based), if any.
    pub fn tour(&self) -> Option<(&Tour, usize)> {
        self.runtime
            .presenter
            .tour
            .as_ref()
            .map(|r| (&r.tour, r.step))
    }

    /// Go to step `step` of the tour (0-based, clamped); nothing without
    /// a tour.
    pub fn tour_go(&mut self, step: usize) {
        if let Some(r) = &mut self.runtime.presenter.tour {
            let step = step.min(r.tour.steps.len().saturating_sub(1));
            if step != r.step {
                r.step = step;
                r.pending = true;
            }
        }
    }

    /// Step forward or back by `by` steps.
    fn tour_step_by(&mut self, by: isize) {
        if let Some((_, k)) = self.tour() {
            self.tour_go(k.saturating_add_signed(by));
        }
    }

    /// End the tour; the app stays as the last step left it.
    pub fn leave_tour(&mut self) {
        self.runtime.presenter.tour = None;
    }

    /// Enter the tour's step if it is pending: the step's state over the
    /// defaults (the UI scale stays the presenter's, the cameras go back
    /// to their defaults unless the step sets them), the animations from
    /// the start, and the step's plan started in the worker.
    pub(super) fn enter_tour_step(&mut self, ctx: &egui::Context) {
        let Some(run) = &mut self.runtime.presenter.tour else {
            return;
        };
        if !std::mem::take(&mut run.pending) {
            return;
        }
        let step = run.tour.steps[run.step].clone();
        self.planning.reset_run();
        self.animation = self.fresh_animation();
        self.runtime.presenter.playback_pose = None;
        self.derived.forget_framing(false);
        let mut state = step.state;
        state.ui_scale = self.state.ui_scale;
        // A step that does not choose a theme keeps the presenter's.
        if state.theme == super::Theme::System {
            state.theme = self.state.theme;
        }
        self.state.robot_camera = None;
        self.state.velocity_camera = None;
        self.apply_state(state);
        if step.run_plan {
            let (spec, settings) = (self.state.plan.clone(), self.state.settings.clone());
            if let Err(e) = self.planning.start(ctx, &spec, &settings) {
                self.planning.message = Some(e);
            }
        }
    }

    /// The presenter's keys: `F` toggles full screen; in a tour,
    /// PageDown, → and ↓ step forward, PageUp, ← and ↑ back, Home and End
    /// go to the first and last step. Keys typed into a text field are
    /// the field's; the arrows are a focused slider's.
    pub(super) fn presenter_keys(&mut self, ctx: &egui::Context) {
        use egui::{Key, Modifiers};
        // F1 types nothing: it opens the key map from a text field too.
        if ctx.input_mut(|i| i.consume_key(Modifiers::NONE, Key::F1)) {
            self.runtime.presenter.help_open = !self.runtime.presenter.help_open;
        }
        if ctx.text_edit_focused() {
            return;
        }
        let arrows = ctx.memory(|m| m.focused().is_none());
        let pressed = |keys: &[Key]| {
            ctx.input_mut(|i| {
                keys.iter()
                    .filter(|&&k| {
                        let arrow = matches!(
                            k,
                            Key::ArrowLeft | Key::ArrowRight | Key::ArrowUp | Key::ArrowDown
                        );
                        (arrows || !arrow) && i.consume_key(Modifiers::NONE, k)
                    })
                    .count()
                    > 0
            })
        };
        if pressed(&[Key::F]) {
            self.runtime.share.host.toggle_fullscreen(ctx);
        }
        // Escape leaves what is over the app, the topmost first: the key
        // map, then the drawers, then the tour.
        if ctx.input_mut(|i| i.consume_key(Modifiers::NONE, Key::Escape)) {
            if self.runtime.presenter.help_open {
                self.runtime.presenter.help_open = false;
            } else if self.runtime.layout.drawers.iter().any(|d| *d) {
                self.runtime.layout.drawers = [false; 2];
            } else if self.runtime.presenter.tour.is_some() {
                self.leave_tour();
            }
        }
        if self.runtime.presenter.tour.is_none() {
            return;
        }
        if pressed(&[Key::PageDown, Key::ArrowRight, Key::ArrowDown]) {
            self.tour_step_by(1);
        }
        if pressed(&[Key::PageUp, Key::ArrowLeft, Key::ArrowUp]) {
            self.tour_step_by(-1);
        }
        if pressed(&[Key::Home]) {
            self.tour_go(0);
        }
        if pressed(&[Key::End]) {
            self.tour_go(usize::MAX);
        }
    }

    /// The tour's panel: the step's number, title and text, Back, Next
    /// and Leave.
    pub(super) fn tour_panel(&mut self, ui: &mut egui::Ui) {
        let Some(run) = &self.runtime.presenter.tour else {
            return;
        };
        let (n, k) = (run.tour.steps.len(), run.step);
        let step = &run.tour.steps[k];
        let (title, text) = (step.title.clone(), step.text.clone());
        let tour_title = run.tour.title.clone();
        let mut go: Option<isize> = None;
        let mut leave = false;
        ui.add_space(2.0);
        ui.horizontal_wrapped(|ui| {
            let back = ui
                .add_enabled(k > 0, egui::Button::new("← Back"))
                .on_hover_text("the previous step (PageUp, ←)");
            let counter = ui.strong(format!("{} / {n}", k + 1));
            let next = ui
                .add_enabled(k + 1 < n, egui::Button::new("Next →"))
                .on_hover_text("the next step (PageDown, →)");
            for (name, r) in [
                ("tour back", &back),
                ("tour counter", &counter),
                ("tour next", &next),
            ] {
                self.runtime.harness.landmarks.insert(name.into(), r.rect);
            }
            if back.clicked() {
                back.surrender_focus();
                go = Some(-1);
            }
            if next.clicked() {
                next.surrender_focus();
                go = Some(1);
            }
            ui.label(egui::RichText::new(title).heading().strong());
            if !tour_title.is_empty() {
                ui.weak(format!("· {tour_title}"));
            }
            let end = ui
                .button("Leave the tour")
                .on_hover_text("keep this view and end the tour");
            self.runtime
                .harness
                .landmarks
                .insert("tour leave".into(), end.rect);
            leave = end.clicked();
        });
        let body = ui.label(egui::RichText::new(text).size(15.0));
        self.runtime
            .harness
            .landmarks
            .insert("tour text".into(), body.rect);
        ui.weak(
            "PageDown or → next · PageUp or ← back · F full screen · each step has its own link",
        );
        ui.add_space(2.0);
        if let Some(by) = go {
            self.tour_step_by(by);
            // Entered on the next frame.
            ui.ctx().request_repaint();
        }
        if leave {
            self.leave_tour();
        }
    }

    /// The tour menu of the top bar: start the built-in tour, or save the
    /// view as a step of one's own.
    pub(super) fn tour_menu(&mut self, ui: &mut egui::Ui) {
        let menu = ui.menu_button("Tour", |ui| {
            let start = ui
                .button("Start the guided tour")
                .on_hover_text("the paper's argument in ten steps; PageDown/PageUp step through it");
            self.runtime.harness.landmarks.insert("tour start".into(), start.rect);
            if start.clicked() {
                ui.ctx().request_repaint();
                match tour::builtin() {
                    Ok(t) => self.start_tour(t, 0),
                    Err(e) => self.add_notice(&format!("⚠ {e}")),
                }
                ui.close();
            }
            let save = ui.button("Save this view as a tour step").on_hover_text(
                "a step of a tour file of your own (JSON): load the file with ?tour=URL or --tour FILE",
            );
            if save.clicked() {
                let text = tour::step_json("A title", "Two or three sentences.", &self.state);
                self.save_text("tour-step.json", "application/json", &text);
                ui.close();
            }
        });
        self.runtime
            .harness
            .landmarks
            .insert("Tour".into(), menu.response.rect);
    }
}
