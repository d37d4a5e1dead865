//! The planning mode: the PU-3RPR's optimal trajectory (paper sec. 6–8.3)
//! planned by DP and GA-DP in a background worker, with live plots, the
//! robot playing the best path back, and export.
//!
//! The runs start through the app's worker client
//! ([`crate::app::worker_client`]), which speaks [`crate::worker`]'s
//! protocol to a thread natively and a Web Worker in the browser.
//!
//! * `run`: the runtime of planning — the run's curves, plans, playback;
//! * `panel`: the left and right panels (setup, status, results);
//! * `plots`: the five plots along the bottom.

mod panel;
mod plots;
mod run;

/// The built-in Plan mode plans (sec. 8.3's PU-3RPR): its own robot,
/// whatever Explore shows.
pub const ROBOT: &str = "pu3rpr";

pub use panel::status_text;
pub(crate) use panel::{controls, readouts};
pub(crate) use plots::plots;
pub use run::{
    CURVE_POINTS, Curve, Planning, Playback, Run, Status, StopTrace, method_name, pose_at, robot_of,
};
