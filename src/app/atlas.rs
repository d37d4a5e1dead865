//! The design atlas in the app (issue #15, item 3): two geometry
//! parameters of the 3-RPC over ranges, a figure of merit per design,
//! computed in the background worker (a thread natively, a Web Worker in
//! the browser) and filled in as a heat map while it runs. Clicking a cell
//! loads that design.

use serde::{Deserialize, Serialize};
use web_time::Instant;

use crate::atlas::{AtlasJob, Cell, Vary};
use crate::indices::PolytopeKind;
use crate::mechanism::{CoordKind, Design, Mechanism};
use crate::worker::{AtlasTask, Event, Request};

use super::cache::show_heat;
use super::color::heat_image;
use super::format::num;
use super::model::{Excluded, Settings};
use super::worker_client::{SharedClient, TaskHandle};

/// Which figure of merit the heat map shows.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Merit {
    /// GMI (eq. 4.6), (m/s)³.
    #[default]
    Gmi,
    /// The worst dexterity ζ over the reachable workspace.
    WorstDexterity,
    /// The share of the workspace reachable, non-singular and free of
    /// interference.
    Reachable,
    /// The share lost to interference.
    Interfering,
}

impl Merit {
    /// All, for the selector.
    pub const ALL: [Self; 4] = [
        Self::Gmi,
        Self::WorstDexterity,
        Self::Reachable,
        Self::Interfering,
    ];

    /// Its name.
    pub fn label(self) -> &'static str {
        match self {
            Self::Gmi => "GMI",
            Self::WorstDexterity => "worst ζ",
            Self::Reachable => "reachable & free share",
            Self::Interfering => "interfering share",
        }
    }

    /// Its value in a cell (`None`: the design has none).
    pub fn of(self, c: &Cell) -> Option<f64> {
        match self {
            Self::Gmi => c.gmi,
            Self::WorstDexterity => c.worst_dexterity,
            Self::Reachable => c.error.is_none().then_some(c.reachable),
            Self::Interfering => c.error.is_none().then_some(c.interfering),
        }
    }
}

/// The atlas's setup: part of the persisted state (and of a shared link).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct AtlasSetup {
    /// Whether the window is open.
    pub open: bool,
    /// The two varied parameters.
    pub vary: [Vary; 2],
    /// Workspace grid counts for each design, one per task coordinate
    /// (a coordinate past the list, e.g. a 6-DOF mechanism's turns, is
    /// held at the middle of its range: a count of 1).
    pub grid: Vec<usize>,
    /// The figure shown.
    pub merit: Merit,
    /// Colour by the logarithm (a GMI that spans an order of magnitude).
    pub log_colour: bool,
}

impl Default for AtlasSetup {
    fn default() -> Self {
        let vary = |name: &str, lo, hi| Vary {
            name: name.to_owned(),
            lo,
            hi,
            count: 21,
        };
        Self {
            open: false,
            vary: [vary("r_b", 0.1, 0.3), vary("r_a", 0.4, 0.6)],
            grid: vec![11, 11, 11],
            merit: Merit::Gmi,
            log_colour: true,
        }
    }
}

impl AtlasSetup {
    /// The job for the app's settings: the current robot and its geometry
    /// around which the two parameters vary, actuation, limits and body
    /// sizes, over the default workspace (the paper's for the 3-RPC).
    pub fn job(&self, s: &Settings) -> AtlasJob {
        let kind = s.kind();
        // The design unchecked as a whole: an invalid one is each cell's
        // error.
        let design = match s.mechanism() {
            Ok(m) => m.design(),
            Err(_) => kind
                .design_with(&current_params(s, &*kind))
                .unwrap_or_else(|_| kind.design()),
        };
        AtlasJob {
            design,
            vary: self.vary.clone(),
            limits: s.limits(),
            polytope: PolytopeKind::Sum,
            workspace: kind.workspace(),
            grid: self.grid_for(kind.task().len()),
            bodies: s.bodies.clone(),
        }
    }

    /// The grid counts for a task of `n` coordinates: the setup's, 1 past
    /// them.
    pub fn grid_for(&self, n: usize) -> Vec<usize> {
        (0..n)
            .map(|k| self.grid.get(k).copied().unwrap_or(1))
            .collect()
    }

    /// Parameters of the robot shown: the setup's if they are its, else
    /// that robot's second and first (the platform and base radii).
    fn fit(&mut self, m: &dyn Mechanism) {
        let params = m.params();
        if self
            .vary
            .iter()
            .all(|v| params.iter().any(|p| *p == v.name.as_str()))
        {
            return;
        }
        let (Some(a), Some(b)) = (params.get(1), params.first()) else {
            return;
        };
        self.vary[0].name = a.to_string();
        self.vary[1].name = b.to_string();
        [self.vary[0].lo, self.vary[0].hi] = [0.1, 0.3];
        [self.vary[1].lo, self.vary[1].hi] = [0.4, 0.6];
    }
}

/// The settings' values of the mechanism's parameters (from its geometry
/// as stored, valid or not).
fn current_params<'a>(s: &Settings, kind: &'a dyn Mechanism) -> Vec<(&'a str, f64)> {
    kind.params()
        .iter()
        .filter_map(|n| s.param(n.as_str()).map(|v| (n.as_str(), v)))
        .collect()
}

/// Where a run is.
#[derive(Clone, Debug, PartialEq)]
pub enum AtlasStatus {
    /// Nothing run yet.
    Idle,
    /// Cells arriving.
    Running,
    /// All cells in, in this many ms.
    Finished(f64),
    /// Cancelled by the user.
    Cancelled,
    /// The worker reported an error.
    Failed(String),
}

/// One worker task of a run: its handle, the cells it computes, how many
/// it has done, and whether it has finished.
struct Shard {
    handle: TaskHandle,
    range: [usize; 2],
    done: usize,
    finished: bool,
}

/// A run of the atlas and its results.
pub struct AtlasRun {
    client: SharedClient,
    /// One task per shard of the cells: one natively (the worker thread
    /// spreads the cells over the cores), one per core in the browser
    /// (Web Workers share no memory, so each takes a range of cells).
    shards: Vec<Shard>,
    /// The job running or last run.
    pub job: Option<AtlasJob>,
    /// One slot per design (the first parameter varies fastest).
    pub cells: Vec<Option<Cell>>,
    /// Cells done.
    pub done: usize,
    /// The best design by GMI (when finished).
    pub best: Option<usize>,
    /// Where it is.
    pub status: AtlasStatus,
    started: Option<Instant>,
    /// Bumped with every batch of cells (the texture follows it).
    revision: u64,
}

impl Default for AtlasRun {
    fn default() -> Self {
        Self {
            client: SharedClient::default(),
            shards: Vec::new(),
            job: None,
            cells: Vec::new(),
            done: 0,
            best: None,
            status: AtlasStatus::Idle,
            started: None,
            revision: 0,
        }
    }
}

impl AtlasRun {
    /// Start the runs through `client` from now on (the app's one).
    pub fn use_client(&mut self, client: SharedClient) {
        self.client = client;
    }

    /// Whether cells are still arriving.
    pub fn is_running(&self) -> bool {
        self.status == AtlasStatus::Running
    }

    /// Whether a running shard steps inside the app's frames (no worker
    /// thread or Web Worker), so that it goes on only while frames come.
    pub fn steps_in_frame(&self) -> bool {
        self.is_running() && {
            let client = self.client.borrow();
            self.shards
                .iter()
                .any(|s| !s.finished && client.in_frame(s.handle))
        }
    }

    /// Start `job`, checked first; a running atlas is replaced.
    ///
    /// # Errors
    /// The first bad setting, in words.
    pub fn start(&mut self, ctx: &egui::Context, job: AtlasJob) -> Result<(), String> {
        job.validate().map_err(|e| e.to_string())?;
        self.cells = vec![None; job.cells()];
        self.done = 0;
        self.best = None;
        self.status = AtlasStatus::Running;
        self.started = Some(Instant::now());
        self.revision += 1;
        let cells = job.cells();
        let mut client = self.client.borrow_mut();
        let n = client.parallelism().clamp(1, cells.max(1));
        let old = std::mem::take(&mut self.shards);
        for k in 0..n {
            let range = AtlasTask::shard_range(cells, k, n);
            let mut task = AtlasTask::new(0, job.clone());
            task.shard = (n > 1).then_some(range);
            let replacing = old.get(k).map(|s| s.handle);
            let handle = client.start(ctx, replacing, |id| {
                task.id = id;
                task.into()
            });
            self.shards.push(Shard {
                handle,
                range,
                done: 0,
                finished: false,
            });
        }
        for s in old.iter().skip(n) {
            client.send(s.handle, Request::Stop);
        }
        self.job = Some(job);
        Ok(())
    }

    /// Stop the run; the cells so far stay.
    pub fn cancel(&mut self) {
        if self.is_running() {
            let mut client = self.client.borrow_mut();
            for s in &self.shards {
                client.send(s.handle, Request::Stop);
            }
            self.status = AtlasStatus::Cancelled;
        }
    }

    /// How many workers share the run (for the status line).
    pub fn workers(&self) -> usize {
        self.shards.len()
    }

    /// Take the workers' events (those of an older run are ignored). The
    /// run is finished when every shard is; a shard that fails stops the
    /// others.
    pub fn poll(&mut self) {
        let mut failed = None;
        for k in 0..self.shards.len() {
            let h = self.shards[k].handle;
            let events = self.client.borrow_mut().events(h);
            for e in events {
                if e.id() != h.id() {
                    continue;
                }
                let shard = &mut self.shards[k];
                match e {
                    Event::AtlasProgress { done, cells, .. } => {
                        for (i, c) in cells {
                            if let Some(slot) = self.cells.get_mut(i) {
                                *slot = Some(c);
                            }
                        }
                        shard.done = done;
                        self.revision += 1;
                    }
                    Event::AtlasFinished { atlas, .. } => {
                        for (i, c) in (shard.range[0]..).zip(atlas.cells) {
                            if let Some(slot) = self.cells.get_mut(i) {
                                *slot = Some(c);
                            }
                        }
                        shard.done = shard.range[1] - shard.range[0];
                        shard.finished = true;
                        self.revision += 1;
                    }
                    Event::Failed { error, .. } => failed = Some(error),
                    Event::Stopped { .. } if self.status == AtlasStatus::Running => {
                        self.status = AtlasStatus::Cancelled;
                    }
                    _ => {}
                }
            }
        }
        self.done = self.shards.iter().map(|s| s.done).sum();
        if let Some(error) = failed {
            let mut client = self.client.borrow_mut();
            for s in self.shards.iter().filter(|s| !s.finished) {
                client.send(s.handle, Request::Stop);
            }
            self.status = AtlasStatus::Failed(error);
            return;
        }
        let all_in = !self.shards.is_empty() && self.shards.iter().all(|s| s.finished);
        if all_in && self.status == AtlasStatus::Running {
            let cells: Option<Vec<Cell>> = self.cells.iter().cloned().collect();
            self.best = cells.as_deref().and_then(AtlasJob::best_of);
            let ms = self
                .started
                .map_or(0.0, |t| t.elapsed().as_secs_f64() * 1e3);
            self.status = AtlasStatus::Finished(ms);
        }
    }

    /// The heat map's values for `merit`, row 0 the first value of the
    /// second parameter; their logarithms with `log` (where positive).
    fn values(&self, merit: Merit, log: bool) -> Vec<Result<f64, Excluded>> {
        self.cells
            .iter()
            .map(|c| {
                c.as_ref()
                    .and_then(|c| merit.of(c))
                    .and_then(|v| match log {
                        false => Some(v),
                        true => (v > 0.0).then(|| v.ln()),
                    })
                    .ok_or(Excluded::Unreachable)
            })
            .collect()
    }
}

/// A cell's design: the base geometry with the two values set.
fn design(job: &AtlasJob, cell: &Cell) -> Option<Design> {
    job.design
        .build()
        .ok()?
        .design_with(&[
            (&job.vary[0].name, cell.values[0]),
            (&job.vary[1].name, cell.values[1]),
        ])
        .ok()
}

/// Load a design into the settings (its robot's geometry).
fn load(s: &mut Settings, d: &Design) {
    s.load_design(d);
}

/// The default workspace in words where it is not in positions alone
/// (` of poses z ∈ [0.45, 0.65] m, α, β within ±0.35 rad`); nothing for a
/// box of positions.
fn workspace_text(m: &dyn Mechanism) -> String {
    if m.task().iter().all(|t| t.kind == CoordKind::Axial) {
        return String::new();
    }
    let w = m.workspace();
    // Each coordinate's range; consecutive ones with the same range share it.
    let mut groups: Vec<(Vec<&str>, String)> = Vec::new();
    for (k, t) in m.task().iter().enumerate() {
        let (lo, hi) = (w.min[k], w.max[k]);
        let range = if lo == -hi {
            format!("within ±{hi} {}", t.unit)
        } else {
            format!("∈ [{lo}, {hi}] {}", t.unit)
        };
        match groups.last_mut() {
            Some((names, r)) if *r == range => names.push(t.name.as_str()),
            _ => groups.push((vec![t.name.as_str()], range)),
        }
    }
    let parts: Vec<String> = groups
        .iter()
        .map(|(names, range)| format!("{} {range}", names.join(", ")))
        .collect();
    format!(" of poses {}", parts.join(", "))
}

/// A cell's numbers in words.
fn cell_text(job: &AtlasJob, c: &Cell) -> String {
    let mut s = format!(
        "{} = {} m, {} = {} m\n",
        job.vary[0].name,
        num(c.values[0]),
        job.vary[1].name,
        num(c.values[1])
    );
    if let Some(e) = &c.error {
        s.push_str(&format!("invalid design: {e}"));
        return s;
    }
    let opt = |v: Option<f64>| v.map_or_else(|| "—".to_owned(), num);
    s.push_str(&format!(
        "GMI {}\nworst ζ {}\nreachable & free {:.1} %\ninterfering {:.1} %",
        opt(c.gmi),
        opt(c.worst_dexterity),
        100.0 * c.reachable,
        100.0 * c.interfering
    ));
    s
}

/// The atlas window (Explore mode). Clicking a cell loads its design into
/// the settings.
pub(super) fn window(app: &mut super::ManipulabApp, ctx: &egui::Context) {
    let mut open = app.state.atlas.open;
    if !open {
        return;
    }
    egui::Window::new("Design atlas")
        .open(&mut open)
        .default_pos([310.0, 40.0])
        .default_width(560.0)
        .show(ctx, |ui| body(app, ui));
    app.state.atlas.open = open;
}

fn body(app: &mut super::ManipulabApp, ui: &mut egui::Ui) {
    let running = app.atlas.is_running();
    let kind = app.state.settings.kind();
    let setup = &mut app.state.atlas;
    if !running {
        setup.fit(&*kind);
    }
    let params = kind.params();
    ui.label(format!(
        "Two geometry parameters of the {}, varied around the current design; each design's figures of merit over the workspace{} (the current limits and bodies).",
        kind.title(),
        workspace_text(&*kind)
    ));
    ui.add_enabled_ui(!running, |ui| {
        egui::Grid::new("atlas-vary").num_columns(6).show(ui, |ui| {
            for (k, v) in setup.vary.iter_mut().enumerate() {
                let label = ui.label(if k == 0 { "x axis" } else { "y axis" });
                egui::ComboBox::from_id_salt(("atlas-param", k))
                    .selected_text(v.name.clone())
                    .show_ui(ui, |ui| {
                        for p in params {
                            ui.selectable_value(&mut v.name, p.to_string(), p.as_str());
                        }
                    })
                    .response
                    .labelled_by(label.id);
                ui.add(
                    egui::DragValue::new(&mut v.lo)
                        .speed(0.005)
                        .range(0.0..=5.0)
                        .prefix("from "),
                );
                ui.add(
                    egui::DragValue::new(&mut v.hi)
                        .speed(0.005)
                        .range(0.0..=5.0)
                        .prefix("to "),
                );
                ui.add(
                    egui::DragValue::new(&mut v.count)
                        .range(1..=101)
                        .suffix(" values"),
                );
                ui.label("m");
                ui.end_row();
            }
        });
        ui.horizontal_wrapped(|ui| {
            ui.label("workspace grid");
            let kind = app.derived.shown().kind();
            let task = kind.task();
            if setup.grid.len() < task.len() {
                setup.grid.resize(task.len(), 1);
            }
            for (n, t) in setup.grid.iter_mut().zip(task.iter()) {
                let r = ui.add(
                    egui::DragValue::new(n)
                        .range(1..=41)
                        .prefix(format!("{} ", t.name)),
                );
                crate::app::a11y::name(ui.ctx(), &r, &format!("grid count along {}", t.name), None);
            }
        });
    });
    // The job (whose design carries a file's whole text) is made only
    // when it runs, not in every frame the window shows.
    let cells = setup.vary[0].count.saturating_mul(setup.vary[1].count);
    let n_task = app.derived.shown().kind().task().len();
    let poses = setup
        .grid_for(n_task)
        .iter()
        .fold(cells, |a, &n| a.saturating_mul(n));
    ui.horizontal(|ui| {
        if running {
            if ui.button("Cancel").clicked() {
                app.atlas.cancel();
            }
        } else {
            let run = ui.button("Run atlas");
            app.runtime
                .harness
                .landmarks
                .insert("atlas run".into(), run.rect);
            if run.clicked() {
                let ctx = ui.ctx().clone();
                let job = app.state.atlas.job(&app.state.settings);
                if let Err(e) = app.atlas.start(&ctx, job) {
                    app.atlas.status = AtlasStatus::Failed(e);
                }
            }
        }
        let total = if app.atlas.cells.is_empty() {
            cells
        } else {
            app.atlas.cells.len()
        };
        #[allow(clippy::cast_precision_loss)]
        let f = app.atlas.done as f32 / total.max(1) as f32;
        ui.add(
            egui::ProgressBar::new(f)
                .desired_width(160.0)
                .text(format!("{}/{total} designs", app.atlas.done)),
        );
        ui.label(match &app.atlas.status {
            AtlasStatus::Idle => format!("{poses} pose evaluations"),
            AtlasStatus::Running => match app.atlas.workers() {
                0 | 1 => "running in the background worker".to_owned(),
                n => format!("running in {n} background workers"),
            },
            AtlasStatus::Finished(ms) => format!("done in {} s", num(ms / 1e3)),
            AtlasStatus::Cancelled => "cancelled".to_owned(),
            AtlasStatus::Failed(e) => format!("⚠ {e}"),
        });
    });
    ui.horizontal(|ui| {
        let label = ui.label("show");
        egui::ComboBox::from_id_salt("atlas-merit")
            .selected_text(app.state.atlas.merit.label())
            .show_ui(ui, |ui| {
                for m in Merit::ALL {
                    ui.selectable_value(&mut app.state.atlas.merit, m, m.label());
                }
            })
            .response
            .labelled_by(label.id);
        ui.checkbox(&mut app.state.atlas.log_colour, "log colour scale");
    });
    let Some(job) = app.atlas.job.clone() else {
        ui.weak("Run the atlas to see its map.");
        return;
    };
    let merit = app.state.atlas.merit;
    let log = app.state.atlas.log_colour;
    let key = (app.atlas.revision, merit, log);
    let [n0, n1] = [job.vary[0].count, job.vary[1].count];
    if !app.derived.atlas_map.holds(&key) {
        let image = heat_image(n0, n1, &app.atlas.values(merit, log));
        show_heat(
            &mut app.derived.atlas_map,
            ui.ctx(),
            "atlas-map",
            key,
            image,
        );
    }
    let Some(t) = app.derived.atlas_map.get() else {
        return;
    };
    let (tex, (lo, hi)) = (t.texture.id(), t.range);
    if lo.is_finite() {
        let (lo, hi) = if log { (lo.exp(), hi.exp()) } else { (lo, hi) };
        ui.label(format!(
            "{}: {} … {} (dark to bright{})",
            merit.label(),
            num(lo),
            num(hi),
            if log { ", logarithmic" } else { "" }
        ));
    }
    let span = |v: &Vary| {
        #[allow(clippy::cast_precision_loss)]
        let h = if v.count > 1 {
            (v.hi - v.lo) / (v.count - 1) as f64
        } else {
            0.01
        };
        (v.lo - 0.5 * h, v.hi + 0.5 * h, h)
    };
    let (x0, x1, hx) = span(&job.vary[0]);
    let (y0, y1, hy) = span(&job.vary[1]);
    let best = app.atlas.best;
    let plot = egui_plot::Plot::new("atlas-plot")
        .custom_x_axes(vec![crate::app::fill::x_axis(format!(
            "{} / m",
            job.vary[0].name
        ))])
        .custom_y_axes(vec![crate::app::fill::y_axis(format!(
            "{} / m",
            job.vary[1].name
        ))])
        .allow_scroll(false)
        .allow_drag(false)
        .height(360.0)
        .width(520.0)
        .x_grid_spacer(crate::app::fill::nice_grid)
        .y_grid_spacer(crate::app::fill::nice_grid)
        .show(ui, |p| {
            #[allow(clippy::cast_possible_truncation)]
            let size = egui::vec2((x1 - x0).abs() as f32, (y1 - y0).abs() as f32);
            p.image(egui_plot::PlotImage::new(
                "atlas",
                tex,
                egui_plot::PlotPoint::new(0.5 * (x0 + x1), 0.5 * (y0 + y1)),
                size,
            ));
            if let Some(b) = best
                && let Some(Some(c)) = app.atlas.cells.get(b)
            {
                p.points(
                    egui_plot::Points::new("best", vec![[c.values[0], c.values[1]]])
                        .radius(5.0)
                        .shape(egui_plot::MarkerShape::Diamond)
                        .color(egui::Color32::WHITE),
                );
            }
            let cur = |name: &str| app.state.settings.param(name);
            if let (Some(a), Some(b)) = (cur(&job.vary[0].name), cur(&job.vary[1].name)) {
                p.points(
                    egui_plot::Points::new("current design", vec![[a, b]])
                        .radius(4.0)
                        .color(egui::Color32::RED),
                );
            }
        });
    app.runtime
        .harness
        .landmarks
        .insert("atlas map".into(), plot.response.rect);
    // The cell under the pointer: its numbers; a click loads it.
    let hovered = plot.response.hover_pos().and_then(|pos| {
        let v = plot.transform.value_from_position(pos);
        let ix = ((v.x - x0) / hx).floor();
        let iy = ((v.y - y0) / hy).floor();
        #[allow(clippy::cast_precision_loss)]
        let inside = ix >= 0.0 && iy >= 0.0 && ix < n0 as f64 && iy < n1 as f64;
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        inside.then(|| ix as usize + iy as usize * n0)
    });
    if let Some(i) = hovered
        && let Some(Some(c)) = app.atlas.cells.get(i)
    {
        let text = cell_text(&job, c);
        plot.response
            .clone()
            .on_hover_text(format!("{text}\nclick: load this design"));
        if plot.response.clicked()
            && let Some(d) = design(&job, c)
        {
            load(&mut app.state.settings, &d);
        }
    }
    if let Some(b) = best
        && let Some(Some(c)) = app.atlas.cells.get(b)
    {
        ui.horizontal(|ui| {
            ui.label(format!(
                "best GMI: {} = {}, {} = {}: {}",
                job.vary[0].name,
                num(c.values[0]),
                job.vary[1].name,
                num(c.values[1]),
                c.gmi.map_or_else(String::new, num)
            ));
            if ui.button("load it").clicked()
                && let Some(d) = design(&job, c)
            {
                load(&mut app.state.settings, &d);
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::worker_client::InlineBackend;

    /// A small atlas runs through the worker protocol to the end, and its
    /// cells are those of the direct computation, to the last bit, in one
    /// backend and shared among four (the browser's pool of Web Workers).
    #[test]
    fn the_window_s_run_fills_every_cell_as_the_direct_run() {
        let ctx = egui::Context::default();
        let mut setup = AtlasSetup::default();
        setup.vary[0].count = 3;
        setup.vary[1].count = 2;
        setup.grid = vec![3, 3, 3];
        let s = Settings::default();
        let job = setup.job(&s);
        let direct = job
            .run(&std::sync::atomic::AtomicBool::new(false), &|_, _| {})
            .unwrap()
            .unwrap();
        for workers in [1, 4] {
            let mut run = AtlasRun::default();
            {
                let mut client = run.client.borrow_mut();
                client.set_factory(|_| {
                    Box::new(InlineBackend::new(web_time::Duration::from_millis(50)))
                });
                client.set_parallelism(workers);
            }
            run.start(&ctx, job.clone()).unwrap();
            assert_eq!(run.workers(), workers);
            for _ in 0..200 {
                run.poll();
                if !run.is_running() {
                    break;
                }
            }
            assert!(
                matches!(run.status, AtlasStatus::Finished(_)),
                "{workers} workers: {:?}",
                run.status
            );
            assert_eq!(run.done, direct.cells.len());
            let cells: Vec<Cell> = run.cells.iter().map(|c| c.clone().unwrap()).collect();
            assert_eq!(cells, direct.cells, "{workers} workers");
            assert_eq!(run.best, direct.best, "{workers} workers");
        }
        // A cell's design is the base with its two values.
        let d = design(&job, &direct.cells[5]).unwrap().build().unwrap();
        assert_eq!(
            [d.param("r_b"), d.param("r_a")],
            direct.cells[5].values.map(Some)
        );
        assert!(cell_text(&job, &direct.cells[0]).contains("GMI"));
    }

    #[test]
    fn a_cancel_keeps_the_cells_so_far_and_a_bad_setup_starts_nothing() {
        let ctx = egui::Context::default();
        let mut run = AtlasRun::default();
        run.client
            .borrow_mut()
            .set_factory(|_| Box::new(InlineBackend::new(web_time::Duration::from_millis(1))));
        let mut setup = AtlasSetup::default();
        setup.vary[1].name = "r_b".into();
        assert!(run.start(&ctx, setup.job(&Settings::default())).is_err());
        assert_eq!(run.status, AtlasStatus::Idle);
        let job = AtlasSetup::default().job(&Settings::default());
        run.start(&ctx, job).unwrap();
        run.poll();
        run.cancel();
        run.poll();
        assert_eq!(run.status, AtlasStatus::Cancelled);
        assert!(run.done < run.cells.len());
    }
}
