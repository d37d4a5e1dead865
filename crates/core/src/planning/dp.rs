//! Exact dynamic programming on formulation R's meshgrid: Bellman's
//! recursion (paper eq. 6.4), one stage per step.

use super::PlanError;
use super::meshgrid::Grid;
use super::problem::{Fitness, Problem};
use super::solver::{Candidate, Method, RunState, Solver, StepReport, Termination};

/// Stages with fewer source × target pairs than this are solved on one
/// thread.
const PARALLEL_TRANSITIONS: usize = 100_000;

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
/// At most `N · S^(2k)` transition evaluations for `N` stages and `S`
/// levels of `k` free coordinates; unreachable states are skipped and a
/// window on one joint's rate limit skips the transitions that cannot be
/// feasible (see [`DynamicProgramming::solve_stage`]). Memory `N · S^k`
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

    /// Solve the next stage (eq. 6.4): [`relax`] from the reachable states
    /// to every state (to the start state alone on a fixed end's last
    /// stage).
    pub fn solve_stage(&mut self, g: &Grid) -> StageReport {
        let k = self.stage;
        let n_states = g.meshgrid.states();
        let last = k + 1 == g.meshgrid.scenario.stages;
        let sources: Vec<(usize, f64)> = self
            .cost
            .iter()
            .enumerate()
            .filter(|(_, c)| c.is_finite())
            .map(|(s, &c)| (s, c))
            .collect();
        let solved: Vec<(f64, usize, u64)> = if last && g.meshgrid.fixed_end {
            let mut all = vec![(f64::INFINITY, usize::MAX, 0); n_states];
            all[g.start] = relax(g, k, &sources, &[g.start])[0];
            all
        } else {
            let targets: Vec<usize> = (0..n_states).collect();
            relax(g, k, &sources, &targets)
        };
        let evals = solved.iter().map(|t| t.2).sum::<u64>();
        let next: Vec<f64> = solved.iter().map(|t| t.0).collect();
        let p: Vec<usize> = solved.iter().map(|t| t.1).collect();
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

/// One stage of Bellman's recursion (eq. 6.4) from `sources` (state and
/// least cost so far at node `k`) to each of `targets` (states at node
/// `k + 1`): per target, the least cost, its predecessor state
/// (`usize::MAX` if none) and the transitions looked at.
///
/// # Pruning (exact)
/// A transition is feasible only if every joint rate lies within its
/// limit, in particular one chosen joint's: `l_j(s') − l_j(s)` within
/// `[min_j, max_j]·Δt`. The sources are sorted by `l_j` once, and each
/// target looks only at the sources in that window (a binary search),
/// widened by a relative 1e-9 so that it holds every transition the stage
/// cost accepts; every other joint's window rejects before a rate is
/// computed, and the stage cost
/// ([`Scenario::stage_cost`](super::Scenario::stage_cost), the same
/// arithmetic as [`Grid::transition`]) decides. The joint chosen is the
/// one whose window is narrowest against its spread over the sources.
/// What depends on a source alone (its joints, `m`, cost so far) is
/// gathered once beside its sort key. Targets are independent: natively a
/// stage of at least [`PARALLEL_TRANSITIONS`] pairs is solved on all cores
/// (rayon), in the browser on one. Ties go to the lowest source state, as
/// in the plain double loop.
pub fn relax(
    g: &Grid,
    k: usize,
    sources: &[(usize, f64)],
    targets: &[usize],
) -> Vec<(f64, usize, u64)> {
    /// A reachable source state, with what its transitions need.
    struct Source {
        key: f64,
        state: usize,
        joints: [f64; 4],
        m: f64,
        cost: f64,
    }
    let sc = &g.meshgrid.scenario;
    let dt = sc.dt();
    let node = |at: usize, s: usize| {
        g.nodes
            .get(at)
            .and_then(|n| n.get(s))
            .and_then(Option::as_ref)
    };
    let mut list: Vec<Source> = sources
        .iter()
        .filter(|(_, c)| c.is_finite())
        .filter_map(|&(s, cost)| {
            node(k, s).map(|n| Source {
                key: 0.0,
                state: s,
                joints: n.joints,
                m: n.m,
                cost,
            })
        })
        .collect();
    let ratio = |j: usize| {
        let (lo, hi) = list
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), q| {
                (lo.min(q.joints[j]), hi.max(q.joints[j]))
            });
        (hi - lo) / ((sc.limits[j].max - sc.limits[j].min) * dt).max(f64::MIN_POSITIVE)
    };
    let ratios: [f64; 4] = std::array::from_fn(ratio);
    let sort_joint = (0..4)
        .max_by(|&a, &b| ratios[a].total_cmp(&ratios[b]))
        .unwrap_or(0);
    for q in &mut list {
        q.key = q.joints[sort_joint];
    }
    list.sort_by(|a, b| a.key.total_cmp(&b.key));
    // Every joint's admissible change `l(s') − l(s)` over the stage, widened
    // by a relative 1e-9.
    let windows: [(f64, f64); 4] = std::array::from_fn(|j| {
        let l = sc.limits[j];
        let scale = list
            .iter()
            .map(|q| q.joints[j].abs())
            .fold(0.0, f64::max)
            .max(l.max.abs().max(l.min.abs()) * dt);
        let slack = 1e-9 * (1.0 + scale);
        (l.min * dt - slack, l.max * dt + slack)
    });
    // Joints whose window can reject a candidate: not the sort joint (its
    // window chose the candidates), not one no source differs in (the
    // prescribed cylinder; the stage cost still checks it).
    let active: Vec<usize> = (0..4)
        .filter(|&j| j != sort_joint && ratios[j] > 0.0)
        .collect();
    let (wlo, whi) = windows[sort_joint];
    let solve_target = |s2: usize| -> (f64, usize, u64) {
        let Some(b) = node(k + 1, s2).map(|n| n.joints) else {
            return (f64::INFINITY, usize::MAX, 0);
        };
        // l_j(s) ∈ [l_j(s') − max·Δt, l_j(s') − min·Δt].
        let from = list.partition_point(|q| q.key < b[sort_joint] - whi);
        let to = list.partition_point(|q| q.key <= b[sort_joint] - wlo);
        let (mut best, mut arg, mut evals) = (f64::INFINITY, usize::MAX, 0u64);
        for q in &list[from..to] {
            let inside = active.iter().all(|&j| {
                let d = b[j] - q.joints[j];
                d >= windows[j].0 && d <= windows[j].1
            });
            if !inside {
                continue;
            }
            evals += 1;
            let rate: [f64; 4] = std::array::from_fn(|i| (b[i] - q.joints[i]) / dt);
            if let Some(c) = sc.stage_cost(&rate, q.m) {
                let v = q.cost + c.total();
                if v < best || (v == best && q.state < arg) {
                    best = v;
                    arg = q.state;
                }
            }
        }
        (best, arg, evals)
    };
    let parallel = targets.len().saturating_mul(list.len()) >= PARALLEL_TRANSITIONS;
    crate::parallel::map_slice(targets, parallel, |&s2| solve_target(s2))
}

/// The optimum of Bellman's recursion (eq. 6.4) restricted to a corridor:
/// at each node, the states whose free coordinate `f` lies within
/// `widths[f]` levels of `path`'s (one state per node, from the start
/// state; `usize::MAX` frees a coordinate entirely). The local step of the
/// memetic GA-DP ([`super::GaParams::refine`]): exact within the corridor,
/// so the result is never worse than `path` itself. Solved by [`relax`],
/// stage by stage. Returns the cost, the state path and the transitions
/// looked at, or `None` when no path through the corridor is feasible.
pub fn corridor_optimum(
    g: &Grid,
    path: &[usize],
    widths: &[usize],
) -> Option<(f64, Vec<usize>, u64)> {
    let m = &g.meshgrid;
    let stages = m.scenario.stages;
    if path.len() != stages + 1 {
        return None;
    }
    let levels = m.levels;
    let nf = m.free.len();
    let digits = |s: usize| -> Vec<usize> {
        (0..nf)
            .map(|f| (s / levels.pow(f as u32)) % levels)
            .collect()
    };
    // The corridor's states at node k (the start, and a fixed end, alone).
    let corridor = |k: usize| -> Vec<usize> {
        if k == 0 || (k == stages && m.fixed_end) {
            return vec![path[k]];
        }
        let centre = digits(path[k]);
        let mut out = vec![0usize];
        let mut mul = 1;
        for (f, c) in centre.into_iter().enumerate() {
            let w = widths.get(f).copied().unwrap_or(0);
            let lo = c.saturating_sub(w);
            let hi = c.saturating_add(w).min(levels - 1);
            out = out
                .iter()
                .flat_map(|&s| (lo..=hi).map(move |l| s + l * mul))
                .collect();
            mul *= levels;
        }
        out.sort_unstable();
        out
    };
    let mut states = corridor(0);
    let mut cost: Vec<f64> = vec![0.0; states.len()];
    let mut preds: Vec<Vec<usize>> = Vec::with_capacity(stages);
    let mut layers = vec![states.clone()];
    let mut evals = 0u64;
    for k in 0..stages {
        let next_states = corridor(k + 1);
        let sources: Vec<(usize, f64)> = states.iter().copied().zip(cost.iter().copied()).collect();
        let solved = relax(g, k, &sources, &next_states);
        evals += solved.iter().map(|t| t.2).sum::<u64>();
        // Predecessors as indices into this node's corridor.
        preds.push(
            solved
                .iter()
                .map(|t| states.binary_search(&t.1).unwrap_or(usize::MAX))
                .collect(),
        );
        cost = solved.iter().map(|t| t.0).collect();
        states = next_states;
        layers.push(states.clone());
    }
    let (mut i, best) = cost
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map(|(i, c)| (i, *c))?;
    if !best.is_finite() {
        return None;
    }
    let mut out = vec![layers[stages][i]];
    for k in (0..stages).rev() {
        i = preds[k][i];
        out.push(layers[k][i]);
    }
    out.reverse();
    Some((best, out, evals))
}
