//! The worker's atlas task (issue #15): the cells of an [`AtlasJob`], a
//! bounded batch per step, streamed as they are done. A task may take a
//! shard of the cells (a range), so that several workers share one atlas
//! (the browser's pool of Web Workers, which share no memory): each cell
//! is computed on its own, so the shards' cells are the whole run's to
//! the last bit.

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
    /// The cells `[from, to)` of the job this task computes; all of them
    /// when absent. Its events count and index within the whole job's
    /// cells: `done` and `total` are the shard's, the cells' indices the
    /// job's, and its finished atlas holds the shard's cells only (its
    /// `best` among them).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<[usize; 2]>,
}

impl AtlasTask {
    /// The whole job.
    pub fn new(id: u64, job: AtlasJob) -> Self {
        Self {
            id,
            job,
            shard: None,
        }
    }

    /// The `k`-th of `n` near-equal shards of `cells` cells (`k < n`):
    /// consecutive ranges whose lengths differ by at most one.
    pub fn shard_range(cells: usize, k: usize, n: usize) -> [usize; 2] {
        let n = n.max(1);
        let (q, r) = (cells / n, cells % n);
        let from = k * q + k.min(r);
        [from, from + q + usize::from(k < r)]
    }
}

/// Pose evaluations per step: about 20 ms of work natively, so a Stop
/// takes effect within that.
const POSES_PER_STEP: usize = 20_000;

struct AtlasSteps {
    id: u64,
    job: AtlasJob,
    /// The shard's first cell and its end.
    from: usize,
    to: usize,
    cells: Vec<Cell>,
    per_step: usize,
}

/// Check the job (`Failed` if it is bad) and set the run up.
pub(super) fn start(task: AtlasTask, out: &mut Vec<Event>) -> Option<Box<dyn TaskRun>> {
    let AtlasTask { id, job, shard } = task;
    let checked = job.validate().map_err(|e| e.to_string()).and_then(|()| {
        let all = job.cells();
        match shard {
            None => Ok([0, all]),
            Some([from, to]) if from <= to && to <= all => Ok([from, to]),
            Some([from, to]) => Err(format!(
                "the atlas shard {from}..{to} is not within its {all} cells"
            )),
        }
    });
    let [from, to] = match checked {
        Ok(r) => r,
        Err(error) => {
            out.push(Event::Failed {
                id,
                method: None,
                error,
            });
            return None;
        }
    };
    let samples: usize = job.grid.iter().product();
    let per_step = (POSES_PER_STEP / samples.max(1)).max(1);
    out.push(Event::AtlasProgress {
        id,
        done: 0,
        total: to - from,
        cells: Vec::new(),
    });
    Some(Box::new(AtlasSteps {
        id,
        cells: Vec::with_capacity(to - from),
        job,
        from,
        to,
        per_step,
    }))
}

impl TaskRun for AtlasSteps {
    fn id(&self) -> u64 {
        self.id
    }

    /// The next batch of cells; after the last, the whole atlas.
    fn step(&mut self, out: &mut Vec<Event>) -> bool {
        let total = self.to - self.from;
        let from = self.from + self.cells.len();
        let to = (from + self.per_step).min(self.to);
        let batch = self.job.cells_in(from..to);
        self.cells.extend_from_slice(&batch);
        out.push(Event::AtlasProgress {
            id: self.id,
            done: to - self.from,
            total,
            cells: (from..to).zip(batch).collect(),
        });
        if to < self.to {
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
