//! Step-wise solvers over one decision space: exact DP (Bellman, eq. 6.4),
//! GA-DP (sec. 7) and brute force, all behind [`Planner`].
//!
//! A solver does a bounded piece of work per [`Planner::step`] — one DP
//! stage, one GA generation, one chunk of brute-force paths — and reports a
//! [`Progress`] event, so a thread, a Web Worker or a frame-budgeted loop
//! can drive it alike (in the spirit of argmin's `next_iter`).

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use serde::{Deserialize, Serialize};
use web_time::Instant;

use super::PlanError;
use super::problem::{Gain, MeshGrid, NullSpace, Trajectory};

/// The fitness of a genome, ordered lexicographically: fewer infeasible
/// stages first, then lower cost. Every feasible genome beats every
/// infeasible one whatever the size of `V`; on the meshgrid infeasible ones
/// are ranked by how many stages break a limit (formulation P and the gain
/// variant count a failed simulation as wholly infeasible).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Fitness {
    /// Stages that break a joint or speed limit (0: feasible).
    pub infeasible: u32,
    /// `V` over the feasible stages.
    pub cost: f64,
}

impl Fitness {
    fn feasible(cost: f64) -> Self {
        Self {
            infeasible: 0,
            cost,
        }
    }

    /// Lexicographic comparison.
    pub fn cmp_key(&self, other: &Self) -> std::cmp::Ordering {
        self.infeasible
            .cmp(&other.infeasible)
            .then(self.cost.total_cmp(&other.cost))
    }

    fn better(&self, other: &Self) -> bool {
        self.cmp_key(other).is_lt()
    }

    /// `V` when feasible, +∞ otherwise.
    pub fn value(&self) -> f64 {
        if self.infeasible == 0 {
            self.cost
        } else {
            f64::INFINITY
        }
    }
}

/// Mean and worst `V` of the feasible members (+∞ when there are none).
fn feasible_stats<'a>(it: impl Iterator<Item = &'a Fitness>) -> (f64, f64) {
    let (mut sum, mut worst, mut n) = (0.0, f64::NEG_INFINITY, 0usize);
    for f in it.filter(|f| f.infeasible == 0) {
        sum += f.cost;
        worst = worst.max(f.cost);
        n += 1;
    }
    if n == 0 {
        (f64::INFINITY, f64::INFINITY)
    } else {
        (sum / n as f64, worst)
    }
}

/// The decision space of a planning problem: a genome of `genes` alleles
/// in `0..alleles`.
#[derive(Clone, Debug)]
pub enum Problem {
    /// Formulation P: `k_d` levels (one, or one per stage).
    NullSpace(NullSpace),
    /// Formulation R on its meshgrid: a level per stage and free coordinate.
    Mesh(MeshGrid),
    /// Formulation R, one-gain variant: one `k_d` level.
    Gain(Gain),
}

impl Problem {
    /// Genome length.
    pub fn genes(&self) -> usize {
        match self {
            Self::NullSpace(p) => {
                if p.per_stage {
                    p.scenario.stages
                } else {
                    1
                }
            }
            // A fixed end pins the last stage: it carries no genes.
            Self::Mesh(g) => {
                (g.mesh.scenario.stages - usize::from(g.mesh.fixed_end)) * g.mesh.free.len()
            }
            Self::Gain(_) => 1,
        }
    }

    /// Alleles per gene.
    pub fn alleles(&self) -> usize {
        match self {
            Self::NullSpace(p) => p.levels,
            Self::Mesh(g) => g.mesh.levels,
            Self::Gain(g) => g.levels,
        }
    }

    /// Mesh states of a genome: the start state, one state per gene block,
    /// then the start state again when the end is fixed. Missing genes read
    /// as level 0 and levels beyond the grid are clamped, so any genome
    /// maps to a path.
    pub fn states(g: &MeshGrid, genome: &[u16]) -> Vec<usize> {
        let nf = g.mesh.free.len();
        let s_lv = g.mesh.levels;
        let free_stages = g.mesh.scenario.stages - usize::from(g.mesh.fixed_end);
        let mut out = Vec::with_capacity(g.mesh.scenario.stages + 1);
        out.push(g.start);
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
        if g.mesh.fixed_end {
            out.push(g.start);
        }
        out
    }

    /// `k_d` values of a genome (formulations P and the gain variant).
    pub fn kd(&self, genome: &[u16]) -> Vec<f64> {
        match self {
            Self::NullSpace(p) => genome.iter().map(|&a| p.kd(a)).collect(),
            Self::Gain(g) => genome.iter().map(|&a| g.kd(a)).collect(),
            Self::Mesh(_) => Vec::new(),
        }
    }

    /// The fitness of a genome: `V` and the number of infeasible stages.
    pub fn evaluate(&self, genome: &[u16]) -> Fitness {
        let whole = |stages: usize| Fitness {
            infeasible: u32::try_from(stages).unwrap_or(u32::MAX).max(1),
            cost: 0.0,
        };
        match self {
            Self::Mesh(g) => {
                let st = Self::states(g, genome);
                let mut f = Fitness::feasible(0.0);
                for k in 0..st.len().saturating_sub(1) {
                    match g.transition(k, st[k], st[k + 1]) {
                        Some((c, _)) => f.cost += c.total(),
                        None => f.infeasible += 1,
                    }
                }
                f
            }
            Self::NullSpace(p) => match p.simulate(&self.kd(genome)) {
                Some(t) => Fitness::feasible(t.cost.total()),
                None => whole(p.scenario.stages),
            },
            Self::Gain(g) => match self.kd(genome).first().and_then(|&kd| g.simulate(kd)) {
                Some(t) => Fitness::feasible(t.cost.total()),
                None => whole(g.scenario.stages),
            },
        }
    }

    /// The trajectory of a genome, if feasible.
    pub fn trajectory(&self, genome: &[u16]) -> Option<Trajectory> {
        match self {
            Self::Mesh(g) => g.trajectory(&Self::states(g, genome)),
            Self::NullSpace(p) => p.simulate(&self.kd(genome)),
            Self::Gain(g) => g.simulate(*self.kd(genome).first()?),
        }
    }

    /// The genome of a mesh state path (inverse of [`Problem::states`]).
    fn genome_of_states(g: &MeshGrid, states: &[usize]) -> Vec<u16> {
        let nf = g.mesh.free.len();
        // A complete path with a fixed end: its last state is not a gene.
        let end = if g.mesh.fixed_end && states.len() == g.mesh.scenario.stages + 1 {
            states.len() - 1
        } else {
            states.len()
        };
        let mut out = Vec::with_capacity(end.saturating_sub(1) * nf);
        for &s in states.get(1..end).unwrap_or(&[]) {
            let mut rest = s;
            for _ in 0..nf {
                out.push((rest % g.mesh.levels) as u16);
                rest /= g.mesh.levels;
            }
        }
        out
    }
}

/// Which solver.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Exact dynamic programming on the meshgrid (formulation R).
    Dp,
    /// GA-DP: a genetic algorithm over paths or `k_d` genes.
    Ga,
    /// Every genome, for tiny problems (at most 10⁶).
    Brute,
}

impl std::str::FromStr for Method {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "dp" => Ok(Self::Dp),
            "ga" => Ok(Self::Ga),
            "brute" => Ok(Self::Brute),
            _ => Err(format!("unknown method '{s}' (expected dp, ga or brute)")),
        }
    }
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Dp => "dp",
            Self::Ga => "ga",
            Self::Brute => "brute",
        })
    }
}

/// Parameters of the genetic algorithm.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct GaParams {
    /// Individuals per generation.
    pub population: usize,
    /// Generation limit.
    pub generations: usize,
    /// Probability that two parents are crossed (uniform per stage block).
    pub crossover: f64,
    /// Per-gene mutation probability.
    pub mutation: f64,
    /// Share of mutations that are ±1 creep steps (the rest reset a gene).
    pub creep: f64,
    /// Probability per child of a segment creep: a run of stages (often a
    /// whole suffix) of one free coordinate, or of per-stage `k_d` genes,
    /// shifted by 1–4 levels. Not used on one-gene genomes.
    pub segment: f64,
    /// Best individuals copied unchanged.
    pub elitism: usize,
    /// Tournament size.
    pub tournament: usize,
    /// Stop after this many generations without improvement.
    pub stall: usize,
    /// Random seed; the same seed gives the same run.
    pub seed: u64,
}

impl Default for GaParams {
    fn default() -> Self {
        Self {
            population: 60,
            generations: 300,
            crossover: 0.9,
            mutation: 0.05,
            creep: 0.8,
            segment: 0.5,
            elitism: 2,
            tournament: 3,
            stall: 60,
            seed: 1,
        }
    }
}

impl GaParams {
    /// Check the parameters.
    ///
    /// # Errors
    /// The first bad parameter, in words.
    pub fn validate(&self) -> Result<(), PlanError> {
        let bad = |m: String| Err(PlanError::Input(m));
        if self.population < 2 {
            return bad(format!(
                "population must be at least 2, got {}",
                self.population
            ));
        }
        if self.generations == 0 {
            return bad("generations must be at least 1, got 0".into());
        }
        for (name, p) in [
            ("crossover", self.crossover),
            ("mutation", self.mutation),
            ("creep", self.creep),
        ] {
            if !(0.0..=1.0).contains(&p) {
                return bad(format!("{name} rate must be in [0, 1], got {p}"));
            }
        }
        if self.elitism >= self.population {
            return bad(format!(
                "elitism {} must be below the population {}",
                self.elitism, self.population
            ));
        }
        if self.tournament == 0 {
            return bad("tournament size must be at least 1, got 0".into());
        }
        if self.stall == 0 {
            return bad("stall must be at least 1 generation, got 0".into());
        }
        Ok(())
    }
}

/// One progress event: per DP stage, GA generation or brute-force chunk.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Progress {
    /// Step number, from 1.
    pub step: usize,
    /// Steps expected in all (the GA may stop earlier on stall).
    pub steps: usize,
    /// Best (penalised) cost so far. For DP: the best partial cost of the
    /// stage just solved.
    #[serde(with = "infinite_as_null")]
    pub best: f64,
    /// Mean cost of this step's population / stage states / chunk.
    #[serde(with = "infinite_as_null")]
    pub mean: f64,
    /// Worst cost of this step.
    #[serde(with = "infinite_as_null")]
    pub worst: f64,
    /// The best genome so far (for DP: the best partial path's).
    pub best_genome: Vec<u16>,
    /// Objective (or transition) evaluations so far.
    pub evaluations: u64,
    /// Wall time since the start, ms.
    pub elapsed_ms: f64,
}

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
    /// Distinct objective evaluations (GA, brute) or transition
    /// evaluations (DP).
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
}

/// A tiny deterministic generator (SplitMix64): the same seed gives the
/// same numbers on every platform.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Self {
        Self(seed ^ 0x9E37_79B9_7F4A_7C15)
    }
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in `[0, 1)`.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in `0..n` (`n ≥ 1`).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n.max(1) as u64) as usize
    }
}

enum State {
    Dp {
        /// Best cost to reach each state of the current stage.
        cost: Vec<f64>,
        /// `pred[k][s]`: predecessor of state s at stage k + 1.
        pred: Vec<Vec<usize>>,
        stage: usize,
    },
    Ga {
        params: GaParams,
        rng: Rng,
        /// Costs of genomes already evaluated: a GA revisits many.
        cache: std::collections::HashMap<Vec<u16>, Fitness>,
        pop: Vec<(Fitness, Vec<u16>)>,
        generation: usize,
        since_best: usize,
    },
    Brute {
        next: u64,
        total: u64,
    },
}

/// A problem, a solver and its state: call [`step`](Self::step) until
/// [`is_done`](Self::is_done), then take [`result`](Self::result).
pub struct Planner {
    problem: Arc<Problem>,
    method: Method,
    state: State,
    best: Option<(Fitness, Vec<u16>)>,
    evaluations: u64,
    steps: usize,
    done: bool,
    cancelled: bool,
    start: Instant,
}

impl Planner {
    /// Set up a solver.
    ///
    /// # Errors
    /// DP on a problem without a meshgrid, brute force beyond 10⁶
    /// genomes, bad GA parameters.
    pub fn new(
        problem: Arc<Problem>,
        method: Method,
        params: &GaParams,
    ) -> Result<Self, PlanError> {
        let genes = problem.genes();
        let alleles = problem.alleles();
        let state = match method {
            Method::Dp => {
                let Problem::Mesh(g) = problem.as_ref() else {
                    return Err(PlanError::NotApplicable(
                        "DP needs formulation R's meshgrid; formulation P and the gain variant have a continuous state — use ga or brute".into(),
                    ));
                };
                let mut cost = vec![f64::INFINITY; g.mesh.states()];
                cost[g.start] = 0.0;
                State::Dp {
                    cost,
                    pred: Vec::new(),
                    stage: 0,
                }
            }
            Method::Ga => {
                params.validate()?;
                State::Ga {
                    params: params.clone(),
                    rng: Rng::new(params.seed),
                    cache: std::collections::HashMap::new(),
                    pop: Vec::new(),
                    generation: 0,
                    since_best: 0,
                }
            }
            Method::Brute => {
                let total = (alleles as f64).powi(genes as i32);
                if total > 1e6 {
                    return Err(PlanError::TooLarge(format!(
                        "brute force would try {alleles}^{genes} ≈ {total:.1e} paths (at most 10^6)"
                    )));
                }
                State::Brute {
                    next: 0,
                    total: total as u64,
                }
            }
        };
        Ok(Self {
            problem,
            method,
            state,
            best: None,
            evaluations: 0,
            steps: 0,
            done: false,
            cancelled: false,
            start: Instant::now(),
        })
    }

    /// The solver.
    pub fn method(&self) -> Method {
        self.method
    }

    /// The problem.
    pub fn problem(&self) -> &Problem {
        &self.problem
    }

    /// Whether the solver has finished (or was cancelled).
    pub fn is_done(&self) -> bool {
        self.done || self.cancelled
    }

    /// Stop: no further step does any work.
    pub fn cancel(&mut self) {
        self.cancelled = true;
    }

    /// Whether [`cancel`](Self::cancel) was called.
    pub fn is_cancelled(&self) -> bool {
        self.cancelled
    }

    fn total_steps(&self) -> usize {
        match &self.state {
            State::Dp { .. } => match self.problem.as_ref() {
                Problem::Mesh(g) => g.mesh.scenario.stages,
                _ => 0,
            },
            State::Ga { params, .. } => params.generations,
            State::Brute { total, .. } => total.div_ceil(BRUTE_CHUNK) as usize,
        }
    }

    fn consider(&mut self, fit: Fitness, genome: &[u16]) -> bool {
        if self.best.as_ref().is_none_or(|(b, _)| fit.better(b)) {
            self.best = Some((fit, genome.to_vec()));
            return true;
        }
        false
    }

    /// One bounded piece of work and its progress event; `None` once done.
    pub fn step(&mut self) -> Option<Progress> {
        if self.is_done() {
            return None;
        }
        self.steps += 1;
        let (mean, worst, best_now) = match &mut self.state {
            State::Dp { .. } => self.dp_step(),
            State::Ga { .. } => self.ga_step(),
            State::Brute { .. } => self.brute_step(),
        };
        let (best, best_genome) = match (&self.best, best_now) {
            (_, Some(b)) => b,
            (Some((c, g)), None) => (c.value(), g.clone()),
            (None, None) => (f64::INFINITY, Vec::new()),
        };
        Some(Progress {
            step: self.steps,
            steps: self.total_steps(),
            best,
            mean,
            worst,
            best_genome,
            evaluations: self.evaluations,
            elapsed_ms: self.start.elapsed().as_secs_f64() * 1e3,
        })
    }

    fn dp_step(&mut self) -> (f64, f64, Option<(f64, Vec<u16>)>) {
        let Problem::Mesh(g) = self.problem.as_ref() else {
            self.done = true;
            return (f64::NAN, f64::NAN, None);
        };
        let State::Dp { cost, pred, stage } = &mut self.state else {
            return (f64::NAN, f64::NAN, None);
        };
        let k = *stage;
        let n_states = g.mesh.states();
        let last = k + 1 == g.mesh.scenario.stages;
        let mut next = vec![f64::INFINITY; n_states];
        let mut p = vec![usize::MAX; n_states];
        let mut evals = 0u64;
        for s2 in 0..n_states {
            if last && g.mesh.fixed_end && s2 != g.start {
                continue;
            }
            for (s, &cs) in cost.iter().enumerate() {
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
        pred.push(p);
        *cost = next;
        *stage += 1;
        self.evaluations += evals;
        let finite: Vec<f64> = cost.iter().copied().filter(|c| c.is_finite()).collect();
        if finite.is_empty() {
            self.done = true;
            return (f64::INFINITY, f64::INFINITY, None);
        }
        let mean = finite.iter().sum::<f64>() / finite.len() as f64;
        let worst = finite.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        // Best partial path: back-track from the cheapest state.
        let (mut s, best) = cost
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(b.1))
            .map_or((g.start, f64::INFINITY), |(i, c)| (i, *c));
        let mut states = vec![s];
        for pk in pred.iter().rev() {
            s = pk[s];
            states.push(s);
        }
        states.reverse();
        let genome = Problem::genome_of_states(g, &states);
        if *stage == g.mesh.scenario.stages {
            self.done = true;
            // Complete genome only now: record it as the result.
            self.best = Some((Fitness::feasible(best), genome.clone()));
        }
        (mean, worst, Some((best, genome)))
    }

    fn ga_step(&mut self) -> (f64, f64, Option<(f64, Vec<u16>)>) {
        let problem = Arc::clone(&self.problem);
        let genes = problem.genes();
        let alleles = problem.alleles();
        let mut improved_to: Option<(f64, Vec<u16>)> = None;
        let mut evals = 0u64;
        let State::Ga {
            params,
            rng,
            cache,
            pop,
            generation,
            ..
        } = &mut self.state
        else {
            return (f64::NAN, f64::NAN, None);
        };
        if pop.is_empty() {
            // Initial population: random walks from the start level, each
            // with its own drift of −2…+2 levels per stage (ramps of every
            // slope, mostly feasible; a third without noise), plus one in
            // eight uniform random genomes for diversity.
            for i in 0..params.population {
                let mut g = vec![0u16; genes];
                if let Problem::Mesh(m) = problem.as_ref() {
                    let nf = m.mesh.free.len();
                    let mut cur: Vec<i64> = (0..nf)
                        .map(|f| ((m.start / m.mesh.levels.pow(f as u32)) % m.mesh.levels) as i64)
                        .collect();
                    let drift: Vec<i64> = (0..nf).map(|_| rng.below(5) as i64 - 2).collect();
                    // A third of the walks are noise-free, so straight
                    // paths (the constant one included) are in the pool.
                    let noisy = i % 3 != 0;
                    for k in 0..genes / nf.max(1) {
                        for f in 0..nf {
                            if i % 8 != 7 {
                                let d = if rng.unit() < 0.5 { drift[f] } else { 0 };
                                let noise = if noisy { rng.below(3) as i64 - 1 } else { 0 };
                                cur[f] = (cur[f] + d + noise).clamp(0, alleles as i64 - 1);
                            } else {
                                cur[f] = rng.below(alleles) as i64;
                            }
                            g[k * nf + f] = cur[f] as u16;
                        }
                    }
                } else {
                    for x in &mut g {
                        *x = rng.below(alleles) as u16;
                    }
                }
                let c = *cache.entry(g.clone()).or_insert_with(|| {
                    evals += 1;
                    problem.evaluate(&g)
                });
                pop.push((c, g));
            }
        } else {
            pop.sort_by(|a, b| a.0.cmp_key(&b.0));
            let mut next: Vec<(Fitness, Vec<u16>)> = pop[..params.elitism].to_vec();
            let block = match problem.as_ref() {
                Problem::Mesh(m) => m.mesh.free.len(),
                _ => 1,
            };
            let mut seen: std::collections::HashSet<Vec<u16>> =
                next.iter().map(|(_, g)| g.clone()).collect();
            while next.len() < params.population {
                let pick = |rng: &mut Rng| {
                    let mut best = rng.below(pop.len());
                    for _ in 1..params.tournament {
                        let c = rng.below(pop.len());
                        if pop[c].0.better(&pop[best].0) {
                            best = c;
                        }
                    }
                    best
                };
                let (a, b) = (pick(rng), pick(rng));
                let mut child = pop[a].1.clone();
                if rng.unit() < params.crossover {
                    // Two-point crossover on stage blocks keeps runs of a
                    // path intact.
                    let stages = genes / block;
                    let (mut i, mut j) = (rng.below(stages + 1), rng.below(stages + 1));
                    if i > j {
                        std::mem::swap(&mut i, &mut j);
                    }
                    child[i * block..j * block].copy_from_slice(&pop[b].1[i * block..j * block]);
                }
                if block > 0 && genes > block && rng.unit() < params.segment {
                    // Segment creep: shift one free coordinate by ±1 level
                    // over a run of stages. On a path this changes only the
                    // two transitions at the run's ends, where a single-gene
                    // creep would put a kink in the path.
                    let stages = genes / block;
                    let (mut i, mut j) = (rng.below(stages), rng.below(stages + 1));
                    if i > j {
                        std::mem::swap(&mut i, &mut j);
                    }
                    if rng.unit() < 0.5 {
                        // A whole suffix: "go one level further from here on".
                        j = stages;
                    }
                    let f = rng.below(block);
                    let up = rng.unit() < 0.5;
                    // Mostly one level; sometimes 2–4, to leave a local
                    // optimum such as the untilted path.
                    let by = if rng.unit() < 0.7 {
                        1
                    } else {
                        2 + rng.below(3) as u16
                    };
                    for k in i..j.max(i + 1) {
                        let x = &mut child[k * block + f];
                        *x = if up {
                            (*x + by).min(alleles as u16 - 1)
                        } else {
                            x.saturating_sub(by)
                        };
                    }
                }
                for x in &mut child {
                    if rng.unit() < params.mutation {
                        if rng.unit() < params.creep {
                            let up = rng.unit() < 0.5;
                            *x = if up {
                                (*x + 1).min(alleles as u16 - 1)
                            } else {
                                x.saturating_sub(1)
                            };
                        } else {
                            *x = rng.below(alleles) as u16;
                        }
                    }
                }
                // Diversity: a child already in this generation gets a
                // fresh random walk instead (copies crowd out the rest of
                // the population around one local optimum).
                if genes >= block && seen.contains(&child) {
                    // A random walk from the child's first block, one
                    // drift per coordinate.
                    let mut cur: Vec<i64> = child[..block].iter().map(|&x| i64::from(x)).collect();
                    let drift: Vec<i64> = (0..block).map(|_| rng.below(5) as i64 - 2).collect();
                    for k in 1..genes / block {
                        for f in 0..block {
                            let d = if rng.unit() < 0.5 { drift[f] } else { 0 };
                            cur[f] =
                                (cur[f] + d + rng.below(3) as i64 - 1).clamp(0, alleles as i64 - 1);
                            child[k * block + f] = cur[f] as u16;
                        }
                    }
                }
                seen.insert(child.clone());
                let c = *cache.entry(child.clone()).or_insert_with(|| {
                    evals += 1;
                    problem.evaluate(&child)
                });
                next.push((c, child));
            }
            *pop = next;
        }
        *generation += 1;
        let bi = pop
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.0.cmp_key(&b.1.0))
            .map_or(0, |(i, _)| i);
        let best = pop[bi].clone();
        let (mean, worst) = feasible_stats(pop.iter().map(|p| &p.0));
        let gens = *generation;
        let (limit, stall) = (params.generations, params.stall);
        self.evaluations += evals;
        if self.consider(best.0, &best.1) {
            improved_to = Some((best.0.value(), best.1));
            if let State::Ga { since_best, .. } = &mut self.state {
                *since_best = 0;
            }
        } else if let State::Ga { since_best, .. } = &mut self.state {
            *since_best += 1;
        }
        let stalled = matches!(&self.state, State::Ga { since_best, .. } if *since_best >= stall);
        if gens >= limit || stalled {
            self.done = true;
        }
        (mean, worst, improved_to)
    }

    fn brute_step(&mut self) -> (f64, f64, Option<(f64, Vec<u16>)>) {
        let problem = Arc::clone(&self.problem);
        let genes = problem.genes();
        let alleles = problem.alleles() as u64;
        let State::Brute { next, total } = &mut self.state else {
            return (f64::NAN, f64::NAN, None);
        };
        let end = (*next + BRUTE_CHUNK).min(*total);
        let mut count = 0u64;
        let mut fits = Vec::with_capacity(BRUTE_CHUNK as usize);
        let mut local: Option<(Fitness, Vec<u16>)> = None;
        let mut g = vec![0u16; genes];
        for idx in *next..end {
            let mut rest = idx;
            for x in &mut g {
                *x = (rest % alleles) as u16;
                rest /= alleles;
            }
            let c = problem.evaluate(&g);
            fits.push(c);
            count += 1;
            if local.as_ref().is_none_or(|(b, _)| c.better(b)) {
                local = Some((c, g.clone()));
            }
        }
        *next = end;
        let finished = *next >= *total;
        self.evaluations += count;
        if finished {
            self.done = true;
        }
        if let Some((c, g)) = local {
            self.consider(c, &g);
        }
        let (mean, worst) = feasible_stats(fits.iter());
        (mean, worst, None)
    }

    /// The finished plan.
    ///
    /// # Errors
    /// Not finished, cancelled, or no feasible path exists.
    pub fn result(&self) -> Result<Plan, PlanError> {
        if self.cancelled && !self.done {
            return Err(PlanError::Cancelled);
        }
        if !self.done {
            return Err(PlanError::Input("the solver has not finished".into()));
        }
        let Some((fit, genome)) = &self.best else {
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
        Ok(Plan {
            method: self.method,
            cost: trajectory.cost.total(),
            kinetic_energy: trajectory.cost.kinetic,
            manipulability_term: trajectory.cost.manipulability,
            evaluations: self.evaluations,
            wall_ms: self.start.elapsed().as_secs_f64() * 1e3,
            steps: self.steps,
            kd: self.problem.kd(genome),
            genome: genome.clone(),
            trajectory,
        })
    }

    /// Drive to the end, calling `observe` after every step and checking
    /// `cancel` before every step (so a cancel stops within one step).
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

const BRUTE_CHUNK: u64 = 4096;

/// JSON has no ∞: a cost of +∞ (no feasible member yet) is written as
/// `null` and read back as +∞, so progress events survive `postMessage`.
mod infinite_as_null {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        if v.is_finite() {
            s.serialize_f64(*v)
        } else {
            s.serialize_none()
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::INFINITY))
    }
}
