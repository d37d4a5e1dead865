//! [`Planner`], the executor (argmin's `Executor`): it owns the problem and
//! a [`Solver`], keeps the best genome, counts evaluations, keeps the clock
//! and the reason the run ended, reports [`Progress`] and tells its
//! [`Observer`]s.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use serde::{Deserialize, Serialize};
use web_time::Instant;

use super::PlanError;
use super::brute::BruteForce;
use super::dp::DynamicProgramming;
use super::ga::{GaParams, GeneticAlgorithm};
use super::observer::{Observer, ObserverMode, Progress};
use super::problem::Problem;
use super::scenario::Trajectory;
use super::solver::{Candidate, Method, RunState, Solver, Termination};

/// A finished plan.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// Solver used.
    pub method: Method,
    /// `V = kinetic_energy + manipulability_term`.
    pub cost: f64,
    /// `∫ ½|l̇|² dt`, m²/s.
    pub kinetic_energy: f64,
    /// `∫ n/m dt`.
    pub manipulability_term: f64,
    /// Objective evaluations (GA-DP, brute force) or transition
    /// evaluations (DP; the transitions whose stage cost was computed).
    /// The memetic GA-DP adds its corridor DPs' transitions. GA-DP counts
    /// distinct genomes while its bounded
    /// cache ([`super::GenomeCache`]: at most 200 000 genomes, fewer for
    /// genomes of more than 40 genes) holds them all; beyond that a genome
    /// dropped from the cache and met again is counted again (evaluation is
    /// deterministic: the plan is the same).
    pub evaluations: u64,
    /// Wall time, ms.
    pub wall_ms: f64,
    /// Steps taken.
    pub steps: usize,
    /// The decision: levels per stage, or `k_d` levels.
    pub genome: Vec<u16>,
    /// `k_d` per gene (formulation P and the gain variant).
    pub kd: Vec<f64>,
    /// Poses, joints, rates, `m` and cumulative `V` along the path.
    pub trajectory: Trajectory,
    /// Why the solver stopped (`None` in plans saved before it was
    /// recorded).
    #[serde(default)]
    pub termination: Option<Termination>,
    /// Which variant of the method ran (GA-DP: memetic or plain), if it
    /// has variants.
    #[serde(default)]
    pub variant: Option<String>,
    /// What a user should know beside the result: a path on the edge of a
    /// free range, a GA-DP run that stopped on its stall limit.
    #[serde(default)]
    pub remarks: Vec<String>,
}

type Observers = Vec<(Box<dyn Observer + Send>, ObserverMode)>;

/// The executor: a problem, a solver and the run's state. Call
/// [`step`](Self::step) until [`is_done`](Self::is_done), then take
/// [`result`](Self::result); or [`run`](Self::run) to the end.
pub struct Planner {
    problem: Arc<Problem>,
    solver: Box<dyn Solver>,
    state: RunState,
    termination: Option<Termination>,
    start: Instant,
    observers: Observers,
}

impl Planner {
    /// Set up a solver by method: [`DynamicProgramming`],
    /// [`GeneticAlgorithm`] with `params`, or [`BruteForce`].
    ///
    /// # Errors
    /// DP on a problem without a meshgrid, brute force beyond 10⁶
    /// genomes, bad GA parameters.
    pub fn new(
        problem: Arc<Problem>,
        method: Method,
        params: &GaParams,
    ) -> Result<Self, PlanError> {
        let solver: Box<dyn Solver> = match method {
            Method::Dp => Box::new(DynamicProgramming::new()),
            Method::Ga => Box::new(GeneticAlgorithm::new(params.clone())),
            Method::Brute => Box::new(BruteForce::new()),
        };
        Self::with_solver(problem, solver)
    }

    /// Drive any solver ([`Solver::init`] runs here).
    ///
    /// # Errors
    /// What the solver's `init` refuses.
    pub fn with_solver(
        problem: Arc<Problem>,
        mut solver: Box<dyn Solver>,
    ) -> Result<Self, PlanError> {
        solver.init(&problem)?;
        Ok(Self {
            problem,
            solver,
            state: RunState::default(),
            termination: None,
            start: Instant::now(),
            observers: Vec::new(),
        })
    }

    /// Add an observer that hears as often as `mode` says (argmin's
    /// `add_observer`).
    #[must_use]
    pub fn add_observer(
        mut self,
        observer: impl Observer + Send + 'static,
        mode: ObserverMode,
    ) -> Self {
        self.observers.push((Box::new(observer), mode));
        self
    }

    /// The solver.
    pub fn method(&self) -> Method {
        self.solver.method()
    }

    /// Whether the solver has finished (or was cancelled).
    pub fn is_done(&self) -> bool {
        self.termination.is_some()
    }

    /// Why the run ended (`None` while it goes on).
    pub fn termination(&self) -> Option<Termination> {
        self.termination
    }

    /// The best complete genome so far.
    pub fn best(&self) -> Option<&Candidate> {
        self.state.best.as_ref()
    }

    /// Evaluations so far (see [`Plan::evaluations`]).
    pub fn evaluations(&self) -> u64 {
        self.state.evaluations
    }

    /// Stop: no further step does any work. No effect once finished.
    pub fn cancel(&mut self) {
        if self.termination.is_none() {
            self.finish(Termination::Cancelled);
        }
    }

    fn finish(&mut self, t: Termination) {
        self.termination = Some(t);
        for (o, _) in &mut self.observers {
            o.observe_final(t);
        }
    }

    /// Keep `c` if strictly better than the best; whether it was.
    fn consider(&mut self, c: Candidate) -> bool {
        if self
            .state
            .best
            .as_ref()
            .is_none_or(|b| c.fitness.better(&b.fitness))
        {
            self.state.best = Some(c);
            self.state.best_step = self.state.step;
            return true;
        }
        false
    }

    /// One bounded piece of work and its progress event; `None` once done.
    pub fn step(&mut self) -> Option<Progress> {
        if self.is_done() {
            return None;
        }
        if self.state.step == 0 {
            let (method, steps) = (self.solver.method(), self.solver.steps());
            for (o, _) in &mut self.observers {
                o.observe_init(method, steps);
            }
        }
        self.state.step += 1;
        let report = self.solver.step(&self.problem, &self.state);
        self.state.evaluations += report.evaluations;
        let improved = report.candidate.is_some_and(|c| self.consider(c));
        let termination = self.solver.terminate(&self.state);
        let (best, best_genome) = match (report.partial, &self.state.best) {
            (Some(p), _) => (p.fitness.value(), p.genome),
            (None, Some(b)) => (b.fitness.value(), b.genome.clone()),
            (None, None) => (f64::INFINITY, Vec::new()),
        };
        let progress = Progress {
            step: self.state.step,
            steps: self.solver.steps(),
            best,
            mean: report.mean,
            worst: report.worst,
            best_genome,
            evaluations: self.state.evaluations,
            elapsed_ms: self.start.elapsed().as_secs_f64() * 1e3,
            termination,
        };
        for (o, mode) in &mut self.observers {
            if mode.wants(progress.step, improved) {
                o.observe_step(&progress);
            }
        }
        if let Some(t) = termination {
            self.finish(t);
        }
        Some(progress)
    }

    /// The finished plan.
    ///
    /// # Errors
    /// Not finished, cancelled, or no feasible path exists.
    pub fn result(&self) -> Result<Plan, PlanError> {
        let termination = match self.termination {
            None => return Err(PlanError::Input("the solver has not finished".into())),
            Some(Termination::Cancelled) => return Err(PlanError::Cancelled),
            Some(t) => t,
        };
        let Some(Candidate {
            fitness: fit,
            genome,
        }) = &self.state.best
        else {
            return Err(PlanError::Infeasible(
                "no path through the meshgrid respects the joint and speed limits".into(),
            ));
        };
        let infeasible = || {
            PlanError::Infeasible(format!(
                "no feasible path found: the best candidate breaks a joint or speed limit on {} stage(s)",
                fit.infeasible.max(1)
            ))
        };
        if fit.infeasible > 0 {
            return Err(infeasible());
        }
        let trajectory = self.problem.trajectory(genome).ok_or_else(infeasible)?;
        let mut remarks = self.problem.edge_remarks(genome);
        match termination {
            Termination::Stalled => remarks.push(
                "GA-DP stopped on its stall limit (no better path for that many generations): not proven optimal; DP or a longer run can check".into(),
            ),
            Termination::Limit => remarks.push(
                "GA-DP stopped on its generation limit: not proven optimal; DP or a longer run can check".into(),
            ),
            _ => {}
        }
        Ok(Plan {
            variant: self.solver.variant(&self.problem),
            remarks,
            method: self.solver.method(),
            cost: trajectory.cost.total(),
            kinetic_energy: trajectory.cost.kinetic,
            manipulability_term: trajectory.cost.manipulability,
            evaluations: self.state.evaluations,
            wall_ms: self.start.elapsed().as_secs_f64() * 1e3,
            steps: self.state.step,
            kd: self.problem.kd(genome),
            genome: genome.clone(),
            trajectory,
            termination: Some(termination),
        })
    }

    /// Drive to the end, calling `observe` after every step (beside the
    /// observers added, each as often as its mode says) and checking
    /// `cancel` before every step, so a cancel stops within one step.
    ///
    /// # Errors
    /// As [`result`](Self::result): cancelled, or no feasible path.
    pub fn run(
        &mut self,
        cancel: &AtomicBool,
        mut observe: impl FnMut(&Progress),
    ) -> Result<Plan, PlanError> {
        while !self.is_done() {
            if cancel.load(Ordering::Relaxed) {
                self.cancel();
                break;
            }
            if let Some(p) = self.step() {
                observe(&p);
            }
        }
        self.result()
    }
}
