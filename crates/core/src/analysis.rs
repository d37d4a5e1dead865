//! Workspace analysis: the one integration over a workspace grid
//! ([`integrate`]) behind the global manipulability index (eq. 4.6, [`gmi`])
//! and the design atlas's cells ([`crate::atlas`]). The samples run on every
//! core where [`crate::parallel`] spreads work.

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::error::InputError;
use crate::mechanism::KinematicsError;
use crate::mechanism::{Data, Measure, Mechanism, Workspace};

/// Errors of the workspace analyses.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum AnalysisError {
    /// Bad grid or workspace.
    #[error(transparent)]
    Input(#[from] InputError),
    /// No sample of the grid could be evaluated.
    #[error(
        "no pose of the {samples}-sample grid is reachable, free of interference and non-singular"
    )]
    NothingReachable {
        /// Grid size.
        samples: usize,
    },
}

/// The global manipulability index over a workspace grid.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Gmi {
    /// Mean of `m` over the evaluated samples (eq. 4.6 by the midpoint
    /// rule), task-unit^d.
    pub gmi: f64,
    /// Samples evaluated (reachable and non-singular).
    pub samples: usize,
    /// Samples outside the joint limits, not in the mean.
    pub excluded: usize,
    /// Samples where two bodies interfere ([`crate::interference`]), not
    /// in the mean: reachable by the joint limits, impossible in metal.
    pub excluded_interference: usize,
    /// Samples at a singular pose, not in the mean.
    pub singular: usize,
    /// Grid counts, one per task coordinate.
    pub grid: Vec<usize>,
    /// The workspace box.
    pub workspace: Workspace,
}

/// Cell midpoints of `[lo, hi]` split into `n` equal cells.
pub fn midpoints(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let h = (hi - lo) / n as f64;
    (0..n).map(|i| lo + (i as f64 + 0.5) * h).collect()
}

/// Most poses a workspace grid may sample (about 30 s of the mixed
/// 3-RPC's indices on two cores).
pub const MAX_GRID_SAMPLES: usize = 10_000_000;

fn check_grid(grid: &[usize]) -> Result<(), InputError> {
    if grid.contains(&0) {
        return Err(InputError::EmptyGrid(grid.to_vec()));
    }
    let samples = grid.iter().try_fold(1usize, |acc, &n| acc.checked_mul(n));
    match samples {
        Some(n) if n <= MAX_GRID_SAMPLES => Ok(()),
        _ => {
            #[allow(clippy::cast_precision_loss)]
            let (size, limit) = (
                grid.iter().map(|&n| n as f64).product(),
                MAX_GRID_SAMPLES as f64,
            );
            Err(InputError::TooLarge {
                what: "the grid",
                size,
                unit: "samples",
                limit,
            })
        }
    }
}

/// Samples in a piece of work: small enough that one z-layer of a thin
/// grid (3000 × 3000 × 1) still spreads over every core.
const CHUNK: usize = 4096;
/// Samples evaluated between two progress reports (about).
const ROUND: usize = 131_072;

/// The sum of `m` over some samples, in grid order, their counts, and the
/// smallest second value (ζ).
#[derive(Clone, Copy)]
struct Tally {
    sum: f64,
    ok: usize,
    out: usize,
    singular: usize,
    interfering: usize,
    worst: f64,
}

impl Default for Tally {
    fn default() -> Self {
        Self {
            sum: 0.0,
            ok: 0,
            out: 0,
            singular: 0,
            interfering: 0,
            worst: f64::INFINITY,
        }
    }
}

impl Tally {
    fn add(&mut self, r: &Result<(f64, f64), KinematicsError>) {
        match r {
            Ok((m, z)) => {
                self.sum += *m;
                self.ok += 1;
                self.worst = self.worst.min(*z);
            }
            Err(KinematicsError::Singular { .. } | KinematicsError::IllConditioned { .. }) => {
                self.singular += 1;
            }
            Err(KinematicsError::Interference { .. }) => self.interfering += 1,
            Err(_) => self.out += 1,
        }
    }
}

/// What a piece of work gives: the tallies of whole layers, or the values
/// of a part of one layer (added to that layer's sum in order later).
enum Piece {
    Layers(Vec<Tally>),
    Part(Vec<f64>, Tally),
}

/// The sum of the values over a workspace grid, with the counts of the
/// samples that have none.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Integral {
    /// The sum of `m` over the evaluated samples, in grid order.
    pub sum: f64,
    /// Samples evaluated.
    pub samples: usize,
    /// Samples out of reach (or with no bounded polytope).
    pub excluded: usize,
    /// Samples where two bodies interfere.
    pub excluded_interference: usize,
    /// Samples at a singular pose.
    pub singular: usize,
    /// The smallest second value (ζ) over the evaluated samples; +∞ when
    /// none.
    pub worst: f64,
}

/// The mean of `eval` over the cell midpoints of `workspace` on `grid`
/// (eq. 4.6, midpoint rule); [`integrate`] with `m` alone, on every core.
///
/// # Errors
/// A bad grid, or no sample evaluated.
pub fn gmi_with(
    workspace: Workspace,
    grid: &[usize],
    eval: impl Fn(&[f64]) -> Result<f64, KinematicsError> + Sync + Send,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Gmi, AnalysisError> {
    gmi_in(workspace, grid, |_, p| eval(p), progress)
}

/// [`gmi_with`] of an `eval` that writes in a mechanism's workspace (one
/// per piece of the grid).
fn gmi_in(
    workspace: Workspace,
    grid: &[usize],
    eval: impl Fn(&mut Data, &[f64]) -> Result<f64, KinematicsError> + Sync + Send,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Gmi, AnalysisError> {
    let i = integrate(
        workspace,
        grid,
        true,
        |d, p| eval(d, p).map(|m| (m, f64::INFINITY)),
        progress,
    )?;
    if i.samples == 0 {
        return Err(AnalysisError::NothingReachable {
            samples: grid.iter().product(),
        });
    }
    Ok(Gmi {
        gmi: i.sum / i.samples as f64,
        samples: i.samples,
        excluded: i.excluded,
        excluded_interference: i.excluded_interference,
        singular: i.singular,
        grid: grid.to_vec(),
        workspace,
    })
}

/// The global manipulability index of `mechanism` over `workspace`
/// (eq. 4.6): the mean of `measure`'s `m` at the grid's cell midpoints.
///
/// # Errors
/// A bad grid, or nothing reachable.
pub fn gmi(
    mechanism: &dyn Mechanism,
    measure: &Measure<'_>,
    workspace: Workspace,
    grid: &[usize],
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Gmi, AnalysisError> {
    check_grid(grid)?;
    mechanism
        .cost(measure.polytope)
        .check("the GMI", 1, grid.iter().product())?;
    gmi_in(
        workspace,
        grid,
        |d, p| mechanism.volume(d, p, measure),
        progress,
    )
}

/// `eval` over the cell midpoints of `workspace` on `grid`: the sum of its
/// first values (`m`) and the smallest of its second (ζ). `eval` returns
/// them at a pose or why it cannot, writing in the workspace it is given
/// (one [`Data`] per thread that takes part; on the calling thread,
/// [`integrate_in`]'s); out-of-reach poses count as
/// `excluded`, interfering ones as `excluded_interference`, singular ones
/// as `singular`. `progress(done, total)` counts samples; it is called
/// after every round of about 131 072 samples, and at the end. `spread`:
/// on every core ([`crate::parallel`]), else on the calling thread (an
/// atlas spreads its cells instead).
///
/// # Algorithm
/// Each z-layer's sum adds its values in grid order (x fastest), and the
/// layers' sums are added in z order, so the result does not depend on the
/// number of cores. The work is cut into pieces run on every core a round
/// of about 131 072 samples at a time: whole layers where a layer holds at
/// most 4096 samples (each summed where it is evaluated), parts of 4096
/// samples where it holds more (their values summed in order afterwards),
/// so that a grid of one layer spreads over the cores as well as a cube
/// does.
///
/// # Errors
/// A bad grid.
pub fn integrate(
    workspace: Workspace,
    grid: &[usize],
    spread: bool,
    eval: impl Fn(&mut Data, &[f64]) -> Result<(f64, f64), KinematicsError> + Sync + Send,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Integral, AnalysisError> {
    integrate_on(workspace, grid, spread, None, eval, progress)
}

/// [`integrate`] on the calling thread, in the caller's workspace (an
/// atlas cell: one workspace for all the cells a thread evaluates).
///
/// # Errors
/// A bad grid.
pub fn integrate_in(
    workspace: Workspace,
    grid: &[usize],
    data: &mut Data,
    eval: impl Fn(&mut Data, &[f64]) -> Result<(f64, f64), KinematicsError> + Sync + Send,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Integral, AnalysisError> {
    integrate_on(workspace, grid, false, Some(data), eval, progress)
}

fn integrate_on(
    workspace: Workspace,
    grid: &[usize],
    spread: bool,
    mut given: Option<&mut Data>,
    eval: impl Fn(&mut Data, &[f64]) -> Result<(f64, f64), KinematicsError> + Sync + Send,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Integral, AnalysisError> {
    let n = workspace.dim();
    if grid.len() != n {
        return Err(InputError::WrongLength {
            what: "grid counts",
            expected: n,
            got: grid.len(),
        }
        .into());
    }
    check_grid(grid)?;
    // One axis of midpoints per coordinate; a layer is a plane of the
    // first two (x fastest), the layers run over the others (the third
    // fastest): in 3-D the z-layers.
    let axes: Vec<Vec<f64>> = (0..n)
        .map(|k| midpoints(workspace.min[k], workspace.max[k], grid[k]))
        .collect();
    let xs = &axes[0];
    let ny = if n > 1 { grid[1] } else { 1 };
    let per_layer = xs.len() * ny;
    let layer_count: usize = grid.iter().skip(2).product();
    let total = per_layer * layer_count;
    // Samples `start..end` of layer `iz` (flat over (y, x), x fastest).
    let run = |data: &mut Data,
               iz: usize,
               start: usize,
               end: usize,
               each: &mut dyn FnMut(Result<(f64, f64), KinematicsError>)| {
        let mut p = [0.0; crate::pose::MAX_TASK];
        let mut rest = iz;
        for k in 2..n {
            p[k] = axes[k][rest % grid[k]];
            rest /= grid[k];
        }
        let (mut iy, mut ix) = (start / xs.len(), start % xs.len());
        for _ in start..end {
            p[0] = xs[ix];
            if n > 1 {
                p[1] = axes[1][iy];
            }
            each(eval(data, &p[..n]));
            ix += 1;
            if ix == xs.len() {
                (ix, iy) = (0, iy + 1);
            }
        }
    };
    let whole = per_layer <= CHUNK;
    // A piece: `layers_per` whole layers (one, unless layers are tiny:
    // a 1 × 1 × 10⁷ grid), or part `k` of a layer.
    let layers_per = (256 / per_layer.max(1)).max(1);
    let parts_per = per_layer.div_ceil(CHUNK);
    let pieces = if whole {
        layer_count.div_ceil(layers_per)
    } else {
        layer_count * parts_per
    };
    let piece = |data: &mut Data, k: usize| {
        if whole {
            let layers = k * layers_per..((k + 1) * layers_per).min(layer_count);
            Piece::Layers(
                layers
                    .map(|iz| {
                        let mut t = Tally::default();
                        run(data, iz, 0, per_layer, &mut |r| t.add(&r));
                        t
                    })
                    .collect(),
            )
        } else {
            let (iz, part) = (k / parts_per, k % parts_per);
            let (start, end) = (part * CHUNK, ((part + 1) * CHUNK).min(per_layer));
            let mut values = Vec::with_capacity(end - start);
            let mut t = Tally::default();
            run(data, iz, start, end, &mut |r| match r {
                Ok((m, z)) => {
                    values.push(m);
                    t.ok += 1;
                    t.worst = t.worst.min(z);
                }
                Err(e) => t.add(&Err(e)),
            });
            Piece::Part(values, t)
        }
    };
    // The layer being summed, and the sum of the layers before it, added
    // in z order as each ends.
    let (mut layer, mut sum) = (Tally::default(), 0.0);
    let (mut samples, mut excluded, mut singular, mut excluded_interference) = (0, 0, 0, 0);
    let mut worst = f64::INFINITY;
    let mut done = 0;
    let mut close = |t: &Tally, sum: &mut f64| {
        *sum += t.sum;
        samples += t.ok;
        excluded += t.out;
        singular += t.singular;
        excluded_interference += t.interfering;
        worst = worst.min(t.worst);
    };
    let piece_samples = if whole { layers_per * per_layer } else { CHUNK };
    let per_round = (ROUND / piece_samples.max(1)).max(1);
    for round in (0..pieces).step_by(per_round) {
        let range = round..(round + per_round).min(pieces);
        let done_pieces = match given.as_deref_mut() {
            Some(data) => range.map(|k| piece(data, k)).collect(),
            None => crate::parallel::map_init(range, spread, Data::new, piece),
        };
        for p in done_pieces {
            match p {
                Piece::Layers(ts) => {
                    for t in &ts {
                        close(t, &mut sum);
                        done += per_layer;
                    }
                }
                Piece::Part(values, t) => {
                    for m in values {
                        layer.sum += m;
                    }
                    layer.ok += t.ok;
                    layer.out += t.out;
                    layer.singular += t.singular;
                    layer.interfering += t.interfering;
                    layer.worst = layer.worst.min(t.worst);
                    done += t.ok + t.out + t.singular + t.interfering;
                    if done % per_layer == 0 {
                        close(&layer, &mut sum);
                        layer = Tally::default();
                    }
                }
            }
        }
        progress(done, total);
    }
    Ok(Integral {
        sum,
        samples,
        excluded,
        excluded_interference,
        singular,
        worst,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::indices::PolytopeKind;
    use crate::robots::rpc3::{Actuation, Rpc3Mechanism};
    use approx::assert_relative_eq;

    /// The paper's 3-RPC GMI (joint limits only) of `actuation` over `ws`.
    fn paper_gmi(a: Actuation, ws: Workspace, grid: [usize; 3]) -> Result<Gmi, AnalysisError> {
        let m = Rpc3Mechanism {
            actuation: a,
            ..Default::default()
        };
        let limits = a.default_limits();
        let measure = Measure::new(&m, &limits, PolytopeKind::Sum, None)?;
        gmi(&m, &measure, ws, &grid, &|_, _| {})
    }

    /// Issue #22, item 7: a grid of one z layer reports its progress as
    /// it goes (it was one step at the end, on one core), and every shape
    /// of grid gives, to the last bit, the sum of a plain loop in grid
    /// order (x fastest, each layer's sum added in z order).
    #[test]
    fn every_grid_shape_is_summed_in_grid_order_and_reports_progress() {
        let Ok(ws) = Workspace::new(&[-1.0, -2.0, 0.5], &[1.0, 3.0, 2.0]) else {
            panic!("a good box");
        };
        // A function with no pattern the order could hide, and exclusions.
        let eval = |p: &[f64]| -> Result<f64, KinematicsError> {
            let v = (p[0] * 12.9898 + p[1] * 78.233 + p[2] * 37.719).sin() * 43_758.545;
            let f = v - v.floor();
            if f < 0.1 {
                Err(KinematicsError::Singular {
                    group: crate::name::Name::new("test"),
                    det: 0.0,
                })
            } else {
                Ok(f * 1e3 + 1e-7 * p[0])
            }
        };
        for grid in [
            [600, 600, 1],
            [1, 1, 20_000],
            [41, 41, 41],
            [5000, 1, 3],
            [7, 3000, 2],
            [1, 1, 1],
        ] {
            let calls = std::sync::Mutex::new(Vec::new());
            let g = gmi_with(ws, &grid, eval, &|done, total| {
                if let Ok(mut c) = calls.lock() {
                    c.push((done, total));
                }
            })
            .unwrap_or_else(|e| panic!("{grid:?}: {e}"));
            let (xs, ys, zs) = (
                midpoints(ws.min[0], ws.max[0], grid[0]),
                midpoints(ws.min[1], ws.max[1], grid[1]),
                midpoints(ws.min[2], ws.max[2], grid[2]),
            );
            let (mut sum, mut ok, mut singular) = (0.0, 0, 0);
            for &z in &zs {
                let mut layer = 0.0;
                for &y in &ys {
                    for &x in &xs {
                        match eval(&[x, y, z]) {
                            Ok(m) => {
                                layer += m;
                                ok += 1;
                            }
                            Err(_) => singular += 1,
                        }
                    }
                }
                sum += layer;
            }
            assert_eq!(g.gmi.to_bits(), (sum / ok as f64).to_bits(), "{grid:?}");
            assert_eq!((g.samples, g.singular), (ok, singular), "{grid:?}");
            let calls = calls.into_inner().unwrap_or_default();
            let total: usize = grid.iter().product();
            assert_eq!(calls.last(), Some(&(total, total)), "{grid:?}");
            assert!(
                calls.windows(2).all(|w| w[0].0 < w[1].0),
                "{grid:?}: {calls:?}"
            );
            if total >= 300_000 {
                assert!(calls.len() >= 2, "{grid:?}: progress only {calls:?}");
            }
        }
    }

    #[test]
    fn midpoint_rule() {
        assert_eq!(midpoints(0.0, 1.0, 2), vec![0.25, 0.75]);
        // The mean of a linear function is exact under the midpoint rule.
        let g = gmi_with(
            Workspace::new(&[0.0; 3], &[1.0, 2.0, 3.0]).unwrap(),
            &[3, 4, 5],
            |p| Ok(p[0] + p[1] + p[2]),
            &|_, _| {},
        )
        .unwrap();
        assert_relative_eq!(g.gmi, 0.5 + 1.0 + 1.5, epsilon = 1e-12);
        assert_eq!((g.samples, g.excluded), (60, 0));
    }

    #[test]
    fn exclusions_are_counted() {
        // A box reaching above the legs' 0.8 m limit.
        let ws = Workspace::new(&[-0.05, -0.05, 0.5], &[0.05, 0.05, 1.0]).unwrap();
        let a = Actuation::Prismatic;
        let g = paper_gmi(a, ws, [4, 4, 10]).unwrap();
        assert!(g.excluded > 0 && g.samples > 0);
        assert_eq!(g.samples + g.excluded + g.singular, 160);
        let far = Workspace::new(&[0.0, 0.0, 2.0], &[0.1, 0.1, 3.0]).unwrap();
        assert!(matches!(
            paper_gmi(a, far, [2, 2, 2]),
            Err(AnalysisError::NothingReachable { samples: 8 })
        ));
        assert!(paper_gmi(a, ws, [0, 2, 2]).is_err());
    }
}
