//! Plot data computed a slice at a time, inside a per-frame time budget,
//! so that the frame never stalls (the same code natively and in the
//! browser, where there are no threads): indices along z (paper Fig. 5 /
//! Table 3) and a workspace slice at the current z (Fig. 4).

use web_time::{Duration, Instant};

use crate::indices::Indices;
use crate::pose::Pose;

use super::model::{Excluded, Settings, ViewToggles};

/// Samples along z.
pub const Z_SAMPLES: usize = 61;
/// Cells per side of the heat map.
pub const MAP_SIDE: usize = 41;

/// A list of poses whose indices are computed a few at a time.
#[derive(Clone, Debug)]
pub struct PlotJob {
    key: Settings,
    /// The task coordinates it varies.
    axes: Vec<usize>,
    poses: Vec<Pose>,
    /// One result per pose, filled in order (or why there is none).
    pub cells: Vec<Result<Indices, Excluded>>,
}

impl PlotJob {
    fn new(key: Settings, axes: Vec<usize>, poses: Vec<Pose>) -> Self {
        Self {
            key,
            axes,
            cells: Vec::with_capacity(poses.len()),
            poses,
        }
    }

    /// Whether all poses are done.
    pub fn is_done(&self) -> bool {
        self.cells.len() == self.poses.len()
    }

    /// Fraction done.
    pub fn progress(&self) -> f32 {
        #[allow(clippy::cast_precision_loss)]
        let f = self.cells.len() as f32 / self.poses.len().max(1) as f32;
        f
    }

    /// The task coordinates it varies (the curve's one, the map's two).
    pub fn axes(&self) -> &[usize] {
        &self.axes
    }

    /// The poses.
    pub fn poses(&self) -> &[Pose] {
        &self.poses
    }

    fn step(&mut self, deadline: Instant) {
        let mut sampler = self.key.sampler();
        while !self.is_done() {
            self.cells
                .push(sampler.sample(&self.poses[self.cells.len()]));
            if self.cells.len().is_multiple_of(4) && Instant::now() >= deadline {
                break;
            }
        }
    }
}

/// The settings that a plot depends on: everything but the display and
/// the coordinates that the plot varies.
fn key(s: &Settings, vary: &[usize]) -> Settings {
    let mut k = s.clone();
    k.display = ViewToggles::default();
    for &i in vary {
        k.pose_mut()[i] = 0.0;
    }
    k
}

/// The plots' task coordinates: the one the index plot runs along, and
/// the heat map's two (none for a task of one coordinate). The user's
/// choice ([`ViewToggles::along`], [`ViewToggles::plane`]) where it is
/// the mechanism's; else along `z` (or the third coordinate, or the last)
/// and the map over the first two others.
pub fn axes(s: &Settings) -> (usize, Option<[usize; 2]>) {
    let task: Vec<_> = s.kind().task().iter().map(|t| t.name.clone()).collect();
    let n = task.len().max(1);
    let along = s.display.along.filter(|&k| k < n).unwrap_or_else(|| {
        task.iter()
            .position(|t| *t == "z")
            .unwrap_or_else(|| 2.min(n - 1))
    });
    let plane = match s.display.plane {
        Some([a, b]) if a < n && b < n && a != b => Some([a, b]),
        _ => match n {
            1 => None,
            2 => Some([0, 1]),
            _ => {
                let mut others = (0..n).filter(|&k| k != along);
                others.next().zip(others.next()).map(|(a, b)| [a, b])
            }
        },
    };
    (along, plane)
}

/// Both plots' jobs (the app's derived state: restarted when their inputs change).
#[derive(Clone, Debug, Default)]
pub struct PlotJobs {
    /// Indices along z at the current other coordinates.
    pub along_z: Option<PlotJob>,
    /// Indices over the map plane at the current z (row-major, y outer).
    pub map: Option<PlotJob>,
    /// Bumped whenever the map gains cells (to refresh its texture).
    pub map_revision: u64,
}

impl PlotJobs {
    /// Restart the jobs whose inputs changed.
    pub fn sync(&mut self, s: &Settings) {
        let (z, plane) = axes(s);
        let kz = key(s, &[z]);
        if self
            .along_z
            .as_ref()
            .is_none_or(|j| j.key != kz || j.axes != [z])
        {
            let (lo, hi) = s.pose_ranges()[z].2;
            let poses = (0..Z_SAMPLES)
                .map(|k| {
                    let mut p = s.pose();
                    #[allow(clippy::cast_precision_loss)]
                    let t = k as f64 / (Z_SAMPLES - 1) as f64;
                    p[z] = lo + (hi - lo) * t;
                    p
                })
                .collect();
            self.along_z = Some(PlotJob::new(kz, vec![z], poses));
        }
        let Some(plane) = plane else {
            self.map = None;
            return;
        };
        let km = key(s, &plane);
        if self
            .map
            .as_ref()
            .is_none_or(|j| j.key != km || j.axes != plane)
        {
            let r = s.pose_ranges();
            let (ax, ay) = (r[plane[0]].2, r[plane[1]].2);
            let mut poses = Vec::with_capacity(MAP_SIDE * MAP_SIDE);
            for iy in 0..MAP_SIDE {
                for ix in 0..MAP_SIDE {
                    let mut p = s.pose();
                    #[allow(clippy::cast_precision_loss)]
                    let f = |i: usize, (lo, hi): (f64, f64)| {
                        lo + (hi - lo) * (i as f64 + 0.5) / MAP_SIDE as f64
                    };
                    p[plane[0]] = f(ix, ax);
                    p[plane[1]] = f(iy, ay);
                    poses.push(p);
                }
            }
            self.map = Some(PlotJob::new(km, plane.to_vec(), poses));
            self.map_revision += 1;
        }
    }

    /// Work until `budget` has passed or everything is done; true while
    /// work remains.
    pub fn advance(&mut self, budget: Duration) -> bool {
        let deadline = Instant::now() + budget;
        if let Some(j) = self.along_z.as_mut().filter(|j| !j.is_done()) {
            j.step(deadline);
        }
        if let Some(j) = self.map.as_mut().filter(|j| !j.is_done()) {
            j.step(deadline);
            self.map_revision += 1;
        }
        self.along_z.as_ref().is_some_and(|j| !j.is_done())
            || self.map.as_ref().is_some_and(|j| !j.is_done())
    }

    /// Run to completion (tests, exports).
    pub fn finish(&mut self) {
        while self.advance(Duration::from_secs(1)) {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::model::Shown;

    #[test]
    fn jobs_restart_only_when_their_inputs_change() {
        let mut s = Settings::default();
        let mut j = PlotJobs::default();
        j.sync(&s);
        j.finish();
        let rev = j.map_revision;
        // Moving z keeps the z sweep, restarts the map.
        s.pose_mut()[2] = 0.45;
        j.sync(&s);
        assert!(j.along_z.as_ref().unwrap().is_done());
        assert!(j.map.as_ref().unwrap().cells.is_empty());
        assert!(j.map_revision > rev);
        // Moving x restarts the sweep, keeps nothing else.
        j.finish();
        s.pose_mut()[0] = 0.01;
        j.sync(&s);
        assert!(j.along_z.as_ref().unwrap().cells.is_empty());
        assert!(j.map.as_ref().unwrap().is_done());
        // Display toggles change nothing.
        j.finish();
        s.display.ellipsoid = true;
        j.sync(&s);
        assert!(j.along_z.as_ref().unwrap().is_done());
    }

    /// The plot's samples against the core's own per-pose path, the one
    /// `gmi` takes (`Measure` and `Mechanism::volume`, the bodies checked
    /// by the mechanism's scene): the same m to 1e-12 where both measure,
    /// and the same exclusions, for both built-ins.
    #[test]
    fn along_z_agrees_with_the_cores_measure() {
        use crate::indices::PolytopeKind;
        use crate::mechanism::Measure;
        for robot in Shown::builtins() {
            let s = Settings {
                robot,
                ..Settings::default()
            };
            let mut j = PlotJobs::default();
            j.sync(&s);
            j.finish();
            let job = j.along_z.unwrap();
            assert_eq!(job.cells.len(), Z_SAMPLES);
            let m = s.mechanism().unwrap();
            let limits = s.limits();
            let measure = Measure::new(&*m, &limits, PolytopeKind::Sum, None).unwrap();
            let (mut measured, mut out) = (0, 0);
            let mut data = manipulab_core::mechanism::Data::new();
            for (p, c) in job.poses().iter().zip(&job.cells) {
                let interferes = m
                    .bodies(p, &s.bodies.resolve(m.body_sizes()))
                    .interference(s.bodies.margin())
                    .is_some();
                match (m.volume(&mut data, p, &measure), c) {
                    (Ok(v), Ok(i)) => {
                        assert!(!interferes, "{robot:?} at {p:?}: interference plotted");
                        let got = i.summary.volume;
                        assert!(
                            (v - got).abs() <= 1e-12 * v.abs().max(1e-300),
                            "{robot:?} at {p:?}: {v} against {got}"
                        );
                        measured += 1;
                    }
                    (Err(_), Err(Excluded::Unreachable)) => out += 1,
                    (Ok(_), Err(Excluded::Interference)) => {
                        assert!(
                            interferes,
                            "{robot:?} at {p:?}: excluded without interference"
                        );
                    }
                    (v, c) => panic!("{robot:?} at {p:?}: the core says {v:?}, the plot {c:?}"),
                }
            }
            assert!(measured > 0, "{robot:?}: nothing measured");
            // The 3-RPC's slider range reaches past its legs.
            if robot == Shown::builtin_named("rpc3").unwrap() {
                assert!(out > 0, "the 3-RPC: nothing out of reach");
            }
        }
    }

    #[test]
    fn a_zero_budget_still_makes_progress() {
        let mut j = PlotJobs::default();
        let mut s = Settings::default();
        s.show_builtin("pu3rpr");
        j.sync(&s);
        assert!(j.advance(Duration::ZERO));
        assert!(!j.map.as_ref().unwrap().cells.is_empty());
    }
}
