//! The worker's atlas task (issue #15): the cells of an [`AtlasJob`], a
//! bounded batch per step, streamed as they are done.

use serde::{Deserialize, Serialize};

use super::{Event, TaskRun};
use crate::atlas::{Atlas, AtlasJob, Cell};

/// An atlas to compute, with the id its events carry.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AtlasTask {
    /// Chosen by the caller.
    pub id: u64,
    /// What to compute.
    pub job: AtlasJob,
}

/// Pose evaluations per step: about 20 ms of work natively, so a Stop
/// takes effect within that.
const POSES_PER_STEP: usize = 20_000;

struct AtlasSteps {
    id: u64,
    job: AtlasJob,
    cells: Vec<Cell>,
    per_step: usize,
}

/// Check the job (`Failed` if it is bad) and set the run up.
pub(super) fn start(task: AtlasTask, out: &mut Vec<Event>) -> Option<Box<dyn TaskRun>> {
    let AtlasTask { id, job } = task;
    if let Err(e) = job.validate() {
        out.push(Event::Failed {
            id,
            method: None,
            error: e.to_string(),
        });
        return None;
    }
    let samples: usize = job.grid.iter().product();
    let per_step = (POSES_PER_STEP / samples.max(1)).max(1);
    out.push(Event::AtlasProgress {
        id,
        done: 0,
        total: job.cells(),
        cells: Vec::new(),
    });
    Some(Box::new(AtlasSteps {
        id,
        cells: Vec::with_capacity(job.cells()),
        job,
        per_step,
    }))
}

impl TaskRun for AtlasSteps {
    fn id(&self) -> u64 {
        self.id
    }

    /// The next batch of cells; after the last, the whole atlas.
    fn step(&mut self, out: &mut Vec<Event>) -> bool {
        let total = self.job.cells();
        let from = self.cells.len();
        let to = (from + self.per_step).min(total);
        let batch = self.job.cells_in(from..to);
        self.cells.extend_from_slice(&batch);
        out.push(Event::AtlasProgress {
            id: self.id,
            done: to,
            total,
            cells: (from..to).zip(batch).collect(),
        });
        if to < total {
            return false;
        }
        let cells = std::mem::take(&mut self.cells);
        out.push(Event::AtlasFinished {
            id: self.id,
            atlas: Box::new(Atlas {
                vary: self.job.vary.clone(),
                best: AtlasJob::best_of(&cells),
                poses: total * self.job.grid.iter().product::<usize>(),
                cells,
            }),
        });
        true
    }
}
