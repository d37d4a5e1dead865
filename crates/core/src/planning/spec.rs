//! A whole planning setup as one serialisable value: what the CLI's `plan`
//! flags, the app's planning panel and the worker protocol all describe.

use serde::{Deserialize, Serialize};

use super::PlanError;
use super::ga::GaParams;
use super::meshgrid::Meshgrid;
use super::problem::{Gain, NullSpace, Problem, Xi};
use super::scenario::Scenario;
use super::solver::Method;
use crate::interference::BodySizes;
use crate::limits::Limit;
use crate::robots::pu3rpr::{Pu3rpr, TaskPart};

/// Which redundancy the planner searches (docs/PLANNING.md). The vocabulary:
/// formulation P is the [`NullSpace`] problem; formulation R is either the
/// [`Meshgrid`] ([`Variant::Meshgrid`], searched as a [`Grid`](super::Grid))
/// or one [`Gain`] ([`Variant::Gain`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Formulation {
    /// As printed: all pose coordinates prescribed, the null-space term
    /// `k_d (I − J_f⁺J_f) ξ` in joint space (eq. 6.2, 8.13).
    P,
    /// Redundancy in the pose: free coordinates on a meshgrid (Fig. 6a).
    #[default]
    R,
}

impl std::str::FromStr for Formulation {
    type Err = String;
    /// `P` or `R` (either case), as the command line's `--formulation`.
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "P" | "p" => Ok(Self::P),
            "R" | "r" => Ok(Self::R),
            _ => Err(format!(
                "unknown formulation '{s}' (expected P, the printed null-space form, or R, redundancy in the pose)"
            )),
        }
    }
}

impl std::fmt::Display for Formulation {
    /// `P` or `R`; `{:#}` adds what it means.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match (self, f.alternate()) {
            (Self::P, false) => "P",
            (Self::R, false) => "R",
            (Self::P, true) => "P (null-space term, as printed)",
            (Self::R, true) => "R (redundancy in the pose)",
        })
    }
}

/// Formulation R's two forms.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Variant {
    /// Free coordinates on a meshgrid of levels ([`Meshgrid`]); DP and
    /// GA-DP apply. Saved as `"mesh"` (its name before); `"meshgrid"`
    /// reads too.
    #[default]
    #[serde(rename = "mesh", alias = "meshgrid")]
    Meshgrid,
    /// One gain, `ṙ = k_d ∂m/∂r` (gradient projection, [`Gain`]).
    Gain,
}

impl std::str::FromStr for Variant {
    type Err = String;
    /// `mesh` (or `meshgrid`) or `gain`, as the command line's `--variant`.
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "mesh" | "meshgrid" => Ok(Self::Meshgrid),
            "gain" => Ok(Self::Gain),
            _ => Err(format!("unknown variant '{s}' (expected mesh or gain)")),
        }
    }
}

impl std::fmt::Display for Variant {
    /// `mesh` or `gain`, the names [`FromStr`](std::str::FromStr) reads.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Meshgrid => "mesh",
            Self::Gain => "gain",
        })
    }
}

/// Which solvers run, in order.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Solvers {
    /// GA-DP only.
    #[default]
    Ga,
    /// Exact DP only (formulation R's meshgrid).
    Dp,
    /// DP, then GA-DP on the same problem, for comparison.
    Both,
    /// Every genome (tiny problems).
    Brute,
}

impl From<Method> for Solvers {
    /// The one method alone.
    fn from(m: Method) -> Self {
        match m {
            Method::Dp => Self::Dp,
            Method::Ga => Self::Ga,
            Method::Brute => Self::Brute,
        }
    }
}

impl std::str::FromStr for Solvers {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "ga" => Ok(Self::Ga),
            "dp" => Ok(Self::Dp),
            "both" => Ok(Self::Both),
            "brute" => Ok(Self::Brute),
            _ => Err(format!(
                "unknown solvers '{s}' (expected ga, dp, both or brute)"
            )),
        }
    }
}

impl std::fmt::Display for Solvers {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Ga => "ga",
            Self::Dp => "dp",
            Self::Both => "both",
            Self::Brute => "brute",
        })
    }
}

impl Solvers {
    /// The methods, in the order they run.
    pub fn methods(self) -> Vec<Method> {
        match self {
            Self::Ga => vec![Method::Ga],
            Self::Dp => vec![Method::Dp],
            Self::Both => vec![Method::Dp, Method::Ga],
            Self::Brute => vec![Method::Brute],
        }
    }
}

/// Most stages a setup may have.
pub const MAX_STAGES: usize = 1000;
/// Largest GA population.
pub const MAX_POPULATION: usize = 100_000;
/// Most GA generations.
pub const MAX_GENERATIONS: usize = 10_000_000;
/// Most transitions a DP may look at (stages × states²): 2·10⁹, 3.4–4.8 s
/// natively on two cores (docs/PLANNING.md, *Bounds*).
pub const MAX_WORK: f64 = 2e9;
/// Most stage evaluations a GA-DP may make (population × generations ×
/// stages): 4·10⁸. A GA-DP costs about 5× a DP transition per stage
/// evaluation (2·10⁹ took 234–293 s on two cores), so this bound keeps the
/// largest admitted run near a minute.
pub const MAX_GA_WORK: f64 = 4e8;

/// A planning setup: the problem (sec. 8.3) and the solvers with their
/// parameters. The robot and its limits come separately (the app takes them
/// from its PU-3RPR settings, the CLI uses the defaults).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PlanSpec {
    /// P or R.
    pub formulation: Formulation,
    /// R: meshgrid or one gain.
    pub variant: Variant,
    /// R: which pose coordinates (z, α, β) are free; the others follow the
    /// desired path. Formulation P prescribes all three.
    pub free: [bool; 3],
    /// R, meshgrid: the range of each free coordinate (m for z, rad for α
    /// and β).
    pub ranges: [[f64; 2]; 3],
    /// Weight `n ≥ 0` of the term `n/m`.
    pub n: f64,
    /// Stages `N`.
    pub stages: usize,
    /// Levels `S` per free coordinate (meshgrid) or of `k_d` (P, gain).
    pub levels: usize,
    /// P and gain: the range of `k_d`.
    pub kd_range: [f64; 2],
    /// P: one `k_d` per stage instead of one constant.
    pub per_stage: bool,
    /// P: the vector ξ.
    pub xi: Xi,
    /// R, meshgrid: the end state fixed at the start level.
    pub fixed_end: bool,
    /// Which index is `m`.
    pub part: TaskPart,
    /// Solvers to run.
    pub solvers: Solvers,
    /// GA parameters.
    pub ga: GaParams,
    /// The bodies checked for interference (an interfering node is
    /// infeasible).
    pub bodies: BodySizes,
}

impl Default for PlanSpec {
    /// The paper's sec. 8.3 setup with n = 0: β free on 41 levels over
    /// [−0.35, 0.35] rad, 20 stages, GA-DP.
    fn default() -> Self {
        Self {
            formulation: Formulation::R,
            variant: Variant::Meshgrid,
            free: [false, false, true],
            ranges: [[0.45, 0.65], [-0.35, 0.35], [-0.35, 0.35]],
            n: 0.0,
            stages: 20,
            levels: 41,
            kd_range: [0.0, 1.0],
            per_stage: false,
            xi: Xi::Ones,
            fixed_end: false,
            part: TaskPart::Volume,
            solvers: Solvers::Ga,
            ga: GaParams::default(),
            bodies: BodySizes::default(),
        }
    }
}

impl PlanSpec {
    /// The paper's second scenario (sec. 8.3): the same with `n = 1`.
    pub fn paper(n: f64) -> Self {
        Self {
            n,
            ..Self::default()
        }
    }

    /// Indices of the free coordinates (formulation R).
    pub fn free_coords(&self) -> Vec<usize> {
        (0..3).filter(|&c| self.free[c]).collect()
    }

    /// Whether the problem lives on a meshgrid (DP applies).
    pub fn is_meshgrid(&self) -> bool {
        self.formulation == Formulation::R && self.variant == Variant::Meshgrid
    }

    fn scenario(&self, robot: Pu3rpr, limits: Vec<Limit>) -> Scenario {
        Scenario {
            robot,
            limits,
            stages: self.stages,
            n: self.n,
            part: self.part,
            bodies: self.bodies.clone(),
        }
    }

    fn meshgrid(&self, scenario: Scenario) -> Meshgrid {
        Meshgrid {
            scenario,
            free: self
                .free_coords()
                .into_iter()
                .map(|c| (c, self.ranges[c]))
                .collect(),
            levels: self.levels,
            fixed_end: self.fixed_end,
        }
    }

    /// Check every setting without evaluating the meshgrid: cheap enough to
    /// run on every edit.
    ///
    /// # Errors
    /// The first bad setting, in words (zero stages, an empty range, DP on a
    /// problem without a meshgrid, bad GA parameters, …).
    pub fn validate(&self, robot: &Pu3rpr, limits: &[Limit]) -> Result<(), PlanError> {
        // Bounds that keep a setup from a file or a shared link within
        // memory (the meshgrid holds (N + 1)·S^k nodes).
        for (name, value, max) in [
            ("stages", self.stages, MAX_STAGES),
            ("population", self.ga.population, MAX_POPULATION),
            ("generations", self.ga.generations, MAX_GENERATIONS),
        ] {
            if value > max {
                return Err(PlanError::Input(format!(
                    "{name} must be at most {max}, got {value}"
                )));
            }
        }
        let scenario = self.scenario(robot.clone(), limits.to_vec());
        match (self.formulation, self.variant) {
            (Formulation::P, _) => self.null_space(scenario).validate()?,
            (Formulation::R, Variant::Meshgrid) => self.meshgrid(scenario).validate()?,
            (Formulation::R, Variant::Gain) => self.gain(scenario).validate()?,
        }
        let methods = self.solvers.methods();
        if !self.is_meshgrid() && methods.contains(&Method::Dp) {
            return Err(PlanError::NotApplicable(
                "DP needs formulation R's meshgrid; formulation P and the gain variant have a continuous state: choose GA-DP".into(),
            ));
        }
        if methods.contains(&Method::Ga) {
            self.ga.validate()?;
        }
        self.check_work(&methods)?;
        if methods.contains(&Method::Brute) {
            let genes = match self.formulation {
                Formulation::P if self.per_stage => self.stages,
                Formulation::R if self.variant == Variant::Meshgrid => {
                    (self.stages - usize::from(self.fixed_end)) * self.free_coords().len()
                }
                _ => 1,
            };
            // genes ≤ 2·MAX_STAGES: the cast is exact.
            #[allow(clippy::cast_possible_truncation, clippy::cast_possible_wrap)]
            let total = (self.levels as f64).powi(genes as i32);
            if total > 1e6 {
                return Err(PlanError::TooLarge(format!(
                    "brute force would try {}^{genes} ≈ {total:.1e} paths (at most 10^6)",
                    self.levels
                )));
            }
        }
        Ok(())
    }

    /// The work a run would do, estimated before it starts, against
    /// [`MAX_WORK`]: DP looks at `N·S^(2k)` transitions; against
    /// [`MAX_GA_WORK`]: GA-DP evaluates up to `population × generations`
    /// genomes of `N` stages each.
    fn check_work(&self, methods: &[Method]) -> Result<(), PlanError> {
        let stages = self.stages as f64;
        if methods.contains(&Method::Dp) {
            let k = self.free_coords().len() as i32;
            let transitions = stages * (self.levels as f64).powi(2 * k);
            if transitions > MAX_WORK {
                return Err(PlanError::TooLarge(format!(
                    "DP would look at {transitions:.1e} transitions (stages × states²), at most {MAX_WORK:.0e}: fewer stages or levels"
                )));
            }
        }
        if methods.contains(&Method::Ga) {
            let work = self.ga.population as f64 * self.ga.generations as f64 * stages;
            if work > MAX_GA_WORK {
                return Err(PlanError::TooLarge(format!(
                    "GA-DP would evaluate up to {work:.1e} stages (population × generations × stages), at most {MAX_GA_WORK:.0e}: a smaller population or fewer generations"
                )));
            }
        }
        Ok(())
    }

    fn null_space(&self, scenario: Scenario) -> NullSpace {
        NullSpace {
            scenario,
            xi: self.xi,
            per_stage: self.per_stage,
            kd_range: self.kd_range,
            levels: self.levels,
        }
    }

    fn gain(&self, scenario: Scenario) -> Gain {
        Gain {
            scenario,
            free: self.free_coords(),
            kd_range: self.kd_range,
            levels: self.levels,
        }
    }

    /// Build the problem; for the meshgrid this evaluates every node
    /// (`(N + 1)·S^k` inverse kinematics and indices).
    ///
    /// # Errors
    /// Bad settings ([`validate`](Self::validate)), or a start pose out of
    /// reach.
    pub fn problem(&self, robot: Pu3rpr, limits: Vec<Limit>) -> Result<Problem, PlanError> {
        self.validate(&robot, &limits)?;
        let scenario = self.scenario(robot, limits);
        Ok(match (self.formulation, self.variant) {
            (Formulation::P, _) => Problem::NullSpace(self.null_space(scenario)),
            (Formulation::R, Variant::Meshgrid) => {
                Problem::Meshgrid(self.meshgrid(scenario).grid()?)
            }
            (Formulation::R, Variant::Gain) => Problem::Gain(self.gain(scenario)),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn defaults() -> (Pu3rpr, Vec<Limit>) {
        let r = Pu3rpr::default();
        let l = r.default_limits();
        (r, l)
    }

    #[test]
    fn default_is_the_papers_beta_meshgrid() {
        let (r, l) = defaults();
        let Problem::Meshgrid(g) = PlanSpec::default().problem(r.clone(), l.clone()).unwrap()
        else {
            panic!("expected a meshgrid");
        };
        assert_eq!(g.meshgrid, Meshgrid::beta(Scenario::default()));
        assert_eq!(PlanSpec::paper(1.0).problem(r, l).unwrap().genes(), 20);
    }

    #[test]
    fn bad_settings_are_named() {
        let (r, l) = defaults();
        let check = |s: PlanSpec, want: &str| {
            let e = s.validate(&r, &l).unwrap_err().to_string();
            assert!(e.contains(want), "{e:?} lacks {want:?}");
            assert!(s.problem(r.clone(), l.clone()).is_err());
        };
        check(
            PlanSpec {
                stages: 0,
                ..PlanSpec::default()
            },
            "stages",
        );
        let mut s = PlanSpec::default();
        s.ranges[2] = [0.2, 0.2];
        check(s, "empty");
        check(
            PlanSpec {
                free: [false; 3],
                ..PlanSpec::default()
            },
            "free",
        );
        check(
            PlanSpec {
                formulation: Formulation::P,
                solvers: Solvers::Both,
                ..PlanSpec::default()
            },
            "DP needs",
        );
        let mut s = PlanSpec::default();
        s.ga.population = 1;
        check(s, "population");
        check(
            PlanSpec {
                solvers: Solvers::Brute,
                ..PlanSpec::default()
            },
            "brute",
        );
        check(
            PlanSpec {
                n: -1.0,
                ..PlanSpec::default()
            },
            "n must",
        );
        check(
            PlanSpec {
                stages: 1_000_000,
                ..PlanSpec::default()
            },
            "stages must be at most",
        );
        let mut s = PlanSpec::default();
        s.ga.generations = usize::MAX;
        check(s, "generations must be at most");
        let mut s = PlanSpec::default();
        s.ga.refine = 101;
        check(s, "refine must be at most 100");
    }

    /// Issue #13: ranges whose width overflows, gains of 1e300 and runs
    /// that pass every per-value cap but would take minutes or gigabytes.
    #[test]
    fn absurd_ranges_and_costs_are_named_before_a_run() {
        let (r, l) = defaults();
        let check = |s: PlanSpec, want: &str| {
            let e = s.validate(&r, &l).unwrap_err().to_string();
            assert!(e.contains(want), "{e:?} lacks {want:?}");
        };
        let mut s = PlanSpec::default();
        s.ranges[2] = [-1e300, 1e300];
        check(s, "within ±1e3");
        let mut s = PlanSpec::default();
        s.ranges[2] = [-f64::MAX, f64::MAX];
        check(s, "within ±1e3");
        check(
            PlanSpec {
                formulation: Formulation::P,
                kd_range: [-1e300, 1e300],
                ..PlanSpec::default()
            },
            "within ±1e3",
        );
        // α and β at 100 levels over 1000 stages: 10⁴ states per stage,
        // 10⁷ nodes (880 MB) and 10¹¹ DP transitions.
        let mut s = PlanSpec {
            stages: 1000,
            levels: 100,
            solvers: Solvers::Dp,
            ..PlanSpec::default()
        };
        s.free = [false, true, true];
        check(s.clone(), "MB (at most 512 MB)");
        s.stages = 500;
        check(s, "transitions (stages × states²), at most 2e9");
        let mut s = PlanSpec {
            stages: 1000,
            ..PlanSpec::default()
        };
        s.ga.population = 100_000;
        s.ga.generations = 1000;
        check(s.clone(), "population × generations × stages");
        // Issue #22: the largest GA-DP admitted had taken four minutes.
        s.stages = 20;
        check(s.clone(), "at most 4e8");
        s.ga.generations = 200;
        assert!(s.validate(&r, &l).is_ok());
        // Within the bounds: the defaults and the paper's both-free grid.
        let s = PlanSpec {
            free: [false, true, true],
            solvers: Solvers::Both,
            ..PlanSpec::default()
        };
        assert!(s.validate(&r, &l).is_ok());
    }

    #[test]
    fn names_parse_and_print_back() {
        for f in [Formulation::P, Formulation::R] {
            assert_eq!(f.to_string().parse::<Formulation>(), Ok(f));
            assert_eq!(f.to_string().to_lowercase().parse::<Formulation>(), Ok(f));
        }
        assert!(format!("{:#}", Formulation::P).contains("null-space"));
        for v in [Variant::Meshgrid, Variant::Gain] {
            assert_eq!(v.to_string().parse::<Variant>(), Ok(v));
        }
        assert_eq!("meshgrid".parse::<Variant>(), Ok(Variant::Meshgrid));
        for s in [Solvers::Ga, Solvers::Dp, Solvers::Both, Solvers::Brute] {
            assert_eq!(s.to_string().parse::<Solvers>(), Ok(s));
        }
        for m in [Method::Dp, Method::Ga, Method::Brute] {
            assert_eq!(Solvers::from(m).methods(), vec![m]);
        }
        for x in [Xi::Ones, Xi::Gradient] {
            assert_eq!(x.to_string().parse::<Xi>(), Ok(x));
        }
        let e = "X".parse::<Formulation>().unwrap_err();
        assert!(e.contains("'X'"), "{e}");
        assert!("grid".parse::<Variant>().unwrap_err().contains("'grid'"));
    }

    #[test]
    fn saved_variant_names_still_load() {
        // Saved app states and shared links say "mesh"; the new name reads
        // too, and "mesh" is what is written.
        for (text, want) in [
            (r#"{"variant": "mesh"}"#, Variant::Meshgrid),
            (r#"{"variant": "meshgrid"}"#, Variant::Meshgrid),
            (r#"{"variant": "gain"}"#, Variant::Gain),
        ] {
            let s: PlanSpec = serde_json::from_str(text).unwrap();
            assert_eq!(s.variant, want);
        }
        let text = serde_json::to_string(&PlanSpec::default()).unwrap();
        assert!(text.contains(r#""variant":"mesh""#), "{text}");
        assert!(text.contains(r#""formulation":"R""#), "{text}");
    }

    #[test]
    fn spec_round_trips_through_json() {
        let mut s = PlanSpec::paper(1.0);
        s.free = [false, true, true];
        s.solvers = Solvers::Both;
        s.ga.seed = 7;
        let text = serde_json::to_string(&s).unwrap();
        assert_eq!(serde_json::from_str::<PlanSpec>(&text).unwrap(), s);
        // Missing fields take their defaults.
        let partial: PlanSpec = serde_json::from_str(r#"{"n": 1.0}"#).unwrap();
        assert_eq!(partial, PlanSpec::paper(1.0));
    }
}
