//! Frame statistics: how long frames take, and how often each 3D view
//! was rendered (an idle frame renders none).

use web_time::Instant;

/// Median CPU time of recent frames.
#[derive(Clone, Debug, Default)]
pub struct FrameStats {
    recent: Vec<f64>,
    render: Vec<f64>,
    frames: u64,
    pub(super) render_this_frame: f64,
    submit: Vec<f64>,
    interval: Vec<f64>,
    last_start: Option<Instant>,
    renders: [u64; 2],
}

impl FrameStats {
    /// A frame starts: the interval since the last one.
    pub(super) fn start(&mut self, now: Instant) {
        if let Some(last) = self.last_start.replace(now) {
            if self.interval.len() == 120 {
                self.interval.remove(0);
            }
            self.interval.push((now - last).as_secs_f64() * 1e3);
        }
    }

    /// Median wall time between frames, ms (includes waiting for events
    /// or the display).
    pub fn median_interval_ms(&self) -> Option<f64> {
        Self::median(&self.interval)
    }

    pub(super) fn push(&mut self, ms: f64, submit_ms: f64) {
        if self.recent.len() == 120 {
            self.recent.remove(0);
            self.render.remove(0);
            self.submit.remove(0);
        }
        self.submit.push(submit_ms);
        self.recent.push(ms);
        self.render.push(self.render_this_frame);
        self.render_this_frame = 0.0;
        self.frames += 1;
    }

    fn median(v: &[f64]) -> Option<f64> {
        if v.is_empty() {
            return None;
        }
        let mut v = v.to_vec();
        v.sort_by(f64::total_cmp);
        Some(v[v.len() / 2])
    }

    /// Median CPU time of the last (up to) 120 frames' `ui` calls, ms.
    pub fn median_ms(&self) -> Option<f64> {
        Self::median(&self.recent)
    }

    /// Median of the part spent encoding and submitting the 3D views, ms
    /// (with a software rasteriser this includes its wait).
    pub fn median_render_ms(&self) -> Option<f64> {
        Self::median(&self.render)
    }

    /// Median of the part spent in `queue.submit`, ms (the software
    /// rasteriser's work on a machine without a GPU).
    pub fn median_submit_ms(&self) -> Option<f64> {
        Self::median(&self.submit)
    }

    /// Median CPU time of the app's own work (all but `queue.submit`), ms.
    pub fn median_app_ms(&self) -> Option<f64> {
        let v: Vec<f64> = self
            .recent
            .iter()
            .zip(&self.submit)
            .map(|(a, b)| a - b)
            .collect();
        Self::median(&v)
    }

    /// Frames drawn so far.
    pub fn frames(&self) -> u64 {
        self.frames
    }

    /// A 3D view was rendered (`0`: robot, `1`: velocity).
    pub(super) fn rendered(&mut self, view: usize) {
        if let Some(n) = self.renders.get_mut(view) {
            *n += 1;
        }
    }

    /// How often each 3D view (robot, velocity) has been rendered.
    pub fn renders(&self) -> [u64; 2] {
        self.renders
    }
}
