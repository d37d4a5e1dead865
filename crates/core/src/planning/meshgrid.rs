//! Formulation R on its meshgrid (paper Fig. 6a): the problem
//! ([`Meshgrid`]), the grid with every node evaluated ([`Grid`]), and the
//! genome encoding of a path on it ([`Grid::states`], [`Grid::genome`]).

use serde::{Deserialize, Serialize};

use super::PlanError;
use super::scenario::{COORDS, CostParts, Scenario, Trajectory};
use crate::polytope::P3;

/// Most states per stage a meshgrid may have (`S^k`).
pub const MAX_STATES: usize = 10_000;

/// Bytes one meshgrid node takes with the solver's tables (its pose,
/// joints and index, the DP's cost and predecessor): an estimate for the
/// memory bound, measured as `size_of::<Option<Node>>()` plus 16.
pub const NODE_BYTES: usize = 88;

/// Most memory a meshgrid may take: 512 MB, about 5800 states over 1000
/// stages.
pub const MAX_GRID_BYTES: usize = 512_000_000;

/// Formulation R — redundancy in the pose: some coordinates follow the
/// desired path, the free ones (default β) are chosen on a meshgrid of `S`
/// levels over `N` stages (paper Fig. 6a). Joint rates are always
/// consistent: `l̇_k = (l(x_{k+1}) − l(x_k))/Δt`, the secant of the inverse
/// kinematics, which equals `J(x̄) ẋ` at an intermediate pose (and the
/// Euler `J(x_k) ẋ_k` to `O(Δt)`). A transition that breaks a joint or
/// speed limit is infeasible.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Meshgrid {
    /// The common problem.
    pub scenario: Scenario,
    /// Free pose coordinates (0 = z, 1 = α, 2 = β) and their ranges (m for
    /// z, rad for α and β).
    pub free: Vec<(usize, [f64; 2])>,
    /// Levels per free coordinate, `S ≥ 2`.
    pub levels: usize,
    /// End state: free (default), or fixed at the start level.
    pub fixed_end: bool,
}

/// One node of the meshgrid: pose, joints and `m`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Node {
    /// Pose `(z, α, β)`, m and rad.
    pub pose: P3,
    /// Joints `(l_1, l_2, l_3, d)`, m.
    pub joints: [f64; 4],
    /// `m` at the pose (in the unit of the chosen part).
    pub m: f64,
}

/// The meshgrid with every node evaluated once: what DP, GA-DP and brute
/// force search.
#[derive(Clone, Debug)]
pub struct Grid {
    /// The problem.
    pub meshgrid: Meshgrid,
    /// `nodes[k][s]`: stage k, state s (`None` where out of reach).
    pub nodes: Vec<Vec<Option<Node>>>,
    /// The start state.
    pub start: usize,
}

impl Meshgrid {
    /// The paper's default: β free on 41 levels over [−0.35, 0.35] rad.
    pub fn beta(scenario: Scenario) -> Self {
        Self {
            scenario,
            free: vec![(2, [-0.35, 0.35])],
            levels: 41,
            fixed_end: false,
        }
    }

    /// Check the problem.
    ///
    /// # Errors
    /// The first bad setting, in words: the scenario's, fewer than 2 or more
    /// than 65535 levels, not 1 or 2 free coordinates, a repeated or
    /// unknown coordinate, an empty range, more than [`MAX_STATES`] states
    /// per stage.
    pub fn validate(&self) -> Result<(), PlanError> {
        self.scenario.validate()?;
        if self.levels < 2 {
            return Err(PlanError::Input(format!(
                "levels must be at least 2, got {}",
                self.levels
            )));
        }
        if self.levels > usize::from(u16::MAX) {
            return Err(PlanError::Input(format!(
                "levels must be at most {}, got {}",
                u16::MAX,
                self.levels
            )));
        }
        if self.free.is_empty() || self.free.len() > 2 {
            return Err(PlanError::Input(format!(
                "formulation R needs 1 or 2 free coordinates, got {}",
                self.free.len()
            )));
        }
        for (i, (c, [lo, hi])) in self.free.iter().enumerate() {
            if *c > 2 || self.free[..i].iter().any(|(d, _)| d == c) {
                return Err(PlanError::Input(format!(
                    "free coordinate {c} is not one of z, α, β or repeats"
                )));
            }
            if !lo.is_finite() || !hi.is_finite() || lo >= hi {
                return Err(PlanError::Input(format!(
                    "range [{lo}, {hi}] of a free coordinate is empty"
                )));
            }
            let max = crate::robots::MAX_POSE;
            if lo.abs() > max || hi.abs() > max {
                return Err(PlanError::Input(format!(
                    "range [{lo:e}, {hi:e}] of {} must lie within ±{max:e} (m or rad)",
                    COORDS[*c]
                )));
            }
        }
        let states = self
            .levels
            .checked_pow(self.free.len() as u32)
            .unwrap_or(usize::MAX);
        if states > MAX_STATES {
            return Err(PlanError::Input(format!(
                "{states} states per stage is too many (at most {MAX_STATES})"
            )));
        }
        // The meshgrid holds (N + 1)·S^k nodes of about NODE_BYTES each.
        let nodes = (self.scenario.stages.saturating_add(1)).saturating_mul(states);
        let bytes = nodes.saturating_mul(NODE_BYTES);
        if bytes > MAX_GRID_BYTES {
            return Err(PlanError::TooLarge(format!(
                "the meshgrid would hold {nodes} nodes, about {} MB (at most {} MB): fewer stages or levels",
                bytes / 1_000_000,
                MAX_GRID_BYTES / 1_000_000
            )));
        }
        Ok(())
    }

    /// States per stage, `S^k`.
    pub fn states(&self) -> usize {
        self.levels.pow(self.free.len() as u32)
    }

    /// Value of level `i` of free coordinate `f` (m for z, rad for α, β).
    pub fn value(&self, f: usize, i: usize) -> f64 {
        let [lo, hi] = self.free[f].1;
        lo + (hi - lo) * i as f64 / (self.levels - 1) as f64
    }

    /// Pose of state `s` at stage `k`: the desired pose with the free
    /// coordinates at the levels of `s` (the first free coordinate is the
    /// lowest digit in base `S`).
    pub fn pose(&self, k: usize, s: usize) -> P3 {
        let mut x = self.scenario.desired(self.scenario.time(k));
        let mut rest = s;
        for f in 0..self.free.len() {
            x[self.free[f].0] = self.value(f, rest % self.levels);
            rest /= self.levels;
        }
        x
    }

    /// Evaluate every node: `(N + 1)·S^k` inverse kinematics and indices.
    ///
    /// # Errors
    /// Bad settings ([`validate`](Self::validate)), or the start pose out
    /// of reach ([`PlanError::Infeasible`]).
    pub fn grid(&self) -> Result<Grid, PlanError> {
        self.validate()?;
        let sc = &self.scenario;
        let nodes: Vec<Vec<Option<Node>>> = (0..=sc.stages)
            .map(|k| {
                (0..self.states())
                    .map(|s| {
                        let pose = self.pose(k, s);
                        let joints = sc.robot.inverse_kinematics(pose).ok()?;
                        let m = sc.manipulability(pose)?;
                        Some(Node { pose, joints, m })
                    })
                    .collect()
            })
            .collect();
        // Start: the state nearest the desired pose at t = 0 in every free
        // coordinate (β = 0 on the default grid).
        let x0 = sc.desired(0.0);
        let mut start = 0;
        let mut mul = 1;
        for f in 0..self.free.len() {
            let target = x0[self.free[f].0];
            let i = (0..self.levels)
                .min_by(|&a, &b| {
                    (self.value(f, a) - target)
                        .abs()
                        .total_cmp(&(self.value(f, b) - target).abs())
                })
                .unwrap_or(0);
            start += i * mul;
            mul *= self.levels;
        }
        if nodes[0][start].is_none() {
            let why = sc
                .evaluate(self.pose(0, start))
                .err()
                .map_or_else(|| "out of reach".to_owned(), |e| e.to_string());
            return Err(PlanError::Infeasible(format!(
                "the start pose cannot be a node: {why}"
            )));
        }
        Ok(Grid {
            meshgrid: self.clone(),
            nodes,
            start,
        })
    }
}

impl Grid {
    /// Cost of the transition `(k, s) → (k+1, s2)` and its joint rates
    /// (m/s), or `None` if infeasible: the stage cost
    /// `(½|l̇_k|² + n/m(x_k)) Δt` of sec. 6.3 with the secant rates
    /// `l̇_k = (l(x_{k+1}) − l(x_k))/Δt`.
    #[inline]
    pub fn transition(&self, k: usize, s: usize, s2: usize) -> Option<(CostParts, [f64; 4])> {
        let a = self.nodes.get(k)?.get(s)?.as_ref()?;
        let b = self.nodes.get(k + 1)?.get(s2)?.as_ref()?;
        let dt = self.meshgrid.scenario.dt();
        let rate = std::array::from_fn(|i| (b.joints[i] - a.joints[i]) / dt);
        Some((self.meshgrid.scenario.stage_cost(&rate, a.m)?, rate))
    }

    /// Genes of a genome: `(N − [fixed end]) · k`, one level per stage and
    /// free coordinate (a fixed end pins the last stage: it carries none).
    pub fn genes(&self) -> usize {
        (self.meshgrid.scenario.stages - usize::from(self.meshgrid.fixed_end))
            * self.meshgrid.free.len()
    }

    /// The level of each free coordinate in the start state.
    pub fn start_levels(&self) -> Vec<usize> {
        let levels = self.meshgrid.levels;
        (0..self.meshgrid.free.len())
            .map(|f| (self.start / levels.pow(f as u32)) % levels)
            .collect()
    }

    /// Meshgrid states of a genome — the genome encoding of a path: the
    /// start state, then one state per block of `k` genes (gene `k·f + i`
    /// is the level of free coordinate `i` at node `f + 1`), then the start
    /// state again when the end is fixed. Missing genes read as level 0 and
    /// levels beyond the grid are clamped, so any genome maps to a path.
    pub fn states(&self, genome: &[u16]) -> Vec<usize> {
        let nf = self.meshgrid.free.len();
        let s_lv = self.meshgrid.levels;
        let free_stages = self.meshgrid.scenario.stages - usize::from(self.meshgrid.fixed_end);
        let mut out = Vec::with_capacity(self.meshgrid.scenario.stages + 1);
        out.push(self.start);
        for k in 0..free_stages {
            let mut s = 0;
            let mut mul = 1;
            for f in 0..nf {
                let level = genome.get(k * nf + f).copied().unwrap_or(0);
                s += usize::from(level).min(s_lv - 1) * mul;
                mul *= s_lv;
            }
            out.push(s);
        }
        if self.meshgrid.fixed_end {
            out.push(self.start);
        }
        out
    }

    /// The genome of a state path (one state per node from the start
    /// state; the inverse of [`states`](Self::states)). A complete path
    /// with a fixed end leaves its last state out: it is not a gene.
    pub fn genome(&self, states: &[usize]) -> Vec<u16> {
        let nf = self.meshgrid.free.len();
        let end = if self.meshgrid.fixed_end && states.len() == self.meshgrid.scenario.stages + 1 {
            states.len() - 1
        } else {
            states.len()
        };
        let mut out = Vec::with_capacity(end.saturating_sub(1) * nf);
        for &s in states.get(1..end).unwrap_or(&[]) {
            let mut rest = s;
            for _ in 0..nf {
                out.push((rest % self.meshgrid.levels) as u16);
                rest /= self.meshgrid.levels;
            }
        }
        out
    }

    /// The trajectory of a state path (one state per node, starting at the
    /// start state), or `None` if any transition is infeasible.
    pub fn trajectory(&self, states: &[usize]) -> Option<Trajectory> {
        let sc = &self.meshgrid.scenario;
        let mut tr = Trajectory::default();
        tr.cumulative_cost.push(0.0);
        for (k, &s) in states.iter().enumerate() {
            let n = self.nodes.get(k)?.get(s)?.as_ref()?;
            tr.t.push(sc.time(k));
            tr.poses.push(n.pose);
            tr.joints.push(n.joints);
            tr.manipulability.push(n.m);
            if k + 1 < states.len() {
                let (parts, rate) = self.transition(k, s, states[k + 1])?;
                tr.push_stage(rate, parts);
            }
        }
        // Prescribed coordinates follow the path exactly by construction.
        let mut err = [0.0; 3];
        for (k, x) in tr.poses.iter().enumerate() {
            let yd = sc.desired(sc.time(k));
            for (c, e) in err.iter_mut().enumerate() {
                if !self.meshgrid.free.iter().any(|(f, _)| *f == c) {
                    *e = f64::max(*e, (x[c] - yd[c]).abs());
                }
            }
        }
        tr.tracking_error = err;
        Some(tr)
    }
}
