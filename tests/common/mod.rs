//! The harness that the UI tests (`app.rs`) and the render tests
//! (`render.rs`) build the app in.

use egui_kittest::{Harness, HarnessBuilder};
use manipulab::app::{ManipulabApp, install_fonts};

/// `app` as its whole window in `builder`'s harness, with its fonts, its 3D
/// views drawn with `rs` when there is one.
///
/// kittest hands a state closure a `Ui` inside an 8-point margin; the app
/// gets a child of it that spans the screen, which is the root `Ui` eframe
/// gives it, so the tests lay out what a user sees.
pub fn build(
    builder: HarnessBuilder<ManipulabApp>,
    app: ManipulabApp,
    rs: Option<egui_wgpu::RenderState>,
) -> Harness<'static, ManipulabApp> {
    builder.with_context_setup(install_fonts).build_ui_state(
        move |ui, app: &mut ManipulabApp| {
            let screen = ui.ctx().content_rect();
            let mut root = ui.new_child(egui::UiBuilder::new().max_rect(screen));
            app.show(&mut root, rs.as_ref());
        },
        app,
    )
}
