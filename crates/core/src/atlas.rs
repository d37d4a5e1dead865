//! The design atlas (issue #15, item 3): figures of merit of a
//! mechanism's workspace (the 3-RPC's positions, or the PU-3RPR's poses
//! `(z, α, β)`) over a grid of two geometry parameters, so that designs can
//! be compared — GMI (eq. 4.6), the worst dexterity ζ over the reachable
//! workspace (eq. 3.5), the fraction of the workspace that is reachable,
//! non-singular and free of interference ([`crate::interference`]), and
//! the fraction lost to interference.
//!
//! Each cell is the mechanism with the two parameters set, checked by
//! [`crate::mechanism::Mechanism::with_params`] (an impossible design, e.g. `leg_min ≥
//! leg_max`, is a cell with its error, not a failed atlas), evaluated by the
//! one per-pose evaluation and the one integration that `gmi` uses
//! ([`crate::analysis::integrate`]), so a cell's GMI is exactly `gmi`'s on
//! that design (tested). Cells are spread over the cores
//! ([`crate::parallel`]).
//!
//! No UI dependency.

use serde::{Deserialize, Serialize};

use crate::analysis::{MAX_GRID_SAMPLES, integrate_in};
use crate::error::InputError;
use crate::indices::PolytopeKind;
use crate::interference::BodySizes;
use crate::limits::Limit;
use crate::mechanism::{Data, Design, Measure, Mechanism, Workspace};

/// One varied parameter: its name (one of [`crate::mechanism::Mechanism::params`]) and
/// `count` equally spaced values from `lo` to `hi` (both included).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Vary {
    /// Parameter name.
    pub name: String,
    /// First value, m.
    pub lo: f64,
    /// Last value, m.
    pub hi: f64,
    /// Number of values (1 gives `lo` alone).
    pub count: usize,
}

/// Most values along one varied parameter.
pub const MAX_VALUES: usize = 1000;

/// Most pose evaluations an atlas may take (cells × workspace samples):
/// about a minute natively.
pub const MAX_ATLAS_POSES: usize = 50_000_000;

impl Vary {
    /// Parse `NAME=LO:HI:COUNT` (e.g. `r_b=0.1:0.3:21`); the name is
    /// checked against the mechanism's by [`AtlasJob::validate`].
    ///
    /// # Errors
    /// A malformed text, non-finite or absurd values, a count of 0 or
    /// above [`MAX_VALUES`].
    pub fn parse(text: &str) -> Result<Self, String> {
        let (name, range) = text
            .split_once('=')
            .ok_or_else(|| format!("expected NAME=LO:HI:COUNT, got '{}'", short(text)))?;
        let parts: Vec<&str> = range.split(':').collect();
        let [lo, hi, count] = parts.as_slice() else {
            return Err(format!("expected NAME=LO:HI:COUNT, got '{}'", short(text)));
        };
        let num = |s: &str| {
            s.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                // `+ 0.0`: a negative zero is zero.
                .map(|v| v + 0.0)
                .ok_or_else(|| format!("'{}' is not a finite number", short(s)))
        };
        let count: usize = count
            .trim()
            .parse()
            .map_err(|_| format!("'{}' is not a count", short(count)))?;
        let v = Self {
            name: name.trim().to_owned(),
            lo: num(lo)?,
            hi: num(hi)?,
            count,
        };
        v.validate().map_err(|e| e.to_string())?;
        Ok(v)
    }

    /// Check the values (finite) and the count. What a parameter may be
    /// is the mechanism's to say: each cell is built by
    /// [`crate::mechanism::Mechanism::with_params`], which checks its
    /// value against that parameter's own bounds (a length's, a speed's,
    /// a file's `bounds`), and a cell out of them is a cell with its
    /// error.
    ///
    /// # Errors
    /// As [`Vary::parse`].
    pub fn validate(&self) -> Result<(), InputError> {
        for v in [self.lo, self.hi] {
            if !v.is_finite() {
                return Err(InputError::NonFinite {
                    what: "varied value",
                    value: v,
                });
            }
        }
        if self.count == 0 || self.count > MAX_VALUES {
            #[allow(clippy::cast_precision_loss)]
            return Err(InputError::OutOfRange {
                what: "value count",
                value: self.count as f64,
                range: "1 to 1000 values per parameter",
            });
        }
        Ok(())
    }

    /// The values, `lo` to `hi`.
    pub fn values(&self) -> Vec<f64> {
        (0..self.count).map(|i| self.value(i)).collect()
    }

    /// Value `i` of [`Self::values`].
    #[allow(clippy::cast_precision_loss)]
    pub fn value(&self, i: usize) -> f64 {
        if self.count <= 1 {
            return self.lo;
        }
        let last = (self.count - 1) as f64;
        let width = self.hi - self.lo;
        let step = width * i as f64;
        if step.is_finite() {
            self.lo + step / last
        } else if width.is_finite() {
            self.lo + width * (i as f64 / last)
        } else {
            // A range wider than the largest float (-1e308 to 1e308):
            // the same points without the width.
            let t = i as f64 / last;
            self.lo * (1.0 - t) + self.hi * t
        }
    }
}

fn short(s: &str) -> String {
    crate::error::one_line(s, 80)
}

/// The figures of merit of one design.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cell {
    /// The two varied parameters' values, in the order given.
    pub values: [f64; 2],
    /// GMI, the mean of `m` over the reachable, non-singular samples
    /// (eq. 4.6), (m/s)³; `None` when none is, or the design is invalid.
    pub gmi: Option<f64>,
    /// The smallest dexterity ζ = μmin/μmax over those samples (eq. 3.5).
    pub worst_dexterity: Option<f64>,
    /// Reachable, non-singular, interference-free samples over all
    /// samples, in `[0, 1]`.
    pub reachable: f64,
    /// Samples within the joint limits whose bodies interfere, over all
    /// samples, in `[0, 1]`.
    #[serde(default)]
    pub interfering: f64,
    /// Why the design cannot be evaluated (an invalid geometry), if so.
    pub error: Option<String>,
}

/// A finished atlas: the cells row by row (the first parameter varies
/// fastest) and the best design by GMI.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Atlas {
    /// The varied parameters.
    pub vary: [Vary; 2],
    /// `vary[0].count × vary[1].count` cells.
    pub cells: Vec<Cell>,
    /// Index of the cell with the largest GMI, if any has one.
    pub best: Option<usize>,
    /// Pose evaluations made.
    pub poses: usize,
}

/// What an atlas evaluates at every design: the mechanism and what it
/// keeps fixed, the limits, the polytope, and the workspace grid. A serde
/// value, so it crosses the worker's protocol
/// ([`crate::worker::Task::Atlas`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AtlasJob {
    /// The mechanism and the design the two parameters vary around.
    pub design: Design,
    /// The two varied parameters (distinct).
    pub vary: [Vary; 2],
    /// Speed limits, one per actuator.
    pub limits: Vec<Limit>,
    /// Which polytope gives `m` and ζ.
    pub polytope: PolytopeKind,
    /// The workspace box: positions (3-RPC) or poses `(z, α, β)`
    /// (PU-3RPR).
    pub workspace: Workspace,
    /// Grid counts, one per task coordinate (cell midpoints).
    pub grid: Vec<usize>,
    /// The bodies checked for interference at every pose.
    #[serde(default)]
    pub bodies: BodySizes,
}

impl AtlasJob {
    /// Check everything before any work: the parameters (distinct, known,
    /// in range), the limits' count, the grid, and the total work
    /// (cells × samples ≤ [`MAX_ATLAS_POSES`]).
    ///
    /// # Errors
    /// The first bad setting, in words.
    pub fn validate(&self) -> Result<(), InputError> {
        let mechanism = self.design.build()?;
        for v in &self.vary {
            v.validate()?;
            if !mechanism.params().iter().any(|p| *p == v.name.as_str()) {
                // The mechanism's own error names its parameters.
                mechanism.with_params(&[(&v.name, 0.0)])?;
            }
        }
        if self.vary[0].name == self.vary[1].name {
            return Err(InputError::UnknownParameter {
                name: format!("{} (twice)", self.vary[0].name),
                known: crate::name::Name::new("two different parameters"),
            });
        }
        Measure::new(&*mechanism, &self.limits, self.polytope, Some(&self.bodies))?;
        for l in &self.limits {
            l.validate()?;
        }
        let n = mechanism.task().len();
        for (what, got) in [
            ("grid counts", self.grid.len()),
            ("workspace bounds", self.workspace.dim()),
        ] {
            if got != n {
                return Err(InputError::WrongLength {
                    what,
                    expected: n,
                    got,
                });
            }
        }
        if self.grid.contains(&0) {
            return Err(InputError::EmptyGrid(self.grid.clone()));
        }
        #[allow(clippy::cast_precision_loss)]
        let poses = self.grid.iter().map(|&n| n as f64).product::<f64>()
            * (self.vary[0].count * self.vary[1].count) as f64;
        #[allow(clippy::cast_precision_loss)]
        let samples = self.grid.iter().map(|&n| n as f64).product::<f64>();
        #[allow(clippy::cast_precision_loss)]
        if samples > MAX_GRID_SAMPLES as f64 || poses > MAX_ATLAS_POSES as f64 {
            return Err(InputError::TooLarge {
                what: "the atlas",
                size: poses,
                unit: "pose evaluations (cells × grid samples)",
                limit: MAX_ATLAS_POSES as f64,
            });
        }
        // What this mechanism's designs and poses cost: a file compiles
        // once per design.
        mechanism.cost(self.polytope).check(
            "the atlas",
            self.cells(),
            self.grid.iter().product(),
        )?;
        Ok(())
    }

    /// The number of cells.
    pub fn cells(&self) -> usize {
        // Saturating: a count from a hand-edited state is checked by
        // `validate`, which may not have run yet.
        self.vary[0].count.saturating_mul(self.vary[1].count)
    }

    /// Evaluate cell `i` (the first parameter varies fastest).
    pub fn cell(&self, i: usize) -> Cell {
        match self.design.build() {
            Ok(base) => self.cell_of(&*base, &mut Data::new(), i),
            Err(e) => self.cell_error(i, e.to_string()),
        }
    }

    /// Cell `i`'s values, without a result: `e` says why.
    /// Cell `i`'s two values (the first parameter varies fastest).
    fn values_of(&self, i: usize) -> [f64; 2] {
        let n = self.vary[0].count.max(1);
        [self.vary[0].value(i % n), self.vary[1].value(i / n)]
    }

    fn cell_error(&self, i: usize, e: String) -> Cell {
        Cell {
            values: self.values_of(i),
            gmi: None,
            worst_dexterity: None,
            reachable: 0.0,
            interfering: 0.0,
            error: Some(e),
        }
    }

    /// Cell `i` of `base`, the job's design built once (a file is then
    /// compiled once per job, and each design is its tape at other
    /// values).
    fn cell_of(&self, base: &dyn Mechanism, data: &mut Data, i: usize) -> Cell {
        let values = self.values_of(i);
        let error = |e: String| Cell {
            values,
            gmi: None,
            worst_dexterity: None,
            reachable: 0.0,
            interfering: 0.0,
            error: Some(e),
        };
        let built = (|| {
            let mechanism = base.with_params(&[
                (&self.vary[0].name, values[0]),
                (&self.vary[1].name, values[1]),
            ])?;
            // A varied speed is its actuators' symmetric limit.
            let mut limits = self.limits.clone();
            for (v, value) in self.vary.iter().zip(values) {
                if let Some(r) = mechanism.speed_param(&v.name) {
                    limits[r].fill(Limit::symmetric(value)?);
                }
            }
            Ok::<_, InputError>((mechanism, limits))
        })();
        let (mechanism, limits) = match built {
            Ok(b) => b,
            Err(e) => return error(e.to_string()),
        };
        let measure = Measure::new(&*mechanism, &limits, self.polytope, Some(&self.bodies));
        let sums = measure.map_err(Into::into).and_then(|m| {
            integrate_in(
                self.workspace,
                &self.grid,
                data,
                |d, p| mechanism.summary(d, p, &m).map(|s| (s.volume, s.dexterity)),
                &|_, _| {},
            )
        });
        let t = match sums {
            Ok(t) => t,
            Err(e) => return error(e.to_string()),
        };
        #[allow(clippy::cast_precision_loss)]
        let (total, ok) = (self.grid.iter().product::<usize>() as f64, t.samples as f64);
        Cell {
            values,
            gmi: (t.samples > 0).then(|| t.sum / ok),
            worst_dexterity: (t.samples > 0).then_some(t.worst),
            reachable: ok / total,
            #[allow(clippy::cast_precision_loss)]
            interfering: t.excluded_interference as f64 / total,
            error: None,
        }
    }

    /// Cells `range`, spread over the cores.
    pub fn cells_in(&self, range: std::ops::Range<usize>) -> Vec<Cell> {
        match self.design.build() {
            Ok(base) => {
                crate::parallel::map_init(range, true, Data::new, |d, i| self.cell_of(&*base, d, i))
            }
            Err(e) => range.map(|i| self.cell_error(i, e.to_string())).collect(),
        }
    }

    /// The best cell by GMI: the first of equal GMIs (the lowest values of
    /// the parameters).
    pub fn best_of(cells: &[Cell]) -> Option<usize> {
        cells
            .iter()
            .enumerate()
            .filter_map(|(i, c)| c.gmi.map(|g| (i, g)))
            .fold(None, |best: Option<(usize, f64)>, (i, g)| match best {
                Some((_, b)) if b >= g => best,
                _ => Some((i, g)),
            })
            .map(|(i, _)| i)
    }

    /// The whole atlas; `progress(done, total)` after every cell, and a
    /// `cancel` checked before every cell (a cancelled atlas returns
    /// `None`).
    ///
    /// # Errors
    /// A bad setting ([`AtlasJob::validate`]).
    pub fn run(
        &self,
        cancel: &std::sync::atomic::AtomicBool,
        progress: &(dyn Fn(usize, usize) + Sync),
    ) -> Result<Option<Atlas>, InputError> {
        use std::sync::atomic::{AtomicUsize, Ordering};
        self.validate()?;
        let base = self.design.build()?;
        let n = self.cells();
        let done = AtomicUsize::new(0);
        let one = |d: &mut Data, i: usize| -> Option<Cell> {
            if cancel.load(Ordering::Relaxed) {
                return None;
            }
            let c = self.cell_of(&*base, d, i);
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, n);
            Some(c)
        };
        let cells = crate::parallel::map_init(0..n, true, Data::new, one);
        let Some(cells) = cells.into_iter().collect::<Option<Vec<Cell>>>() else {
            return Ok(None);
        };
        let best = Self::best_of(&cells);
        Ok(Some(Atlas {
            vary: self.vary.clone(),
            cells,
            best,
            poses: n * self.grid.iter().product::<usize>(),
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanism::Mechanism;
    use crate::robots::pu3rpr::{Pu3rpr, Pu3rprGeometry, Pu3rprMechanism, TaskPart};
    use crate::robots::rpc3::{Actuation, Rpc3Mechanism};
    use approx::assert_relative_eq;

    fn job(vary: [Vary; 2], grid: [usize; 3]) -> AtlasJob {
        AtlasJob {
            design: Rpc3Mechanism::default().design(),
            vary,
            limits: Actuation::Mixed.default_limits(),
            polytope: PolytopeKind::Sum,
            workspace: crate::robots::rpc3::WORKSPACE,
            grid: grid.to_vec(),
            bodies: Default::default(),
        }
    }

    #[test]
    fn varies_parse_and_bad_ones_say_why() {
        let v = Vary::parse("r_b=0.1:0.3:21").unwrap();
        assert_eq!((v.name.as_str(), v.count), ("r_b", 21));
        assert_relative_eq!(v.values()[20], 0.3, epsilon = 1e-15);
        assert_relative_eq!(v.values()[10], 0.2, epsilon = 1e-15);
        for (text, want) in [
            ("r_b", "NAME=LO:HI:COUNT"),
            ("r_b=0:inf:3", "not a finite number"),
            ("r_b=0:nan:3", "not a finite number"),
            ("r_b=0:1:0", "1 to 1000"),
            ("r_b=0:1:1000000", "1 to 1000"),
            ("r_b=0:1:-1", "not a count"),
        ] {
            let e = Vary::parse(text).unwrap_err();
            assert!(e.contains(want), "{text}: {e}");
        }
        // What a value may be is the parameter's (each cell is checked by
        // the mechanism, issue #34): an absurd range parses, with finite
        // values even wider than the largest float.
        let v = Vary::parse("r_b=-1e308:1e308:5").unwrap();
        assert!(v.values().iter().all(|x| x.is_finite()), "{:?}", v.values());
        assert_eq!(v.values()[2], 0.0);
        // Names are the mechanism's, checked with the job.
        let mut j = job(
            [
                Vary::parse("r_x=0:1:3").unwrap(),
                Vary::parse("r_a=0.4:0.6:3").unwrap(),
            ],
            [2, 2, 2],
        );
        let e = j.validate().unwrap_err().to_string();
        assert!(e.contains("unknown parameter 'r_x'"), "{e}");
        j.vary[0] = Vary::parse("r_a=0.4:0.6:3").unwrap();
        assert!(j.validate().unwrap_err().to_string().contains("twice"));
    }

    #[test]
    fn a_pu3rpr_cell_equals_its_gmi_over_poses() {
        let j = AtlasJob {
            design: Pu3rprMechanism {
                part: TaskPart::Angular,
                ..Default::default()
            }
            .design(),
            vary: [
                Vary::parse("platform_radius=0.15:0.25:3").unwrap(),
                Vary::parse("cylinder_max=0.7:0.9:2").unwrap(),
            ],
            limits: Pu3rpr::default().default_limits(),
            polytope: PolytopeKind::Sum,
            workspace: Pu3rprMechanism::default().workspace(),
            grid: vec![4, 4, 4],
            bodies: BodySizes::default(),
        };
        let c = j.cell(1);
        assert_eq!(c.values, [0.2, 0.7]);
        let mut g = Pu3rprGeometry::default();
        g.cylinder_length[1] = 0.7;
        let m = Pu3rprMechanism::new(g, TaskPart::Angular).unwrap();
        let bodies = BodySizes::default();
        let gmi = crate::analysis::gmi(
            &m,
            &Measure::new(&m, &j.limits, PolytopeKind::Sum, Some(&bodies)).unwrap(),
            m.workspace(),
            &[4, 4, 4],
            &|_, _| {},
        )
        .unwrap();
        assert_eq!(c.gmi, Some(gmi.gmi));
        // A varied speed is that actuator's limit: GMI grows with it
        // (eq. 3.4: the cables' zonotope scales with their speed).
        let mut speeds = j.clone();
        speeds.vary[1] = Vary::parse("cable_speed=0.25:0.5:2").unwrap();
        let (slow, fast) = (speeds.cell(1).gmi.unwrap(), speeds.cell(4).gmi.unwrap());
        assert!(fast > slow * 1.5, "{slow} → {fast}");
        // A 3-RPC name is not the PU-3RPR's.
        let mut bad = j.clone();
        bad.vary[0] = Vary::parse("r_b=0.1:0.2:2").unwrap();
        assert!(
            bad.validate()
                .unwrap_err()
                .to_string()
                .contains("platform_radius")
        );
    }

    #[test]
    fn a_cell_equals_the_gmi_of_its_design_and_bad_designs_are_cells() {
        let j = job(
            [
                Vary::parse("r_b=0.15:0.25:3").unwrap(),
                Vary::parse("leg_max=0.7:0.9:3").unwrap(),
            ],
            [5, 5, 5],
        );
        let a = j
            .run(&std::sync::atomic::AtomicBool::new(false), &|_, _| {})
            .unwrap()
            .unwrap();
        assert_eq!(a.cells.len(), 9);
        // Cell 4 is r_b = 0.2, leg_max = 0.8: the paper's design.
        let c = &a.cells[4];
        assert_eq!(c.values, [0.2, 0.8]);
        let (m, limits, bodies) = (
            Rpc3Mechanism::default(),
            Actuation::Mixed.default_limits(),
            BodySizes::default(),
        );
        let g = crate::analysis::gmi(
            &m,
            &Measure::new(&m, &limits, PolytopeKind::Sum, Some(&bodies)).unwrap(),
            crate::robots::rpc3::WORKSPACE,
            &[5, 5, 5],
            &|_, _| {},
        )
        .unwrap();
        assert_relative_eq!(c.gmi.unwrap(), g.gmi, max_relative = 1e-12);
        #[allow(clippy::cast_precision_loss)]
        let share = g.samples as f64 / 125.0;
        assert_relative_eq!(c.reachable, share, epsilon = 1e-15);
        let best = a.best.unwrap();
        assert!(
            a.cells
                .iter()
                .all(|x| x.gmi.unwrap_or(0.0) <= a.cells[best].gmi.unwrap())
        );
        // leg_min ≥ leg_max is a cell with its error, not a failed atlas.
        let j = job(
            [
                Vary::parse("leg_min=0.4:0.9:2").unwrap(),
                Vary::parse("r_b=0.2:0.2:1").unwrap(),
            ],
            [2, 2, 2],
        );
        let a = j
            .run(&std::sync::atomic::AtomicBool::new(false), &|_, _| {})
            .unwrap()
            .unwrap();
        assert!(a.cells[1].error.is_some() && a.cells[1].gmi.is_none());
        assert!(a.cells[0].error.is_none());
    }

    #[test]
    fn absurd_atlases_are_refused_before_work_and_cancel_stops() {
        let big = job(
            [
                Vary::parse("r_b=0.1:0.3:1000").unwrap(),
                Vary::parse("r_a=0.4:0.6:1000").unwrap(),
            ],
            [11, 11, 11],
        );
        let e = big.validate().unwrap_err().to_string();
        assert!(e.contains("pose evaluations") && e.contains("5e7"), "{e}");
        let same = job(
            [
                Vary::parse("r_b=0.1:0.3:2").unwrap(),
                Vary::parse("r_b=0.1:0.3:2").unwrap(),
            ],
            [2, 2, 2],
        );
        assert!(same.validate().unwrap_err().to_string().contains("twice"));
        let j = job(
            [
                Vary::parse("r_b=0.1:0.3:4").unwrap(),
                Vary::parse("r_a=0.4:0.6:4").unwrap(),
            ],
            [3, 3, 3],
        );
        let cancel = std::sync::atomic::AtomicBool::new(true);
        assert_eq!(j.run(&cancel, &|_, _| {}).unwrap(), None);
    }
}
