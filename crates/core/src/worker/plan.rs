//! The worker's planning task: build the problem of a [`PlanJob`], then
//! run its solvers one [`Planner::step`] at a time.

use std::collections::VecDeque;
use std::sync::Arc;

use serde::{Deserialize, Serialize};

use super::{Event, TaskRun};
use crate::limits::Limit;
use crate::planning::{GaParams, Method, PlanSpec, Planner, Problem};
use crate::robots::pu3rpr::Pu3rpr;

/// A plan to make: the setup, the robot and its joint speed limits
/// (formerly `planning::worker::Job`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlanJob {
    /// Chosen by the caller; every event of the run carries it, so events
    /// of an earlier run are told apart.
    pub id: u64,
    /// What to plan and how.
    pub spec: PlanSpec,
    /// The PU-3RPR.
    pub robot: Pu3rpr,
    /// Its limits `(l̇_1, l̇_2, l̇_3, ḋ)`, m/s.
    pub limits: Vec<Limit>,
}

/// The meshgrid as the app draws it (paper Fig. 6a): `m` over stage and the
/// levels of the first free coordinate (the others at their start level).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GridView {
    /// The coordinate on the vertical axis (0 = z, 1 = α, 2 = β).
    pub coord: usize,
    /// Node times, s.
    pub times: Vec<f64>,
    /// Level values of `coord` (m for z, rad for α and β).
    pub values: Vec<f64>,
    /// `m[k][i]` at stage k and level i; `None` out of reach.
    pub m: Vec<Vec<Option<f64>>>,
}

/// A plan under way: the problem, the solvers still to run, the one
/// running.
struct PlanSteps {
    id: u64,
    problem: Arc<Problem>,
    ga: GaParams,
    queue: VecDeque<Method>,
    planner: Option<Planner>,
    /// The best cost whose path was last sent (+∞: none yet).
    best: f64,
}

/// Build the problem (`Started`, or `Failed` if the setup is bad).
pub(super) fn start(job: PlanJob, out: &mut Vec<Event>) -> Option<Box<dyn TaskRun>> {
    let id = job.id;
    let problem = match job.spec.problem(job.robot, job.limits) {
        Ok(p) => Arc::new(p),
        Err(e) => {
            out.push(Event::Failed {
                id,
                method: None,
                error: e.to_string(),
            });
            return None;
        }
    };
    let methods = job.spec.solvers.methods();
    out.push(Event::Started {
        id,
        methods: methods.clone(),
        genes: problem.genes(),
        alleles: problem.alleles(),
        grids: grid_views(&problem),
    });
    Some(Box::new(PlanSteps {
        id,
        problem,
        ga: job.spec.ga,
        queue: methods.into(),
        planner: None,
        best: f64::INFINITY,
    }))
}

impl TaskRun for PlanSteps {
    fn id(&self) -> u64 {
        self.id
    }

    /// One solver step (or the start of the next solver).
    fn step(&mut self, out: &mut Vec<Event>) -> bool {
        let id = self.id;
        if self.planner.is_none() {
            let Some(method) = self.queue.pop_front() else {
                return true;
            };
            match Planner::new(Arc::clone(&self.problem), method, &self.ga) {
                Ok(p) => {
                    self.planner = Some(p);
                    self.best = f64::INFINITY;
                }
                Err(e) => {
                    out.push(Event::Failed {
                        id,
                        method: Some(method),
                        error: e.to_string(),
                    });
                    return false;
                }
            }
        }
        let Some(planner) = self.planner.as_mut() else {
            return false;
        };
        let method = planner.method();
        if let Some(progress) = planner.step() {
            let best_path = if progress.best < self.best && method != Method::Dp {
                self.best = progress.best;
                self.problem.trajectory(&progress.best_genome).map(Box::new)
            } else {
                None
            };
            out.push(Event::Progress {
                id,
                method,
                progress,
                best_path,
            });
        }
        if planner.is_done() {
            out.push(match planner.result() {
                Ok(plan) => Event::Finished {
                    id,
                    plan: Box::new(plan),
                },
                Err(e) => Event::Failed {
                    id,
                    method: Some(method),
                    error: e.to_string(),
                },
            });
            self.planner = None;
            return self.queue.is_empty();
        }
        false
    }
}

/// Fig. 6a's meshgrid, one view per free coordinate: `m` over t and that
/// coordinate's levels, the other free coordinates at their start level.
fn grid_views(problem: &Problem) -> Vec<GridView> {
    let Problem::Meshgrid(g) = problem else {
        return Vec::new();
    };
    let mesh = &g.meshgrid;
    let levels = mesh.levels;
    (0..mesh.free.len())
        .map(|f| {
            let stride = levels.pow(f as u32);
            // The start state with coordinate f's digit cleared.
            let base = g.start - (g.start / stride % levels) * stride;
            GridView {
                coord: mesh.free[f].0,
                times: (0..=mesh.scenario.stages)
                    .map(|k| mesh.scenario.time(k))
                    .collect(),
                values: (0..levels).map(|i| mesh.value(f, i)).collect(),
                m: g.nodes
                    .iter()
                    .map(|stage| {
                        (0..levels)
                            .map(|i| stage[base + i * stride].map(|n| n.m))
                            .collect()
                    })
                    .collect(),
            }
        })
        .collect()
}
