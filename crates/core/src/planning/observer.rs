//! Observers of a run, in the spirit of argmin's `Observe` and
//! `ObserverMode`: each one chooses how often it hears.

use serde::{Deserialize, Serialize};

use super::solver::{Method, Termination};

/// How often an [`Observer`] hears of a step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum ObserverMode {
    /// After every step.
    #[default]
    Always,
    /// After every `n`-th step (steps `n`, `2n`, …; `Every(0)` as
    /// `Every(1)`).
    Every(usize),
    /// After a step that improved the best complete genome.
    NewBest,
}

impl ObserverMode {
    /// Whether step `step` (from 1) is heard; `improved`: it improved the
    /// best.
    pub fn wants(self, step: usize, improved: bool) -> bool {
        match self {
            Self::Always => true,
            Self::Every(n) => step.is_multiple_of(n.max(1)),
            Self::NewBest => improved,
        }
    }
}

/// Something that follows a run: a progress bar, a log, a channel to a UI.
///
/// Closures `FnMut(&Progress)` are observers too.
pub trait Observer {
    /// Before the first step: the solver and the steps expected.
    fn observe_init(&mut self, _method: Method, _steps: usize) {}

    /// After a step, as often as the observer's [`ObserverMode`] says.
    fn observe_step(&mut self, progress: &Progress);

    /// Once, when the run ends: why. (Whatever the mode: the last step
    /// itself is reported only if the mode wants it.)
    fn observe_final(&mut self, _termination: Termination) {}
}

impl<F: FnMut(&Progress)> Observer for F {
    fn observe_step(&mut self, progress: &Progress) {
        self(progress);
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
    /// Set on the last step: why the run ended there.
    #[serde(default)]
    pub termination: Option<Termination>,
}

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
