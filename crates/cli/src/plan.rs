//! `manipulab plan`: optimal trajectories of the PU-3RPR (docs/PLANNING.md).

use std::fmt::Write as _;
use std::str::FromStr;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use clap::Args;
use manipulab_core::Limit;
use manipulab_core::numfmt::fixed;
use manipulab_core::planning::{
    self as spec, GaParams, Method, Plan, PlanError, PlanSpec, Planner, Problem, Solvers, Variant,
    Xi,
};
use manipulab_core::robots::pu3rpr::{Pu3rpr, TaskPart};

use super::args::{GeometryList, Numbers};
use super::output::{Failure, fail, usage};

#[derive(Clone, Debug)]
pub struct Coords(Vec<usize>);

impl FromStr for Coords {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        s.split(',')
            .map(|c| match c.trim() {
                "z" => Ok(0),
                "alpha" => Ok(1),
                "beta" => Ok(2),
                other => Err(format!(
                    "unknown pose coordinate '{other}' (expected z, alpha, beta)"
                )),
            })
            .collect::<Result<Vec<_>, _>>()
            .map(Self)
    }
}

#[derive(Debug, Args)]
pub struct PlanArgs {
    /// Mechanism: pu3rpr.
    #[arg(long, default_value = "pu3rpr")]
    robot: String,
    /// P (as printed: null-space term in joint space) or R (redundancy in the pose).
    #[arg(long, default_value = "R")]
    formulation: spec::Formulation,
    /// Solver: dp (formulation R's meshgrid), ga (GA-DP) or brute (tiny problems).
    #[arg(long, default_value = "dp")]
    method: Method,
    /// Weight n ≥ 0 of the manipulability term n/m.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    n: f64,
    /// Number of stages N (1 to 1000).
    #[arg(long, default_value_t = 20, allow_negative_numbers = true)]
    stages: usize,
    /// Levels S per free coordinate (R) or of k_d (P and --variant gain):
    /// 2 to 65535, at most 10⁴ states per stage; DP looks at stages × states²
    /// transitions, at most 2e9.
    #[arg(long, allow_negative_numbers = true)]
    levels: Option<usize>,
    /// Index used for m: volume, axial or angular.
    #[arg(long, default_value = "volume")]
    index: TaskPart,
    /// GA seed.
    #[arg(long, default_value_t = 1, allow_negative_numbers = true)]
    seed: u64,
    /// R: free pose coordinates, e.g. beta or alpha,beta (the others follow the path).
    #[arg(long, default_value = "beta")]
    free: Coords,
    /// R: range of every free coordinate, rad or m, within ±1e3.
    #[arg(
        long,
        value_name = "LO,HI",
        default_value = "-0.35,0.35",
        allow_hyphen_values = true
    )]
    range: Numbers<2>,
    /// R: fix the end state at the start level (default: free end).
    #[arg(long)]
    fixed_end: bool,
    /// R: mesh (meshgrid of levels) or gain (ṙ = k_d ∂m/∂r, one gain).
    #[arg(long, default_value = "mesh")]
    variant: Variant,
    /// P: one constant k_d (the paper's search) or one per stage.
    #[arg(long)]
    per_stage: bool,
    /// P: ξ = ones (literal reading) or gradient (∇_l m).
    #[arg(long, default_value = "ones")]
    xi: Xi,
    /// P and gain: range of k_d, within ±1e3.
    #[arg(
        long,
        value_name = "LO,HI",
        default_value = "0,1",
        allow_hyphen_values = true
    )]
    kd_range: Numbers<2>,
    /// GA population (2 to 100000; population × generations × stages at
    /// most 4e8, about a minute on two cores).
    #[arg(long, default_value_t = 60, allow_negative_numbers = true)]
    population: usize,
    /// GA generation limit.
    #[arg(long, default_value_t = 300, allow_negative_numbers = true)]
    generations: usize,
    /// GA crossover probability.
    #[arg(long, default_value_t = 0.9, allow_negative_numbers = true)]
    crossover: f64,
    /// GA per-gene mutation probability.
    #[arg(long, default_value_t = 0.05, allow_negative_numbers = true)]
    mutation: f64,
    /// GA elite individuals kept.
    #[arg(long, default_value_t = 2, allow_negative_numbers = true)]
    elitism: usize,
    /// GA: stop after this many generations without improvement.
    #[arg(long, default_value_t = 60, allow_negative_numbers = true)]
    stall: usize,
    /// GA: the memetic GA-DP's corridor half-width in levels (the default;
    /// corridor DPs refine the best path when the GA stalls), or 0 for the
    /// paper's plain GA (sec. 7). At most 100.
    #[arg(long, default_value_t = manipulab_core::planning::DEFAULT_REFINE, allow_negative_numbers = true)]
    refine: usize,
    /// Body sizes and the interference margin, NAME=VALUE pairs in m (as
    /// `index --bodies`): a node whose bodies come closer than the margin
    /// is infeasible.
    #[arg(long, value_name = "NAME=V,…")]
    bodies: Option<GeometryList>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// Flags that the chosen formulation, variant or method would ignore.
pub(super) fn check_applicable(a: &PlanArgs, given: &dyn Fn(&str) -> bool) -> Result<(), Failure> {
    let mesh = a.formulation == spec::Formulation::R && a.variant == Variant::Meshgrid;
    let gain = a.formulation == spec::Formulation::R && a.variant == Variant::Gain;
    let p = a.formulation == spec::Formulation::P;
    let rules = [
        ("free", !p, "formulation R"),
        ("range", mesh, "formulation R's meshgrid (--variant mesh)"),
        (
            "fixed_end",
            mesh,
            "formulation R's meshgrid (--variant mesh)",
        ),
        ("variant", !p, "formulation R"),
        ("per_stage", p, "formulation P"),
        ("xi", p, "formulation P"),
        ("kd_range", p || gain, "formulation P and --variant gain"),
    ]
    .into_iter()
    .chain(
        [
            "population",
            "generations",
            "crossover",
            "mutation",
            "elitism",
            "stall",
            "seed",
            "refine",
        ]
        .map(|id| (id, a.method == Method::Ga, "--method ga")),
    );
    for (id, applies, when) in rules {
        if given(id) && !applies {
            let flag = format!("--{}", id.replace('_', "-"));
            return Err(usage(&format!("{flag} applies to {when} only")));
        }
    }
    Ok(())
}

/// The CLI flags as a [`PlanSpec`]: the app's panel builds the same value.
fn spec(a: &PlanArgs) -> Result<PlanSpec, Failure> {
    if a.robot != "pu3rpr" {
        return Err(usage(&format!(
            "unknown robot '{}' for plan (expected pu3rpr)",
            a.robot
        )));
    }
    let (formulation, variant, xi) = (a.formulation, a.variant, a.xi);
    let mesh = formulation == spec::Formulation::R && variant == Variant::Meshgrid;
    let mut free = [false; 3];
    for &c in &a.free.0 {
        free[c] = true;
    }
    if a.free.0.len() != free.iter().filter(|&&f| f).count() {
        return Err(usage(&"free coordinates repeat"));
    }
    Ok(PlanSpec {
        formulation,
        variant,
        free,
        ranges: [a.range.0; 3],
        n: a.n,
        stages: a.stages,
        levels: a.levels.unwrap_or(if mesh { 41 } else { 21 }),
        kd_range: a.kd_range.0,
        per_stage: a.per_stage,
        xi,
        fixed_end: a.fixed_end,
        part: a.index,
        solvers: Solvers::from(a.method),
        ga: GaParams {
            population: a.population,
            generations: a.generations,
            crossover: a.crossover,
            mutation: a.mutation,
            elitism: a.elitism,
            stall: a.stall,
            seed: a.seed,
            refine: a.refine,
            ..GaParams::default()
        },
        bodies: {
            // Planning is sec. 8.3's: the PU-3RPR's bodies, in its words.
            use manipulab_core::mechanism::Mechanism as _;
            let m = manipulab_core::robots::pu3rpr::Pu3rprMechanism::default();
            super::args::bodies(
                a.bodies.as_ref(),
                m.body_sizes(),
                &format!("the {}", m.title()),
            )?
        },
    })
}

fn problem(spec: &PlanSpec, robot: &Pu3rpr, limits: &[Limit]) -> Result<Problem, Failure> {
    spec.problem(robot.clone(), limits.to_vec())
        .map_err(|e| match e {
            PlanError::Infeasible(_) => fail(&e),
            other => usage(&other),
        })
}

/// Run `plan`.
pub(super) fn run(a: &PlanArgs) -> Result<String, Failure> {
    let spec = spec(a)?;
    let robot = Pu3rpr::default();
    let limits = robot.default_limits();
    let problem = Arc::new(problem(&spec, &robot, &limits)?);
    let mut planner =
        Planner::new(Arc::clone(&problem), a.method, &spec.ga).map_err(|e| usage(&e))?;
    let bar = indicatif::ProgressBar::new(0);
    bar.set_style(super::output::bar_style("steps"));
    bar.set_message(format!("{} best -", a.method));
    let never = AtomicBool::new(false);
    let plan = planner
        .run(&never, |p| {
            bar.set_length(p.steps as u64);
            bar.set_position(p.step as u64);
            bar.set_message(format!("{} best {}", a.method, fixed(p.best, 6)));
        })
        .map_err(|e| fail(&e))?;
    bar.finish_and_clear();
    Ok(if a.json {
        manipulab_core::document::plan_json(&spec, &robot, &limits, &plan)
    } else {
        plan_table(a, &plan)
    })
}

fn plan_table(a: &PlanArgs, plan: &Plan) -> String {
    let t = &plan.trajectory;
    let mut o = String::new();
    let form = format!("{:#}", a.formulation);
    let _ = writeln!(
        o,
        "PU-3RPR plan, formulation {form}, {} stages, n = {}, m = {}",
        a.stages, a.n, a.index
    );
    let _ = writeln!(o, "  method              {}", plan.method);
    if let Some(v) = &plan.variant {
        let _ = writeln!(o, "  variant             {v}");
    }
    let _ = writeln!(o, "  V                   {}", fixed(plan.cost, 6));
    let _ = writeln!(
        o,
        "  ∫ ½|l̇|² dt          {} m²/s",
        fixed(plan.kinetic_energy, 6)
    );
    let _ = writeln!(
        o,
        "  ∫ n/m dt            {}",
        fixed(plan.manipulability_term, 6)
    );
    if !plan.kd.is_empty() {
        let kd: Vec<String> = plan.kd.iter().map(|k| fixed(*k, 3)).collect();
        let _ = writeln!(o, "  k_d                 {}", kd.join(", "));
    }
    if let Some(t) = plan.termination {
        let _ = writeln!(o, "  ended               {t}");
    }
    for r in &plan.remarks {
        let _ = writeln!(o, "  note                {r}");
    }
    let _ = writeln!(o, "  evaluations         {}", plan.evaluations);
    let _ = writeln!(o, "  steps               {}", plan.steps);
    let _ = writeln!(o, "  wall time           {:.1} ms", plan.wall_ms);
    let _ = writeln!(
        o,
        "  tracking error      z {:.2e} m, α {:.2e} rad, β {:.2e} rad",
        t.tracking_error[0], t.tracking_error[1], t.tracking_error[2]
    );
    let _ = writeln!(
        o,
        "       t        z        α        β       l1       l2       l3        d        m        V"
    );
    for k in 0..t.t.len() {
        let x = t.poses[k];
        let l = t.joints[k];
        let _ = writeln!(
            o,
            "  {:>6.3} {:>8.4} {:>8.4} {:>8.4} {:>8.4} {:>8.4} {:>8.4} {:>8.4} {:>8} {:>8}",
            t.t[k],
            x[0],
            x[1],
            x[2],
            l[0],
            l[1],
            l[2],
            l[3],
            fixed(t.manipulability[k], 4),
            t.cumulative_cost
                .get(k)
                .map_or_else(|| "—".to_owned(), |v| fixed(*v, 5))
        );
    }
    o
}
