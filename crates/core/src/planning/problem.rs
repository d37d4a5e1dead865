//! The planning problem (paper sec. 6, 8.3): formulation P ([`NullSpace`])
//! and formulation R's one-gain variant ([`Gain`]) — the scenario they share
//! ([`super::Scenario`]) and the [`Meshgrid`](super::Meshgrid) have their
//! own files — and [`Problem`], the decision space every solver searches,
//! with its [`Fitness`].

use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

use super::PlanError;
use super::meshgrid::Grid;
use super::scenario::{COORDS, Scenario, Trajectory};
use crate::polytope::P3;

/// `k_d` of allele `level` on `levels` equal steps over `range`.
fn kd_of_level(range: [f64; 2], levels: usize, level: u16) -> f64 {
    let [lo, hi] = range;
    if levels < 2 {
        return lo;
    }
    lo + (hi - lo) * f64::from(level) / (levels - 1) as f64
}

/// Largest |k_d|: the default range is [0, 1], and a gain of 1e3 already
/// drives every trajectory out of the joint limits in one stage.
pub const MAX_GAIN: f64 = 1e3;

/// `2 ≤ levels ≤ 65535` (alleles are `u16`) and a finite, ordered range
/// within ±[`MAX_GAIN`].
fn check_kd_levels(levels: usize, range: [f64; 2]) -> Result<(), PlanError> {
    if levels < 2 {
        return Err(PlanError::Input(format!(
            "levels must be at least 2, got {levels}"
        )));
    }
    if levels > usize::from(u16::MAX) {
        return Err(PlanError::Input(format!(
            "levels must be at most {}, got {levels}",
            u16::MAX
        )));
    }
    let [lo, hi] = range;
    if !lo.is_finite() || !hi.is_finite() || lo > hi {
        return Err(PlanError::Input(format!(
            "k_d range [{lo}, {hi}] is empty or not finite"
        )));
    }
    if lo.abs() > MAX_GAIN || hi.abs() > MAX_GAIN {
        return Err(PlanError::Input(format!(
            "k_d range [{lo:e}, {hi:e}] must lie within ±{MAX_GAIN:e}"
        )));
    }
    Ok(())
}

/// The vector ξ of the null-space term in formulation P.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Xi {
    /// `ξ = (1, 1, 1, 1)`: the literal reading of eq. 8.13. The default.
    #[default]
    Ones,
    /// `ξ = ∇_l m = J_fᵀ ∇_x m` (gradient projection).
    Gradient,
}

impl std::str::FromStr for Xi {
    type Err = String;
    /// `ones` or `gradient` (the command line's `--xi`).
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "ones" => Ok(Self::Ones),
            "gradient" => Ok(Self::Gradient),
            _ => Err(format!("unknown xi '{s}' (expected ones or gradient)")),
        }
    }
}

impl std::fmt::Display for Xi {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Ones => "ones",
            Self::Gradient => "gradient",
        })
    }
}

/// Formulation P, as printed (eq. 6.2, 8.13): all three pose coordinates
/// prescribed, `l̇ = J_f⁺ ẏ_d + k_d (I − J_f⁺ J_f) ξ`, the joint state
/// integrated, `J` and `m` evaluated at the forward-kinematics pose.
///
/// `J_f⁺ = (J⁺)⁺ = J` for the full-rank 4×3 inverse Jacobian, so the
/// null-space projector is `I − J J⁺`, the projector onto `null(J_f)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct NullSpace {
    /// The common problem.
    pub scenario: Scenario,
    /// ξ.
    pub xi: Xi,
    /// One constant `k_d` (the paper's search) or one per stage.
    pub per_stage: bool,
    /// Range of `k_d` (the paper: [0, 1]).
    pub kd_range: [f64; 2],
    /// Levels of `k_d` over the range (the GA's alleles).
    pub levels: usize,
}

impl NullSpace {
    /// `k_d` of allele `level`.
    pub fn kd(&self, level: u16) -> f64 {
        kd_of_level(self.kd_range, self.levels, level)
    }

    /// Check the problem.
    pub fn validate(&self) -> Result<(), PlanError> {
        self.scenario.validate()?;
        check_kd_levels(self.levels, self.kd_range)?;
        Ok(())
    }

    /// Simulate with one `k_d` per stage (a constant repeats). `None` when
    /// the trajectory leaves the joint or speed limits.
    pub fn simulate(&self, kd: &[f64]) -> Option<Trajectory> {
        let sc = &self.scenario;
        let r = &sc.robot;
        let dt = sc.dt();
        let x0 = sc.desired(0.0);
        let mut l = r.inverse_kinematics(x0).ok()?;
        let mut x = x0;
        let mut tr = Trajectory::default();
        let mut err: P3 = [0.0; 3];
        for k in 0..=sc.stages {
            let m = sc.manipulability(x)?;
            let yd = sc.desired(sc.time(k));
            for c in 0..3 {
                err[c] = err[c].max((x[c] - yd[c]).abs());
            }
            tr.t.push(sc.time(k));
            tr.poses.push(x);
            tr.joints.push(l);
            tr.manipulability.push(m);
            if k == 0 {
                tr.cumulative_cost.push(0.0);
            }
            if k == sc.stages {
                break;
            }
            let ydot = {
                let a = sc.desired(sc.time(k));
                let b = sc.desired(sc.time(k + 1));
                SVector::<f64, 3>::from_fn(|c, _| (b[c] - a[c]) / dt)
            };
            let j = r.inverse_jacobian(x);
            let jf = r.forward_jacobian(x).ok()?;
            let proj = SMatrix::<f64, 4, 4>::identity() - j * jf;
            let xi = match self.xi {
                Xi::Ones => SVector::<f64, 4>::repeat(1.0),
                Xi::Gradient => jf.transpose() * self.gradient(x)?,
            };
            let kd_k = kd.get(k).or(kd.last()).copied().unwrap_or(0.0);
            let rate_v = j * ydot + proj * xi * kd_k;
            let rate = [rate_v[0], rate_v[1], rate_v[2], rate_v[3]];
            let parts = sc.stage_cost(&rate, m)?;
            tr.push_stage(rate, parts);
            for (q, v) in l.iter_mut().zip(rate) {
                *q += v * dt;
            }
            r.check_joints(&l).ok()?;
            x = r.forward_kinematics(&l, [x[1], x[2]]).ok()?;
        }
        tr.tracking_error = err;
        Some(tr)
    }

    /// `∇_x m` by central differences (step 1e-6 in m and rad).
    fn gradient(&self, x: P3) -> Option<SVector<f64, 3>> {
        let h = 1e-6;
        let mut g = SVector::<f64, 3>::zeros();
        for c in 0..3 {
            let (mut xp, mut xm) = (x, x);
            xp[c] += h;
            xm[c] -= h;
            g[c] =
                (self.scenario.manipulability(xp)? - self.scenario.manipulability(xm)?) / (2.0 * h);
        }
        Some(g)
    }
}

/// The one-gain variant of formulation R: `ṙ = k_d ∂m/∂r` from `r(0)` at
/// the desired value (gradient projection in pose space), so that
/// "search the best `k_d`" has a consistent meaning. Euler steps; joint
/// rates consistent as in [`Meshgrid`](super::Meshgrid).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Gain {
    /// The common problem.
    pub scenario: Scenario,
    /// Free coordinates (0 = z, 1 = α, 2 = β).
    pub free: Vec<usize>,
    /// Range of `k_d`.
    pub kd_range: [f64; 2],
    /// Levels of `k_d`.
    pub levels: usize,
}

impl Gain {
    /// `k_d` of allele `level`.
    pub fn kd(&self, level: u16) -> f64 {
        kd_of_level(self.kd_range, self.levels, level)
    }

    /// Check the problem.
    pub fn validate(&self) -> Result<(), PlanError> {
        self.scenario.validate()?;
        check_kd_levels(self.levels, self.kd_range)?;
        if self.free.is_empty() || self.free.iter().any(|&c| c > 2) {
            return Err(PlanError::Input(
                "the gain variant needs free coordinates among z, α, β".into(),
            ));
        }
        Ok(())
    }

    /// Simulate with gain `kd`.
    pub fn simulate(&self, kd: f64) -> Option<Trajectory> {
        let sc = &self.scenario;
        let dt = sc.dt();
        let mut x = sc.desired(0.0);
        let mut l = sc.robot.inverse_kinematics(x).ok()?;
        let mut tr = Trajectory::default();
        tr.cumulative_cost.push(0.0);
        for k in 0..=sc.stages {
            let m = sc.manipulability(x)?;
            tr.t.push(sc.time(k));
            tr.poses.push(x);
            tr.joints.push(l);
            tr.manipulability.push(m);
            if k == sc.stages {
                break;
            }
            let mut next = sc.desired(sc.time(k + 1));
            for &c in &self.free {
                let h = 1e-6;
                let (mut xp, mut xm) = (x, x);
                xp[c] += h;
                xm[c] -= h;
                let g = (sc.manipulability(xp)? - sc.manipulability(xm)?) / (2.0 * h);
                next[c] = x[c] + kd * g * dt;
            }
            let l2 = sc.robot.inverse_kinematics(next).ok()?;
            let rate = std::array::from_fn(|i| (l2[i] - l[i]) / dt);
            tr.push_stage(rate, sc.stage_cost(&rate, m)?);
            x = next;
            l = l2;
        }
        Some(tr)
    }
}

/// The fitness of a genome, ordered lexicographically: fewer infeasible
/// stages first, then lower cost. Every feasible genome beats every
/// infeasible one whatever the size of `V`; on the meshgrid infeasible ones
/// are ranked by how many stages break a limit (formulation P and the gain
/// variant count a failed simulation as wholly infeasible).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Fitness {
    /// Stages that break a joint or speed limit (0: feasible).
    pub infeasible: u32,
    /// `V` summed over the feasible stages (`∫ ½|l̇|² dt` in m²/s plus
    /// `∫ n/m dt`).
    pub cost: f64,
}

impl Fitness {
    /// A feasible genome of cost `V`.
    pub fn feasible(cost: f64) -> Self {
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

    /// Strictly better than `other` ([`cmp_key`](Self::cmp_key) less).
    pub fn better(&self, other: &Self) -> bool {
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

/// The decision space of a planning problem, what every solver searches:
/// a genome of [`genes`](Self::genes) alleles in `0..`[`alleles`](Self::alleles),
/// with its [`Fitness`] ([`evaluate`](Self::evaluate)) and its
/// [`Trajectory`].
#[derive(Clone, Debug)]
pub enum Problem {
    /// Formulation P: `k_d` levels (one, or one per stage).
    NullSpace(NullSpace),
    /// Formulation R on its meshgrid: a level per stage and free
    /// coordinate.
    Meshgrid(Grid),
    /// Formulation R, one-gain variant: one `k_d` level.
    Gain(Gain),
}

impl Problem {
    /// Where a meshgrid path lies on the edge of a free coordinate's range
    /// (level 0 or the last level), in words, one line per coordinate: the
    /// optimum may lie beyond the range, so a wider one may be better.
    /// Empty for other problems and for paths inside their ranges.
    pub fn edge_remarks(&self, genome: &[u16]) -> Vec<String> {
        let Self::Meshgrid(g) = self else {
            return Vec::new();
        };
        let m = &g.meshgrid;
        let nf = m.free.len();
        let top = m.levels.saturating_sub(1);
        (0..nf)
            .filter_map(|f| {
                let at_edge = genome
                    .iter()
                    .skip(f)
                    .step_by(nf.max(1))
                    .filter(|&&x| x == 0 || usize::from(x) == top)
                    .count();
                let (c, [lo, hi]) = m.free[f];
                (at_edge > 0).then(|| {
                    format!(
                        "the path lies on the edge of the {} range [{lo}, {hi}] at {at_edge} node(s): a wider range may give a lower V",
                        COORDS[c]
                    )
                })
            })
            .collect()
    }

    /// The common part: robot, limits, stages, `n`, index.
    pub fn scenario(&self) -> &Scenario {
        match self {
            Self::NullSpace(p) => &p.scenario,
            Self::Meshgrid(g) => &g.meshgrid.scenario,
            Self::Gain(g) => &g.scenario,
        }
    }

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
            Self::Meshgrid(g) => g.genes(),
            Self::Gain(_) => 1,
        }
    }

    /// Alleles per gene.
    pub fn alleles(&self) -> usize {
        match self {
            Self::NullSpace(p) => p.levels,
            Self::Meshgrid(g) => g.meshgrid.levels,
            Self::Gain(g) => g.levels,
        }
    }

    /// `k_d` values of a genome (formulation P and the gain variant; empty
    /// on the meshgrid).
    pub fn kd(&self, genome: &[u16]) -> Vec<f64> {
        match self {
            Self::NullSpace(p) => genome.iter().map(|&a| p.kd(a)).collect(),
            Self::Gain(g) => genome.iter().map(|&a| g.kd(a)).collect(),
            Self::Meshgrid(_) => Vec::new(),
        }
    }

    /// The fitness of a genome: `V ≈ Σ_k (½|l̇_k|² + n/m(x_k)) Δt` (sec.
    /// 6.3, 8.3) and the number of infeasible stages. Deterministic: the
    /// same genome always gives the same bits.
    pub fn evaluate(&self, genome: &[u16]) -> Fitness {
        let whole = |stages: usize| Fitness {
            infeasible: u32::try_from(stages).unwrap_or(u32::MAX).max(1),
            cost: 0.0,
        };
        match self {
            Self::Meshgrid(g) => {
                let st = g.states(genome);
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
            Self::Meshgrid(g) => g.trajectory(&g.states(genome)),
            Self::NullSpace(p) => p.simulate(&self.kd(genome)),
            Self::Gain(g) => g.simulate(*self.kd(genome).first()?),
        }
    }
}
