//! GA-DP (paper sec. 7): a genetic algorithm over the genome of a
//! [`Problem`] — a level path on the meshgrid, or `k_d` levels — one
//! generation per step.
//!
//! The operators are named functions below ([`seed_genome`],
//! [`tournament`], [`two_point_crossover`], [`segment_creep`], [`mutate`]
//! with [`creep_gene`] and [`reset_gene`], [`reseed_from_first_block`],
//! [`elitism`]). They draw from one [`Rng`] in a fixed order, so a seed
//! fixes the run: the same seed gives the same plan, genome and evaluation
//! count on every platform.

use hashbrown::{HashMap, HashSet};

use serde::{Deserialize, Serialize};

use super::PlanError;
use super::problem::{Fitness, Problem};
use super::solver::{Candidate, Method, RunState, Solver, StepReport, Termination, feasible_stats};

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
    /// Memetic GA-DP: whenever the GA has not improved for a quarter of
    /// `stall` generations, exact DPs refine the best path, each over one
    /// free coordinate's whole range with the others within `refine`
    /// levels of the path ([`corridor_optimum`](super::dp::corridor_optimum)),
    /// and the refined path joins the population. 0 is the paper's plain
    /// GA (sec. 7). Meshgrid problems only (formulation R); elsewhere it
    /// has no effect.
    pub refine: usize,
}

/// The default corridor half-width of the memetic GA-DP.
pub const DEFAULT_REFINE: usize = 3;

/// Most corridor DPs one refinement runs (each is exact in its corridor
/// and strictly improves, or the refinement stops).
const REFINE_ROUNDS: usize = 50;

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
            refine: DEFAULT_REFINE,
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
        if self.refine > 100 {
            return bad(format!(
                "refine must be at most 100 levels, got {}",
                self.refine
            ));
        }
        Ok(())
    }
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

/// Most genomes the GA's cache holds.
pub const CACHE_ENTRIES: usize = 200_000;
/// Most genes (alleles stored) the cache holds in all: long genomes get
/// fewer entries (20-gene paths the full [`CACHE_ENTRIES`], 2000-gene
/// paths 4000), so the cache stays within about 16 MB of genes.
pub const CACHE_GENES: usize = 8_000_000;

/// The fitness of genomes already evaluated: a GA revisits many.
///
/// Bounded: it holds at most `capacity` genomes in two halves, the recent
/// and the older; when the recent half is full the older is dropped and
/// the recent becomes the older. Evaluation is deterministic, so a dropped
/// genome met again is evaluated again to the same bits: eviction changes
/// only the evaluation count (and the time), never a result. A run with
/// fewer than `capacity` distinct genomes counts exactly as with an
/// unbounded cache.
#[derive(Clone, Debug)]
pub struct GenomeCache {
    recent: HashMap<Vec<u16>, Fitness>,
    older: HashMap<Vec<u16>, Fitness>,
    half: usize,
    misses: u64,
}

impl GenomeCache {
    /// A cache for genomes of `genes` genes: `CACHE_GENES / genes` entries,
    /// within 1000…[`CACHE_ENTRIES`].
    pub fn for_genes(genes: usize) -> Self {
        Self::with_capacity((CACHE_GENES / genes.max(1)).clamp(1000, CACHE_ENTRIES))
    }

    /// A cache of at most `capacity` genomes (at least 2).
    pub fn with_capacity(capacity: usize) -> Self {
        Self {
            recent: HashMap::new(),
            older: HashMap::new(),
            half: (capacity / 2).max(1),
            misses: 0,
        }
    }

    /// Genomes held.
    pub fn len(&self) -> usize {
        self.recent.len() + self.older.len()
    }

    /// Whether no genome is held.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Evaluations made (cache misses).
    pub fn misses(&self) -> u64 {
        self.misses
    }

    /// The fitness of `genome`, evaluated by `problem` unless held.
    pub fn fitness(&mut self, problem: &Problem, genome: &[u16]) -> Fitness {
        if let Some(f) = self.recent.get(genome).or_else(|| self.older.get(genome)) {
            return *f;
        }
        let f = problem.evaluate(genome);
        self.misses += 1;
        if self.recent.len() >= self.half {
            self.older = std::mem::take(&mut self.recent);
        }
        self.recent.insert(genome.to_vec(), f);
        f
    }
}

/// Genome `i` of the initial population. On the meshgrid: a random walk
/// from the start level, with its own drift of −2…+2 levels per stage and
/// coordinate (ramps of every slope, mostly feasible); a third of the walks
/// (`i % 3 == 0`) have no noise, so straight paths (the constant one
/// included) are in the pool; one in eight (`i % 8 == 7`) is uniform
/// random, for diversity. Elsewhere: uniform random alleles.
pub fn seed_genome(rng: &mut Rng, problem: &Problem, i: usize) -> Vec<u16> {
    let genes = problem.genes();
    let alleles = problem.alleles();
    let mut g = vec![0u16; genes];
    if let Problem::Meshgrid(m) = problem {
        let nf = m.meshgrid.free.len();
        let mut cur: Vec<i64> = m.start_levels().into_iter().map(|l| l as i64).collect();
        let drift: Vec<i64> = (0..nf).map(|_| rng.below(5) as i64 - 2).collect();
        let noisy = !i.is_multiple_of(3);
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
            *x = reset_gene(rng, alleles);
        }
    }
    g
}

/// Tournament selection: the fittest of `size` members drawn uniformly
/// (with replacement); ties go to the first drawn. Returns its index.
pub fn tournament(rng: &mut Rng, pop: &[Candidate], size: usize) -> usize {
    let mut best = rng.below(pop.len());
    for _ in 1..size {
        let c = rng.below(pop.len());
        if pop[c].fitness.better(&pop[best].fitness) {
            best = c;
        }
    }
    best
}

/// Two-point crossover on stage blocks of `block` genes: the blocks
/// `i..j` of `child` come from `other`, which keeps runs of a path intact.
pub fn two_point_crossover(rng: &mut Rng, child: &mut [u16], other: &[u16], block: usize) {
    let stages = child.len() / block;
    let (mut i, mut j) = (rng.below(stages + 1), rng.below(stages + 1));
    if i > j {
        std::mem::swap(&mut i, &mut j);
    }
    child[i * block..j * block].copy_from_slice(&other[i * block..j * block]);
}

/// Segment creep: shift one coordinate (gene `f` of every block) by the
/// same number of levels over a run of stages — half the time a whole
/// suffix ("go one level further from here on"); by 1 level (70 %) or 2–4
/// (to leave a local optimum such as the untilted path), up or down,
/// clamped to `0..alleles`. On a path this changes only the two transitions
/// at the run's ends, where a single-gene creep would put a kink in it.
pub fn segment_creep(rng: &mut Rng, child: &mut [u16], block: usize, alleles: usize) {
    let stages = child.len() / block;
    let (mut i, mut j) = (rng.below(stages), rng.below(stages + 1));
    if i > j {
        std::mem::swap(&mut i, &mut j);
    }
    if rng.unit() < 0.5 {
        j = stages;
    }
    let f = rng.below(block);
    let up = rng.unit() < 0.5;
    let by = if rng.unit() < 0.7 {
        1
    } else {
        2 + rng.below(3) as u16
    };
    let top = alleles as u16 - 1;
    for k in i..j.max(i + 1) {
        let x = &mut child[k * block + f];
        *x = if up {
            x.saturating_add(by).min(top)
        } else {
            x.saturating_sub(by)
        };
    }
}

/// Creep mutation: one level up or down (even odds), clamped to
/// `0..alleles`.
pub fn creep_gene(rng: &mut Rng, x: &mut u16, alleles: usize) {
    let up = rng.unit() < 0.5;
    *x = if up {
        x.saturating_add(1).min(alleles as u16 - 1)
    } else {
        x.saturating_sub(1)
    };
}

/// Reset mutation: a uniform random allele in `0..alleles`.
pub fn reset_gene(rng: &mut Rng, alleles: usize) -> u16 {
    rng.below(alleles) as u16
}

/// Per-gene mutation: each gene with probability `rate`, a
/// [`creep_gene`] with probability `creep`, else a [`reset_gene`].
pub fn mutate(rng: &mut Rng, child: &mut [u16], rate: f64, creep: f64, alleles: usize) {
    for x in child {
        if rng.unit() < rate {
            if rng.unit() < creep {
                creep_gene(rng, x, alleles);
            } else {
                *x = reset_gene(rng, alleles);
            }
        }
    }
}

/// Diversity: replace a child that duplicates a member of its generation
/// (copies crowd out the rest of the population around one local optimum)
/// by a fresh random walk from its first block, one drift of −2…+2 levels
/// per coordinate and ±1 noise per stage.
pub fn reseed_from_first_block(rng: &mut Rng, child: &mut [u16], block: usize, alleles: usize) {
    let mut cur: Vec<i64> = child[..block].iter().map(|&x| i64::from(x)).collect();
    let drift: Vec<i64> = (0..block).map(|_| rng.below(5) as i64 - 2).collect();
    for k in 1..child.len() / block {
        for f in 0..block {
            let d = if rng.unit() < 0.5 { drift[f] } else { 0 };
            cur[f] = (cur[f] + d + rng.below(3) as i64 - 1).clamp(0, alleles as i64 - 1);
            child[k * block + f] = cur[f] as u16;
        }
    }
}

/// Elitism: sort `pop` best first (a stable sort: ties keep their order)
/// and copy its `n` best, which pass to the next generation unchanged.
pub fn elitism(pop: &mut [Candidate], n: usize) -> Vec<Candidate> {
    pop.sort_by(|a, b| a.fitness.cmp_key(&b.fitness));
    pop[..n.min(pop.len())].to_vec()
}

/// What one generation did (before it becomes a [`StepReport`]).
#[derive(Clone, Debug, PartialEq)]
pub struct GenerationReport {
    /// Generation, from 1.
    pub generation: usize,
    /// Genomes evaluated in it (cache misses).
    pub evaluations: u64,
    /// Mean `V` of its feasible members (+∞ if none).
    pub mean: f64,
    /// Worst `V` of its feasible members (+∞ if none).
    pub worst: f64,
    /// Its best member (the first of equals).
    pub best: Candidate,
}

/// GA-DP (sec. 7) as a [`Solver`]: generation 1 is the seeded population
/// ([`seed_genome`]); every later one keeps the elite and fills up with
/// children of tournament-selected parents (crossover, segment creep,
/// mutation, reseeding of duplicates). Stops on the generation limit
/// ([`Termination::Limit`]) or after `stall` generations without a better
/// genome ([`Termination::Stalled`]).
#[derive(Clone, Debug)]
pub struct GeneticAlgorithm {
    params: GaParams,
    rng: Rng,
    cache: GenomeCache,
    /// The cache's size if not the default ([`GenomeCache::for_genes`]).
    cache_capacity: Option<usize>,
    pop: Vec<Candidate>,
    generation: usize,
    /// Best value seen, and generations since it last improved.
    best_value: f64,
    stale: usize,
    /// The last genome the corridor DP refined (not refined twice).
    refined: Option<Vec<u16>>,
    /// Transitions the corridor DPs looked at.
    corridor_transitions: u64,
}

impl GeneticAlgorithm {
    /// A solver with these parameters (checked by [`Solver::init`]).
    pub fn new(params: GaParams) -> Self {
        Self {
            rng: Rng::new(params.seed),
            params,
            cache: GenomeCache::with_capacity(CACHE_ENTRIES),
            cache_capacity: None,
            pop: Vec::new(),
            generation: 0,
            best_value: f64::INFINITY,
            stale: 0,
            refined: None,
            corridor_transitions: 0,
        }
    }

    /// Whether this run is the memetic GA-DP (a corridor DP refines the
    /// best path) on `problem`, or the paper's plain GA.
    pub fn is_memetic(&self, problem: &Problem) -> bool {
        self.params.refine > 0 && matches!(problem, Problem::Meshgrid(_))
    }

    /// The memetic step: refine the best member by corridor DPs — each
    /// free coordinate in turn over its whole range, the others within
    /// `refine` levels of the path — until a round over every coordinate
    /// does not improve, and put the result in place of the worst member.
    /// With one free coordinate the first corridor is the whole meshgrid.
    fn refine(&mut self, problem: &Problem, best: usize) {
        let Problem::Meshgrid(g) = problem else {
            return;
        };
        let genome = self.pop[best].genome.clone();
        self.refined = Some(genome.clone());
        let mut path = g.states(&genome);
        let mut value = self.pop[best].fitness.value();
        let nf = g.meshgrid.free.len();
        for _ in 0..REFINE_ROUNDS {
            let mut improved = false;
            for f in 0..nf {
                let widths: Vec<usize> = (0..nf)
                    .map(|c| {
                        if c == f {
                            usize::MAX
                        } else {
                            self.params.refine
                        }
                    })
                    .collect();
                let Some((cost, better, evals)) = super::dp::corridor_optimum(g, &path, &widths)
                else {
                    continue;
                };
                self.corridor_transitions += evals;
                if cost < value * (1.0 - 1e-15) && better != path {
                    value = cost;
                    path = better;
                    improved = true;
                }
            }
            if !improved {
                break;
            }
        }
        let refined = g.genome(&path);
        if refined == genome {
            return;
        }
        let fitness = self.cache.fitness(problem, &refined);
        if fitness.better(&self.pop[best].fitness) {
            self.refined = Some(refined.clone());
            let worst = self
                .pop
                .iter()
                .enumerate()
                .max_by(|a, b| a.1.fitness.cmp_key(&b.1.fitness))
                .map_or(0, |(i, _)| i);
            self.pop[worst] = Candidate {
                fitness,
                genome: refined,
            };
        }
    }

    /// The same with a genome cache of `capacity` genomes (the default
    /// depends on the genome length, [`GenomeCache::for_genes`]). The plan
    /// is the same whatever the capacity; only the evaluation count differs.
    #[must_use]
    pub fn with_cache_capacity(mut self, capacity: usize) -> Self {
        self.cache_capacity = Some(capacity);
        self.cache = GenomeCache::with_capacity(capacity);
        self
    }

    /// The current population (empty before the first generation).
    pub fn population(&self) -> &[Candidate] {
        &self.pop
    }

    /// Genomes in the cache.
    pub fn cached(&self) -> usize {
        self.cache.len()
    }

    /// Breed the next generation (the first: seed it).
    pub fn generation(&mut self, problem: &Problem) -> GenerationReport {
        let misses = self.cache.misses();
        if self.pop.is_empty() {
            for i in 0..self.params.population {
                let g = seed_genome(&mut self.rng, problem, i);
                let fitness = self.cache.fitness(problem, &g);
                self.pop.push(Candidate { fitness, genome: g });
            }
        } else {
            self.breed(problem);
        }
        self.generation += 1;
        let best_of = |pop: &[Candidate]| {
            pop.iter()
                .enumerate()
                .min_by(|a, b| a.1.fitness.cmp_key(&b.1.fitness))
                .map_or(0, |(i, _)| i)
        };
        let mut bi = best_of(&self.pop);
        let v = self
            .pop
            .get(bi)
            .map_or(f64::INFINITY, |c| c.fitness.value());
        if v < self.best_value {
            self.best_value = v;
            self.stale = 0;
        } else {
            self.stale += 1;
        }
        let patience = (self.params.stall / 4).max(1);
        if self.is_memetic(problem)
            && self.stale >= patience
            && self.pop.get(bi).is_some_and(|c| {
                c.fitness.value().is_finite() && self.refined.as_ref() != Some(&c.genome)
            })
        {
            self.refine(problem, bi);
            bi = best_of(&self.pop);
            let v = self.pop[bi].fitness.value();
            if v < self.best_value {
                self.best_value = v;
                self.stale = 0;
            }
        }
        let (mean, worst) = feasible_stats(self.pop.iter().map(|p| &p.fitness));
        GenerationReport {
            generation: self.generation,
            evaluations: self.cache.misses() - misses
                + std::mem::take(&mut self.corridor_transitions),
            mean,
            worst,
            best: self.pop[bi].clone(),
        }
    }

    /// Elite, then children until the population is full. The draws from
    /// the generator, per child: two tournaments, the crossover decision
    /// (and its two cut points), the segment-creep decision (and its
    /// draws; only on genomes of more than one block), one mutation draw
    /// per gene (and its creep/reset draws), and a reseed if the child
    /// duplicates one already in the generation.
    fn breed(&mut self, problem: &Problem) {
        let genes = problem.genes();
        let alleles = problem.alleles();
        let block = match problem {
            Problem::Meshgrid(m) => m.meshgrid.free.len(),
            _ => 1,
        };
        let p = &self.params;
        let rng = &mut self.rng;
        let pop = &mut self.pop;
        let mut next = elitism(pop, p.elitism);
        let mut seen: HashSet<Vec<u16>> = next.iter().map(|c| c.genome.clone()).collect();
        while next.len() < p.population {
            let a = tournament(rng, pop, p.tournament);
            let b = tournament(rng, pop, p.tournament);
            let mut child = pop[a].genome.clone();
            if rng.unit() < p.crossover {
                two_point_crossover(rng, &mut child, &pop[b].genome, block);
            }
            if block > 0 && genes > block && rng.unit() < p.segment {
                segment_creep(rng, &mut child, block, alleles);
            }
            mutate(rng, &mut child, p.mutation, p.creep, alleles);
            if genes >= block && seen.contains(&child) {
                reseed_from_first_block(rng, &mut child, block, alleles);
            }
            seen.insert(child.clone());
            let fitness = self.cache.fitness(problem, &child);
            next.push(Candidate {
                fitness,
                genome: child,
            });
        }
        *pop = next;
    }
}

impl Solver for GeneticAlgorithm {
    fn method(&self) -> Method {
        Method::Ga
    }

    fn init(&mut self, problem: &Problem) -> Result<(), PlanError> {
        self.params.validate()?;
        let cache = match self.cache_capacity {
            Some(c) => GenomeCache::with_capacity(c),
            None => GenomeCache::for_genes(problem.genes()),
        };
        *self = Self {
            cache,
            cache_capacity: self.cache_capacity,
            ..Self::new(self.params.clone())
        };
        Ok(())
    }

    fn steps(&self) -> usize {
        self.params.generations
    }

    fn step(&mut self, problem: &Problem, _state: &RunState) -> StepReport {
        let r = self.generation(problem);
        StepReport {
            mean: r.mean,
            worst: r.worst,
            evaluations: r.evaluations,
            candidate: Some(r.best),
            partial: None,
        }
    }

    fn variant(&self, problem: &Problem) -> Option<String> {
        Some(if self.is_memetic(problem) {
            format!(
                "memetic GA-DP: corridor DPs (one coordinate's whole range, the others ±{} levels) refine the best path when the GA stalls",
                self.params.refine
            )
        } else if matches!(problem, Problem::Meshgrid(_)) {
            "plain GA, as in the paper (sec. 7; refine 0)".to_owned()
        } else {
            "plain GA over k_d levels (sec. 7)".to_owned()
        })
    }

    fn terminate(&self, state: &RunState) -> Option<Termination> {
        if state.step.saturating_sub(state.best_step) >= self.params.stall {
            Some(Termination::Stalled)
        } else if self.generation >= self.params.generations {
            Some(Termination::Limit)
        } else {
            None
        }
    }
}
