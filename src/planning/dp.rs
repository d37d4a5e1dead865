//! Exact dynamic programming on formulation R's meshgrid: Bellman's
//! recursion (paper eq. 6.4), one stage per step.

use super::PlanError;
use super::meshgrid::Grid;
use super::problem::{Fitness, Problem};
use super::solver::{Candidate, Method, RunState, Solver, StepReport, Termination};

/// DP over the meshgrid's states (paper sec. 6.4, eq. 6.4):
///
/// `J_0(s₀) = 0`, `J_{k+1}(s') = min_s [J_k(s) + c_k(s, s')]`,
///
/// where `c_k(s, s') = (½|l̇_k|² + n/m(x_k)) Δt` is the cost of the
/// transition from state `s` at node `k` to `s'` at node `k + 1`
/// ([`Grid::transition`]; +∞ where it breaks a limit). Each step solves
/// one stage; after the last the cheapest end state (or the start state,
/// with a fixed end) is traced back through the predecessors.
///
/// # Algorithm
/// `N · S^(2k)` transition evaluations for `N` stages and `S` levels of `k`
/// free coordinates at most (30 422 for the paper's β on 41 levels over
/// 20 stages: unreachable states are skipped); memory `N · S^k`
/// predecessors. The optimum is exact on the grid; ties go to the lowest
/// state index.
#[derive(Clone, Debug, Default)]
pub struct DynamicProgramming {
    /// `J_k(s)`: least cost to reach each state of the current stage.
    cost: Vec<f64>,
    /// `pred[k][s]`: predecessor of state `s` at node `k + 1`.
    pred: Vec<Vec<usize>>,
    /// Stages solved.
    stage: usize,
    /// Stages `N`.
    stages: usize,
    /// No state of the last stage solved is reachable.
    infeasible: bool,
}

/// What one DP stage did (before it becomes a [`StepReport`]).
#[derive(Clone, Debug, PartialEq)]
pub struct StageReport {
    /// Stage solved, from 1.
    pub stage: usize,
    /// Reachable states at its end node.
    pub reachable: usize,
    /// Transitions evaluated.
    pub transitions: u64,
    /// Mean `J_k` of the reachable states (+∞ if none).
    pub mean: f64,
    /// Worst `J_k` of the reachable states (+∞ if none).
    pub worst: f64,
    /// The cheapest state's path so far: its `J_k` and genome.
    pub best_partial: Option<(f64, Vec<u16>)>,
}

impl DynamicProgramming {
    /// A solver; [`Solver::init`] sets it up for a grid.
    pub fn new() -> Self {
        Self::default()
    }

    /// Solve the next stage (eq. 6.4).
    pub fn solve_stage(&mut self, g: &Grid) -> StageReport {
        let k = self.stage;
        let n_states = g.meshgrid.states();
        let last = k + 1 == g.meshgrid.scenario.stages;
        let mut next = vec![f64::INFINITY; n_states];
        let mut p = vec![usize::MAX; n_states];
        let mut evals = 0u64;
        for s2 in 0..n_states {
            if last && g.meshgrid.fixed_end && s2 != g.start {
                continue;
            }
            for (s, &cs) in self.cost.iter().enumerate() {
                if !cs.is_finite() {
                    continue;
                }
                evals += 1;
                if let Some((c, _)) = g.transition(k, s, s2) {
                    let v = cs + c.total();
                    if v < next[s2] {
                        next[s2] = v;
                        p[s2] = s;
                    }
                }
            }
        }
        self.pred.push(p);
        self.cost = next;
        self.stage += 1;
        let finite: Vec<f64> = self
            .cost
            .iter()
            .copied()
            .filter(|c| c.is_finite())
            .collect();
        let mut report = StageReport {
            stage: self.stage,
            reachable: finite.len(),
            transitions: evals,
            mean: f64::INFINITY,
            worst: f64::INFINITY,
            best_partial: None,
        };
        if finite.is_empty() {
            self.infeasible = true;
            return report;
        }
        report.mean = finite.iter().sum::<f64>() / finite.len() as f64;
        report.worst = finite.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        // Best partial path: back-track from the cheapest state.
        let (mut s, best) = self
            .cost
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(b.1))
            .map_or((g.start, f64::INFINITY), |(i, c)| (i, *c));
        let mut states = vec![s];
        for pk in self.pred.iter().rev() {
            s = pk[s];
            states.push(s);
        }
        states.reverse();
        report.best_partial = Some((best, g.genome(&states)));
        report
    }
}

impl Solver for DynamicProgramming {
    fn method(&self) -> Method {
        Method::Dp
    }

    fn init(&mut self, problem: &Problem) -> Result<(), PlanError> {
        let Problem::Meshgrid(g) = problem else {
            return Err(PlanError::NotApplicable(
                "DP needs formulation R's meshgrid; formulation P and the gain variant have a continuous state — use ga or brute".into(),
            ));
        };
        let mut cost = vec![f64::INFINITY; g.meshgrid.states()];
        cost[g.start] = 0.0;
        *self = Self {
            cost,
            pred: Vec::new(),
            stage: 0,
            stages: g.meshgrid.scenario.stages,
            infeasible: false,
        };
        Ok(())
    }

    fn steps(&self) -> usize {
        self.stages
    }

    fn step(&mut self, problem: &Problem, _state: &RunState) -> StepReport {
        let Problem::Meshgrid(g) = problem else {
            // init refuses other problems; a foreign one ends the run.
            self.infeasible = true;
            return StepReport {
                mean: f64::NAN,
                worst: f64::NAN,
                evaluations: 0,
                candidate: None,
                partial: None,
            };
        };
        let r = self.solve_stage(g);
        let partial = r.best_partial.map(|(cost, genome)| Candidate {
            fitness: Fitness::feasible(cost),
            genome,
        });
        StepReport {
            mean: r.mean,
            worst: r.worst,
            evaluations: r.transitions,
            // The complete path, only now: the optimum.
            candidate: partial.clone().filter(|_| self.stage == self.stages),
            partial,
        }
    }

    fn terminate(&self, _state: &RunState) -> Option<Termination> {
        if self.infeasible {
            Some(Termination::Infeasible)
        } else if self.stage >= self.stages {
            Some(Termination::Converged)
        } else {
            None
        }
    }
}
