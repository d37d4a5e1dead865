//! Observers of a run, in the spirit of argmin's `Observe` and
//! `ObserverMode`: each one chooses how often it hears.

use super::planner::Progress;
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
