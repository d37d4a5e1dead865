//! The Explore mode's panels: the controls on the left (robot, pose,
//! limits, geometry, presets, the velocity view's toggles), the readouts on
//! the right, the plots along the bottom (paper Fig. 4–5).

mod controls;
pub(crate) mod pick;
mod plots;
mod readouts;

pub(crate) use controls::controls;
pub(crate) use pick::{PickTarget, Pinned};
pub(crate) use plots::{MapTexture, plots};
pub(crate) use readouts::{readouts, vertex_text};
