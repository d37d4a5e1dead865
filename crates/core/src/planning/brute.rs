//! Brute force: every genome, in chunks — the check of DP and GA-DP on
//! tiny problems.

use super::PlanError;
use super::problem::Problem;
use super::solver::{Candidate, Method, RunState, Solver, StepReport, Termination, feasible_stats};

/// Genomes evaluated per step.
pub const CHUNK: u64 = 4096;

/// Most genomes brute force will try.
pub const MAX_GENOMES: f64 = 1e6;

/// Every genome `0 ≤ idx < alleles^genes` in order (gene `i` is digit `i`
/// of `idx` in base `alleles`), [`CHUNK`] per step.
///
/// # Algorithm
/// `alleles^genes` evaluations (at most [`MAX_GENOMES`]); the first of
/// equally fit genomes wins.
#[derive(Clone, Debug, Default)]
pub struct BruteForce {
    next: u64,
    total: u64,
}

/// What one chunk did (before it becomes a [`StepReport`]).
#[derive(Clone, Debug, PartialEq)]
pub struct ChunkReport {
    /// Genomes `first..end` were tried.
    pub first: u64,
    /// One past the last genome tried.
    pub end: u64,
    /// Mean `V` of the chunk's feasible genomes (+∞ if none).
    pub mean: f64,
    /// Worst `V` of the chunk's feasible genomes (+∞ if none).
    pub worst: f64,
    /// The chunk's best genome (the first of equals).
    pub best: Option<Candidate>,
}

impl BruteForce {
    /// A solver; [`Solver::init`] sizes it for a problem.
    pub fn new() -> Self {
        Self::default()
    }

    /// Genomes in all.
    pub fn total(&self) -> u64 {
        self.total
    }

    /// Try the next chunk.
    pub fn chunk(&mut self, problem: &Problem) -> ChunkReport {
        let genes = problem.genes();
        let alleles = problem.alleles() as u64;
        let first = self.next;
        let end = (first + CHUNK).min(self.total);
        let mut fits = Vec::with_capacity(CHUNK as usize);
        let mut best: Option<Candidate> = None;
        let mut g = vec![0u16; genes];
        for idx in first..end {
            let mut rest = idx;
            for x in &mut g {
                *x = (rest % alleles) as u16;
                rest /= alleles;
            }
            let c = problem.evaluate(&g);
            fits.push(c);
            if best.as_ref().is_none_or(|b| c.better(&b.fitness)) {
                best = Some(Candidate {
                    fitness: c,
                    genome: g.clone(),
                });
            }
        }
        self.next = end;
        let (mean, worst) = feasible_stats(fits.iter());
        ChunkReport {
            first,
            end,
            mean,
            worst,
            best,
        }
    }
}

impl Solver for BruteForce {
    fn method(&self) -> Method {
        Method::Brute
    }

    fn init(&mut self, problem: &Problem) -> Result<(), PlanError> {
        let genes = problem.genes();
        let alleles = problem.alleles();
        // genes ≤ 2·MAX_STAGES (validated): the cast is exact.
        #[allow(clippy::cast_possible_truncation, clippy::cast_possible_wrap)]
        let total = (alleles as f64).powi(genes as i32);
        if total > MAX_GENOMES {
            return Err(PlanError::TooLarge(format!(
                "brute force would try {alleles}^{genes} ≈ {total:.1e} paths (at most 10^6)"
            )));
        }
        *self = Self {
            next: 0,
            total: total as u64,
        };
        Ok(())
    }

    fn steps(&self) -> usize {
        self.total.div_ceil(CHUNK) as usize
    }

    fn step(&mut self, problem: &Problem, _state: &RunState) -> StepReport {
        let r = self.chunk(problem);
        StepReport {
            mean: r.mean,
            worst: r.worst,
            evaluations: r.end - r.first,
            candidate: r.best,
            partial: None,
        }
    }

    fn terminate(&self, state: &RunState) -> Option<Termination> {
        if self.next < self.total {
            return None;
        }
        let feasible = state
            .best
            .as_ref()
            .is_some_and(|b| b.fitness.infeasible == 0);
        Some(if feasible {
            Termination::Converged
        } else {
            Termination::Infeasible
        })
    }
}
