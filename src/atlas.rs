//! The design atlas (issue #15, item 3): figures of merit of a
//! mechanism's workspace (the 3-RPC's positions, or the PU-3RPR's poses
//! `(z, α, β)`) over a grid of two geometry parameters, so that designs can
//! be compared — GMI (eq. 4.6), the worst dexterity ζ over the reachable
//! workspace (eq. 3.5), the fraction of the workspace that is reachable,
//! non-singular and free of interference ([`crate::interference`]), and
//! the fraction lost to interference.
//!
//! Each cell is a geometry with the two parameters set, checked by
//! [`Rpc3::new`] or [`Pu3rpr::new`] (an impossible design, e.g. `leg_min ≥ leg_max`, is a
//! cell with its error, not a failed atlas), evaluated on the same
//! workspace grid as `gmi` and with the same midpoint rule, so a cell's
//! GMI is exactly `gmi`'s on that design (tested). Cells are computed on
//! all cores natively (rayon), on one in the browser.
//!
//! No UI dependency.

use serde::{Deserialize, Serialize};

use crate::analysis::{MAX_GRID_SAMPLES, midpoints};
use crate::error::InputError;
use crate::indices::PolytopeKind;
use crate::interference::BodySizes;
use crate::limits::Limit;
use crate::polytope::P3;
use crate::robots::KinematicsError;
use crate::robots::pu3rpr::{Pu3rpr, Pu3rprGeometry, TaskPart};
use crate::robots::rpc3::{Actuation, Rpc3, Rpc3Geometry, Workspace};

/// One varied parameter: its name ([`Rpc3Geometry::PARAMS`] or
/// [`Pu3rprGeometry::PARAMS`]) and `count` equally spaced values from `lo`
/// to `hi` (both included).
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

    /// Check the values (within ±1e3 m) and the count.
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
            if v.abs() > crate::robots::MAX_POSE {
                return Err(InputError::OutOfRange {
                    what: "varied value",
                    value: v,
                    range: "within ±1e3 m",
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
        if self.count == 1 {
            return vec![self.lo];
        }
        (0..self.count)
            .map(|i| self.lo + (self.hi - self.lo) * i as f64 / (self.count - 1) as f64)
            .collect()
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

/// The mechanism an atlas varies, with what it keeps fixed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Design {
    /// The 3-RPC: the geometry the parameters vary around, and its
    /// actuated joints. The workspace is in positions (m).
    Rpc3 {
        /// The base design.
        geometry: Rpc3Geometry,
        /// Actuated joints.
        actuation: Actuation,
    },
    /// The PU-3RPR: the geometry, and which part of its polytope is `m`.
    /// The workspace is in poses `(z, α, β)` (m, rad, rad).
    Pu3rpr {
        /// The base design.
        geometry: Pu3rprGeometry,
        /// The whole polytope's volume, or its axial or angular part.
        part: TaskPart,
    },
}

impl Design {
    /// The names of the parameters it may vary.
    pub fn params(&self) -> &'static [&'static str] {
        match self {
            Self::Rpc3 { .. } => &Rpc3Geometry::PARAMS,
            Self::Pu3rpr { .. } => &Pu3rprGeometry::PARAMS,
        }
    }

    /// Set parameter `name` of the base geometry.
    ///
    /// # Errors
    /// An unknown name.
    pub fn set(&mut self, name: &str, v: f64) -> Result<(), InputError> {
        match self {
            Self::Rpc3 { geometry, .. } => geometry.set(name, v),
            Self::Pu3rpr { geometry, .. } => geometry.set(name, v),
        }
    }

    /// The value of parameter `name` in the base geometry.
    pub fn get(&self, name: &str) -> Option<f64> {
        match self {
            Self::Rpc3 { geometry, .. } => geometry.get(name),
            Self::Pu3rpr { geometry, .. } => geometry.get(name),
        }
    }

    /// The mechanism's name in the CLI (`rpc3`, `pu3rpr`).
    pub fn robot(&self) -> &'static str {
        match self {
            Self::Rpc3 { .. } => "rpc3",
            Self::Pu3rpr { .. } => "pu3rpr",
        }
    }
}

/// The PU-3RPR's default atlas workspace: `z ∈ [0.45, 0.65]` m, α and β
/// within ±0.35 rad (the ranges of sec. 8.3's planning meshgrid).
pub fn pu3rpr_workspace() -> Workspace {
    Workspace {
        min: [0.45, -0.35, -0.35],
        max: [0.65, 0.35, 0.35],
    }
}

/// A cell's mechanism, built once per cell.
enum Built {
    Rpc3(Rpc3, Actuation),
    /// With the cell's limits: a varied `cable_speed` or `cylinder_speed`
    /// is that actuator's symmetric limit.
    Pu3rpr(Pu3rpr, TaskPart, Vec<Limit>),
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
    /// Grid counts along each coordinate (cell midpoints).
    pub grid: [usize; 3],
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
        for v in &self.vary {
            v.validate()?;
            if !self.design.params().contains(&v.name.as_str()) {
                // The robot's own error names its parameters.
                self.design.clone().set(&v.name, 0.0)?;
            }
        }
        if self.vary[0].name == self.vary[1].name {
            return Err(InputError::UnknownParameter {
                name: format!("{} (twice)", self.vary[0].name),
                known: "two different parameters",
            });
        }
        let actuators = match &self.design {
            Design::Rpc3 { actuation, .. } => actuation.count(),
            Design::Pu3rpr { .. } => 4,
        };
        if self.limits.len() != actuators {
            return Err(InputError::WrongLength {
                what: "limits",
                expected: actuators,
                got: self.limits.len(),
            });
        }
        if matches!(self.design, Design::Pu3rpr { .. }) && self.polytope != PolytopeKind::Sum {
            return Err(InputError::UnknownParameter {
                name: "consistent".into(),
                known: "the PU-3RPR atlas uses its task polytope (--polytope sum)",
            });
        }
        for l in &self.limits {
            l.validate()?;
        }
        self.bodies.validate()?;
        if self.grid.contains(&0) {
            return Err(InputError::EmptyGrid(self.grid));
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
        let (a, b) = (self.vary[0].values(), self.vary[1].values());
        let values = [a[i % a.len()], b[i / a.len()]];
        let mut d = self.design.clone();
        let robot = (|| {
            d.set(&self.vary[0].name, values[0])?;
            d.set(&self.vary[1].name, values[1])?;
            Ok::<_, InputError>(match d {
                Design::Rpc3 {
                    geometry,
                    actuation,
                } => Built::Rpc3(Rpc3::new(geometry)?, actuation),
                Design::Pu3rpr { geometry, part } => {
                    let mut limits = self.limits.clone();
                    for v in &self.vary {
                        match v.name.as_str() {
                            "cable_speed" => {
                                limits[..3].fill(Limit::symmetric(geometry.cable_speed)?);
                            }
                            "cylinder_speed" => {
                                limits[3] = Limit::symmetric(geometry.cylinder_speed)?;
                            }
                            _ => {}
                        }
                    }
                    Built::Pu3rpr(Pu3rpr::new(geometry)?, part, limits)
                }
            })
        })();
        let robot = match robot {
            Ok(r) => r,
            Err(e) => {
                return Cell {
                    values,
                    gmi: None,
                    worst_dexterity: None,
                    reachable: 0.0,
                    interfering: 0.0,
                    error: Some(e.to_string()),
                };
            }
        };
        let w = &self.workspace;
        let xs = midpoints(w.min[0], w.max[0], self.grid[0]);
        let ys = midpoints(w.min[1], w.max[1], self.grid[1]);
        let zs = midpoints(w.min[2], w.max[2], self.grid[2]);
        // Summed per z-layer, then the layers in order: `gmi`'s order, so
        // that a cell's GMI is `gmi`'s to the last bit.
        let (mut sum, mut ok, mut hit, mut worst) = (0.0, 0usize, 0usize, f64::INFINITY);
        for &z in &zs {
            let mut layer = 0.0;
            for &y in &ys {
                for &x in &xs {
                    match self.evaluate(&robot, [x, y, z]) {
                        Ok((m, zeta)) => {
                            layer += m;
                            ok += 1;
                            worst = worst.min(zeta);
                        }
                        Err(KinematicsError::Interference { .. }) => hit += 1,
                        Err(_) => {}
                    }
                }
            }
            sum += layer;
        }
        #[allow(clippy::cast_precision_loss)]
        let total = (xs.len() * ys.len() * zs.len()) as f64;
        #[allow(clippy::cast_precision_loss)]
        Cell {
            values,
            gmi: (ok > 0).then(|| sum / ok as f64),
            worst_dexterity: (ok > 0).then_some(worst),
            reachable: ok as f64 / total,
            interfering: hit as f64 / total,
            error: None,
        }
    }

    /// Cells `range` (on all cores natively, one in the browser).
    pub fn cells_in(&self, range: std::ops::Range<usize>) -> Vec<Cell> {
        #[cfg(not(target_arch = "wasm32"))]
        {
            use rayon::prelude::*;
            range.into_par_iter().map(|i| self.cell(i)).collect()
        }
        #[cfg(target_arch = "wasm32")]
        {
            range.map(|i| self.cell(i)).collect()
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

    /// `m` and ζ at one pose (the same `m` and the same exclusions as
    /// `gmi`: out of reach, then interference, then singular).
    fn evaluate(&self, robot: &Built, p: P3) -> Result<(f64, f64), KinematicsError> {
        match robot {
            Built::Rpc3(robot, actuation) => {
                let legs = robot.inverse_kinematics(p)?;
                crate::interference::check_rpc3_legs(robot, &legs, p, &self.bodies)?;
                let s = match self.polytope {
                    PolytopeKind::Sum => {
                        Rpc3::mixed_zonotope_of(&legs, *actuation, &self.limits)?.summary()
                    }
                    PolytopeKind::Consistent => robot
                        .velocity_model(p, *actuation, &self.limits)?
                        .consistent_polytope()?
                        .summary()?,
                };
                Ok((s.volume, s.dexterity))
            }
            Built::Pu3rpr(robot, part, limits) => {
                robot.inverse_kinematics(p)?;
                crate::interference::check_pu3rpr(robot, p, &self.bodies)?;
                let z = robot.polytope(p, limits)?;
                let s = match part {
                    TaskPart::Volume => z.summary(),
                    TaskPart::Axial => z.project(&[0])?.summary(),
                    TaskPart::Angular => z.project(&[1, 2])?.summary(),
                };
                Ok((s.volume, s.dexterity))
            }
        }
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
        let n = self.cells();
        let done = AtomicUsize::new(0);
        let one = |i: usize| -> Option<Cell> {
            if cancel.load(Ordering::Relaxed) {
                return None;
            }
            let c = self.cell(i);
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, n);
            Some(c)
        };
        #[cfg(not(target_arch = "wasm32"))]
        let cells: Vec<Option<Cell>> = {
            use rayon::prelude::*;
            (0..n).into_par_iter().map(one).collect()
        };
        #[cfg(target_arch = "wasm32")]
        let cells: Vec<Option<Cell>> = (0..n).map(one).collect();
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
    use approx::assert_relative_eq;

    fn job(vary: [Vary; 2], grid: [usize; 3]) -> AtlasJob {
        AtlasJob {
            design: Design::Rpc3 {
                geometry: Rpc3Geometry::default(),
                actuation: Actuation::Mixed,
            },
            vary,
            limits: Actuation::Mixed.default_limits(),
            polytope: PolytopeKind::Sum,
            workspace: Workspace::default(),
            grid,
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
            ("r_b=0:1e300:3", "within ±1e3"),
            ("r_b=0:nan:3", "not a finite number"),
            ("r_b=0:1:0", "1 to 1000"),
            ("r_b=0:1:1000000", "1 to 1000"),
            ("r_b=0:1:-1", "not a count"),
        ] {
            let e = Vary::parse(text).unwrap_err();
            assert!(e.contains(want), "{text}: {e}");
        }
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
            design: Design::Pu3rpr {
                geometry: Pu3rprGeometry::default(),
                part: TaskPart::Angular,
            },
            vary: [
                Vary::parse("platform_radius=0.15:0.25:3").unwrap(),
                Vary::parse("cylinder_max=0.7:0.9:2").unwrap(),
            ],
            limits: Pu3rpr::default().default_limits(),
            polytope: PolytopeKind::Sum,
            workspace: pu3rpr_workspace(),
            grid: [4, 4, 4],
            bodies: BodySizes::default(),
        };
        let c = j.cell(1);
        assert_eq!(c.values, [0.2, 0.7]);
        let mut g = Pu3rprGeometry::default();
        g.cylinder_length[1] = 0.7;
        let gmi = crate::analysis::pu3rpr_gmi(
            &Pu3rpr::new(g).unwrap(),
            &j.limits,
            TaskPart::Angular,
            Some(&BodySizes::default()),
            pu3rpr_workspace(),
            [4, 4, 4],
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
        let g = crate::analysis::Rpc3Eval {
            robot: &Rpc3::default(),
            actuation: Actuation::Mixed,
            limits: &Actuation::Mixed.default_limits(),
            kind: PolytopeKind::Sum,
            bodies: Some(&BodySizes::default()),
        }
        .gmi(Workspace::default(), [5, 5, 5], &|_, _| {})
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
