//! Pictures of the window: a 3D view's PNG export, and the whole window
//! before the app closes itself after a set number of frames
//! (`MANIPULAB_EXIT_AFTER_FRAMES`, `MANIPULAB_SCREENSHOT`; CI and the
//! figures in docs/images/ use them).

use std::sync::{Arc, Mutex};

use web_time::Duration;

use super::{ManipulabApp, View};

/// What a screenshot is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Capture {
    /// A 3D view's PNG export (the frame cropped to the view).
    View(View),
    /// The whole window, saved at exit (`MANIPULAB_SCREENSHOT`).
    Window,
}

/// A screenshot that has arrived, with what it was taken for.
type Shot = Arc<Mutex<Option<(Capture, Arc<egui::ColorImage>)>>>;

/// Screenshots asked for and not yet saved.
#[derive(Default)]
pub(super) struct Captures {
    shot: Shot,
    /// When the last one was asked for (egui time, s).
    requested: Option<f64>,
}

/// Closing after a number of frames, to measure (native only).
#[derive(Default)]
pub(super) struct ExitPlan {
    after: Option<u64>,
    /// Save the window as this PNG first.
    screenshot: Option<std::path::PathBuf>,
    /// The closing line is printed and the window asked to close.
    announced: bool,
}

impl ExitPlan {
    pub(super) fn from_env() -> Self {
        let after = exit_after_from_env();
        #[cfg(not(target_arch = "wasm32"))]
        let screenshot = after
            .and_then(|_| std::env::var_os("MANIPULAB_SCREENSHOT"))
            .map(Into::into);
        #[cfg(target_arch = "wasm32")]
        let screenshot = None;
        Self {
            after,
            screenshot,
            announced: false,
        }
    }
}

/// `MANIPULAB_EXIT_AFTER_FRAMES` (native only).
pub(super) fn exit_after_from_env() -> Option<u64> {
    #[cfg(not(target_arch = "wasm32"))]
    {
        std::env::var("MANIPULAB_EXIT_AFTER_FRAMES")
            .ok()
            .and_then(|v| v.parse().ok())
    }
    #[cfg(target_arch = "wasm32")]
    {
        None
    }
}

impl ManipulabApp {
    /// Ask for a PNG of a 3D view; it is saved when the frame arrives.
    pub fn request_png(&mut self, ctx: &egui::Context, which: View) {
        self.request_capture(ctx, Capture::View(which));
    }

    fn request_capture(&mut self, ctx: &egui::Context, which: Capture) {
        let slot = Arc::clone(&self.runtime.harness.capture.shot);
        let repaint = ctx.clone();
        ctx.request_screenshot(move |img| {
            if let Ok(mut s) = slot.lock() {
                *s = Some((which, img));
            }
            repaint.request_repaint();
        });
        self.runtime.harness.capture.requested = Some(ctx.input(|i| i.time));
    }

    pub(super) fn take_screenshot(&mut self, ctx: &egui::Context) {
        let rt = &mut self.runtime;
        let arrived = rt
            .harness
            .capture
            .shot
            .lock()
            .ok()
            .and_then(|mut s| s.take());
        let Some((which, img)) = arrived else {
            // Keep frames coming while the picture is on its way (reading
            // it back may need a few); give up after 10 s with a message.
            if let Some(t0) = rt.harness.capture.requested {
                if ctx.input(|i| i.time) - t0 > 10.0 {
                    rt.harness.capture.requested = None;
                    rt.harness.exit.screenshot = None;
                    rt.share.export_message =
                        Some("⚠ the screenshot for the PNG did not arrive".into());
                } else {
                    ctx.request_repaint_after(Duration::from_millis(50));
                }
            }
            return;
        };
        rt.harness.capture.requested = None;
        let which = match which {
            Capture::View(v) => v,
            Capture::Window => {
                let Some(path) = rt.harness.exit.screenshot.take() else {
                    return;
                };
                let outcome = write_png(&path, &img);
                rt.share.export_message = Some(outcome.unwrap_or_else(|e| format!("⚠ {e}")));
                return;
            }
        };
        let Some(rect) = rt.layout.view_rects[which as usize] else {
            return;
        };
        // The screenshot is in pixels; the rect in points.
        #[allow(clippy::cast_precision_loss)]
        let ppp = img.size[0] as f32 / rt.layout.screen_width.max(1.0);
        #[allow(clippy::cast_precision_loss)]
        let bounds = egui::Rect::from_min_size(
            egui::Pos2::ZERO,
            egui::vec2(img.size[0] as f32, img.size[1] as f32) / ppp,
        );
        let rect = rect.intersect(bounds);
        let outcome = if rect.is_positive() {
            rt.share
                .host
                .save_png(which.file_name(), &img.region(&rect, Some(ppp)))
        } else {
            Err("the view is not on screen".into())
        };
        rt.share.export_message = Some(outcome.unwrap_or_else(|e| format!("⚠ {e}")));
    }

    /// `MANIPULAB_EXIT_AFTER_FRAMES`: after that many frames, take the
    /// window's picture if asked, print the frame statistics and close.
    pub(super) fn exit_when_measured(&mut self, ctx: &egui::Context) {
        let Some(n) = self.runtime.harness.exit.after else {
            return;
        };
        ctx.request_repaint();
        if self.runtime.harness.stats.frames() < n || self.runtime.harness.exit.announced {
            return;
        }
        if self.runtime.harness.exit.screenshot.is_some() {
            // Take the picture of the window first; close once it is saved.
            if self.runtime.harness.capture.requested.is_none() {
                self.request_capture(ctx, Capture::Window);
            }
            return;
        }
        self.runtime.harness.exit.announced = true;
        #[cfg(not(target_arch = "wasm32"))]
        {
            if let Some(msg) = &self.runtime.share.export_message {
                println!("manipulab: {msg}");
            }
            if let Some(n) = &self.runtime.presenter.notice {
                println!("manipulab: notice: {n}");
            }
            let s = &self.runtime.harness.stats;
            let [robot, velocity] = s.renders();
            println!(
                "manipulab: {} frames; median per frame: {:.2} ms between frames, {:.2} ms in ui(), of which 3D views {:.2} ms, queue.submit {:.2} ms; app's own CPU time {:.2} ms; 3D renders: robot {robot}, velocity {velocity}; plan: {}; 3D views {}",
                s.frames(),
                s.median_interval_ms().unwrap_or(0.0),
                s.median_ms().unwrap_or(0.0),
                s.median_render_ms().unwrap_or(0.0),
                s.median_submit_ms().unwrap_or(0.0),
                s.median_app_ms().unwrap_or(0.0),
                super::plan::status_text(&self.planning),
                if self.has_gpu() {
                    "rendered with wgpu"
                } else {
                    "not rendered"
                },
            );
        }
        ctx.send_viewport_cmd(egui::ViewportCommand::Close);
    }
}

impl View {
    fn file_name(self) -> &'static str {
        match self {
            Self::Robot => "manipulab-robot-view.png",
            Self::Velocity => "manipulab-velocity-view.png",
        }
    }
}

/// Save a screenshot as a PNG file, through the export's file host.
fn write_png(path: &std::path::Path, img: &egui::ColorImage) -> Result<String, String> {
    #[cfg(not(target_arch = "wasm32"))]
    {
        let dir = path
            .parent()
            .unwrap_or(std::path::Path::new(""))
            .to_path_buf();
        let name = path
            .file_name()
            .and_then(|n| n.to_str())
            .ok_or_else(|| format!("{} is not a file name", path.display()))?;
        super::export::Host::save_png(&super::export::Files { dir }, name, img)
    }
    #[cfg(target_arch = "wasm32")]
    {
        let _ = img;
        Err(format!("cannot write {}: no files here", path.display()))
    }
}
