//! The planning mode: the PU-3RPR's optimal trajectory (paper sec. 6–8.3)
//! planned by DP and GA-DP in a background worker, with live plots, the
//! robot playing the best path back, and export.
//!
//! The worker speaks [`crate::worker`]'s protocol. Natively it is
//! a named thread; in the browser the web crate plugs in a Web Worker
//! through [`PlannerBackend`]. [`InlineBackend`] (time-sliced steps inside
//! the frame) is the fallback where neither exists.
//!
//! * `backend`: where requests go (a thread, a Web Worker, in-frame steps);
//! * `run`: the runtime of planning — the run's curves, plans, playback;
//! * `panel`: the left and right panels (setup, status, results);
//! * `plots`: the five plots along the bottom.

mod backend;
mod panel;
mod plots;
mod run;

pub use backend::{InlineBackend, PlannerBackend, default_backend};
pub use panel::status_text;
pub(crate) use panel::{controls, readouts};
pub(crate) use plots::plots;
pub use run::{
    CURVE_POINTS, Curve, Planning, Playback, Run, Status, StopTrace, method_name, pose_at, robot_of,
};
