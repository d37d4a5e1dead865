//! The documents the command line and the app write, in one format each, so
//! that a script reads a plan the same way whether `manipulab plan --json`
//! printed it or the app's *plan.json* button saved it.

use serde_json::{Value, json};

use crate::limits::Limit;
use crate::planning::{Plan, PlanSpec};
use crate::robots::pu3rpr::Pu3rpr;

/// Name and version of the plan document, its `"format"` field.
pub const PLAN_FORMAT: &str = "manipulab-plan/1";

/// A finished plan as one JSON document.
///
/// # Returns
/// An object with
/// * `format` ([`PLAN_FORMAT`]), `robot` (`"pu3rpr"`), `geometry` (the
///   robot's dimensions, m), `limits` (`[{"min", "max"}]` per joint, m/s,
///   in the order l1, l2, l3, d), `spec` (the whole setup, the
///   [`PlanSpec`] that loads back);
/// * the setup's headline values `formulation` (`"P"` or `"R"`), `method`,
///   `n`, `stages`, `index`;
/// * the result for scripts: `cost` (V), `kinetic_energy` (∫ ½|l̇|² dt,
///   m²/s), `manipulability_term` (∫ n/m dt), `evaluations`, `wall_ms`,
///   `steps`, `kd`, `genome`, `tracking_error` (`z` m, `alpha` and `beta`
///   rad), and `path`: per node `t` (s), `z` (m), `alpha`, `beta` (rad),
///   `l` (m, three cables), `d` (m), `m`, `cumulative_cost`, and for the
///   stage that starts there `rate` (m/s, l̇1..l̇3, ḋ) and `kinetic_power`
///   (½|l̇|², m²/s²; none at the last node);
/// * `bodies`: the PU-3RPR's body sizes with their values, set or at
///   their defaults (`spec.bodies` holds those set);
/// * `plan`: the [`Plan`] itself, which loads back unchanged.
pub fn plan_document(spec: &PlanSpec, robot: &Pu3rpr, limits: &[Limit], plan: &Plan) -> Value {
    let t = &plan.trajectory;
    let path: Vec<Value> = (0..t.t.len())
        .map(|k| {
            let pose = t.poses.get(k).copied().unwrap_or([f64::NAN; 3]);
            let joints = t.joints.get(k).copied().unwrap_or([f64::NAN; 4]);
            json!({
                "t": t.t[k],
                "z": pose[0],
                "alpha": pose[1],
                "beta": pose[2],
                "l": &joints[..3],
                "d": joints[3],
                "m": t.manipulability.get(k),
                "cumulative_cost": t.cumulative_cost.get(k),
                "rate": t.rates.get(k),
                "kinetic_power": t.rates.get(k).map(|r| 0.5 * r.iter().map(|v| v * v).sum::<f64>()),
            })
        })
        .collect();
    json!({
        "format": PLAN_FORMAT,
        "robot": "pu3rpr",
        "geometry": robot,
        "limits": limits,
        // The spec as set (it loads back unchanged); `bodies` below are
        // the sizes the PU-3RPR read, each set or at its default.
        "spec": spec,
        "bodies": spec.bodies.of(&crate::robots::pu3rpr::BODY_SIZES),
        "formulation": spec.formulation,
        "method": plan.method,
        "variant": plan.variant,
        "remarks": plan.remarks,
        "n": spec.n,
        "stages": spec.stages,
        "index": spec.part,
        "cost": plan.cost,
        "kinetic_energy": plan.kinetic_energy,
        "manipulability_term": plan.manipulability_term,
        "evaluations": plan.evaluations,
        "wall_ms": plan.wall_ms,
        "steps": plan.steps,
        "kd": plan.kd,
        "genome": plan.genome,
        "tracking_error": {
            "z": t.tracking_error[0],
            "alpha": t.tracking_error[1],
            "beta": t.tracking_error[2],
        },
        "path": path,
        "plan": plan,
    })
}

/// [`plan_document`] as pretty-printed JSON with a final newline.
pub fn plan_json(spec: &PlanSpec, robot: &Pu3rpr, limits: &[Limit], plan: &Plan) -> String {
    format!("{:#}\n", plan_document(spec, robot, limits, plan))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planning::{Method, Planner, Solvers};
    use std::sync::Arc;
    use std::sync::atomic::AtomicBool;

    #[test]
    fn the_plan_document_loads_back_and_agrees_with_itself() {
        let spec = PlanSpec {
            stages: 6,
            levels: 7,
            solvers: Solvers::Dp,
            ..PlanSpec::paper(1.0)
        };
        let robot = Pu3rpr::default();
        let limits = robot.default_limits();
        let problem = Arc::new(spec.problem(robot.clone(), limits.clone()).unwrap());
        let plan = Planner::new(problem, Method::Dp, &spec.ga)
            .unwrap()
            .run(&AtomicBool::new(false), |_| {})
            .unwrap();
        let v = plan_document(&spec, &robot, &limits, &plan);
        assert_eq!(v["format"], PLAN_FORMAT);
        assert_eq!(v["formulation"], "R");
        assert_eq!(v["method"], "dp");
        assert_eq!(v["index"], "volume");
        assert_eq!(v["cost"].as_f64(), Some(plan.cost));
        assert_eq!(v["path"].as_array().unwrap().len(), 7);
        let back: Plan = serde_json::from_value(v["plan"].clone()).unwrap();
        assert_eq!(back, plan);
        let back: PlanSpec = serde_json::from_value(v["spec"].clone()).unwrap();
        assert_eq!(back, spec);
        // The kinetic power of each stage sums (times Δt) to the kinetic energy.
        let dt = 1.0 / 6.0;
        let ke: f64 = v["path"]
            .as_array()
            .unwrap()
            .iter()
            .filter_map(|n| n["kinetic_power"].as_f64())
            .sum::<f64>()
            * dt;
        assert!((ke - plan.kinetic_energy).abs() < 1e-9 * plan.kinetic_energy.max(1.0));
        // The last node has no stage after it.
        assert!(v["path"][6]["rate"].is_null());
    }
}
