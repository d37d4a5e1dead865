//! Where plan requests go and events come from: the worker on a named
//! thread natively, a Web Worker in the browser (installed by the web
//! crate), or the worker's steps inside the frame as the fallback.

use web_time::Duration;

use crate::worker::{Event, Request, WorkerCore};

/// Where plan requests go and events come from.
pub trait PlannerBackend {
    /// Send a request.
    fn send(&mut self, request: Request);
    /// Events that have arrived since the last poll, in order.
    fn poll(&mut self) -> Vec<Event>;
    /// What runs the solver, for the status line.
    fn name(&self) -> &'static str;
}

/// The fallback: the worker's steps inside the frame, a few milliseconds
/// per frame.
pub struct InlineBackend {
    core: WorkerCore,
    queued: Vec<Event>,
    budget: Duration,
}

impl InlineBackend {
    /// A backend that works for `budget` per poll.
    pub fn new(budget: Duration) -> Self {
        Self {
            core: WorkerCore::new(),
            queued: Vec::new(),
            budget,
        }
    }
}

impl PlannerBackend for InlineBackend {
    fn send(&mut self, request: Request) {
        let ev = self.core.handle(request);
        self.queued.extend(ev);
    }
    fn poll(&mut self) -> Vec<Event> {
        let mut out = std::mem::take(&mut self.queued);
        out.extend(self.core.pump(self.budget));
        out
    }
    fn name(&self) -> &'static str {
        "in-frame steps"
    }
}

#[cfg(not(target_arch = "wasm32"))]
struct ThreadBackend(crate::worker::ThreadWorker);

#[cfg(not(target_arch = "wasm32"))]
impl PlannerBackend for ThreadBackend {
    fn send(&mut self, request: Request) {
        self.0.send(request);
    }
    fn poll(&mut self) -> Vec<Event> {
        self.0.poll()
    }
    fn name(&self) -> &'static str {
        "worker thread"
    }
}

/// The platform's backend: a named thread natively (in-frame steps if the
/// thread cannot start); in-frame steps in the browser unless the web crate
/// installs its Web Worker.
pub fn default_backend(ctx: &egui::Context) -> Box<dyn PlannerBackend> {
    #[cfg(not(target_arch = "wasm32"))]
    {
        let ctx = ctx.clone();
        match crate::worker::spawn(move || ctx.request_repaint()) {
            Ok(w) => Box::new(ThreadBackend(w)),
            Err(e) => {
                log::warn!("planner thread failed to start ({e}); planning in-frame");
                Box::new(InlineBackend::new(Duration::from_millis(6)))
            }
        }
    }
    #[cfg(target_arch = "wasm32")]
    {
        let _ = ctx;
        Box::new(InlineBackend::new(Duration::from_millis(6)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::model::Settings;
    use crate::app::plan::{Planning, Status, status_text};
    use crate::planning::{PlanSpec, Solvers};

    #[test]
    fn inline_backend_plans_and_ignores_old_jobs() {
        let ctx = egui::Context::default();
        let mut p = Planning::new();
        let mut spec = PlanSpec {
            stages: 6,
            levels: 9,
            solvers: Solvers::Both,
            ..PlanSpec::default()
        };
        spec.ga.generations = 10;
        p.set_backend(Box::new(InlineBackend::new(Duration::from_millis(50))));
        let s = Settings::default();
        p.start(&ctx, &spec, &s).unwrap();
        for _ in 0..1000 {
            p.poll();
            if p.run.status == Status::Done {
                break;
            }
        }
        assert_eq!(p.run.status, Status::Done);
        assert_eq!(p.run.plans.len(), 2);
        assert!(!p.run.ga.points.is_empty() && !p.run.dp.points.is_empty());
        assert!(
            p.run
                .grids
                .first()
                .is_some_and(|g| g.values.len() == 9 && g.times.len() == 7)
        );
        assert!(status_text(&p).starts_with("status: done"));
        // Bad settings start nothing.
        spec.stages = 0;
        assert!(p.start(&ctx, &spec, &s).unwrap_err().contains("stages"));
        assert_eq!(p.run.status, Status::Done);
    }

    /// Issue #13: a solver step that panics shows in the panel as the
    /// run's error; the next run plans normally.
    #[test]
    fn a_panicking_solver_is_reported_and_the_next_run_plans() {
        let ctx = egui::Context::default();
        let mut p = Planning::new();
        let mut spec = PlanSpec {
            stages: 6,
            levels: 9,
            solvers: Solvers::Ga,
            ..PlanSpec::default()
        };
        spec.ga.generations = 500;
        spec.ga.stall = 500;
        p.set_backend(Box::new(InlineBackend::new(Duration::from_millis(1))));
        let s = Settings::default();
        p.start(&ctx, &spec, &s).unwrap();
        p.poll();
        p.inject_fault(0);
        for _ in 0..1000 {
            p.poll();
            if p.run.status == Status::Done {
                break;
            }
        }
        assert_eq!(p.run.status, Status::Done);
        assert!(p.run.plans.is_empty());
        assert_eq!(p.run.errors.len(), 1, "{:?}", p.run.errors);
        assert!(p.run.errors[0].contains("panicked"), "{}", p.run.errors[0]);
        spec.ga.generations = 10;
        p.start(&ctx, &spec, &s).unwrap();
        for _ in 0..1000 {
            p.poll();
            if p.run.status == Status::Done {
                break;
            }
        }
        assert!(p.run.errors.is_empty(), "{:?}", p.run.errors);
        assert_eq!(p.run.plans.len(), 1);
    }
}
