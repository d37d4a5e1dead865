//! The baseline for the app's frame-interval figures: a bare eframe window
//! built from the project's own dependencies and options (wgpu, the same
//! window size, no vsync while measuring, continuous repaint), showing one
//! label. `MANIPULAB_EXIT_AFTER_FRAMES=N` closes it after N frames and
//! prints the median interval between frames, in the same words as the app.
//!
//! ```sh
//! Xvfb :97 -screen 0 1280x800x24 -nolisten tcp &
//! DISPLAY=:97 MANIPULAB_EXIT_AFTER_FRAMES=300 cargo run --release --example bare_window
//! DISPLAY=:97 MANIPULAB_EXIT_AFTER_FRAMES=300 cargo run --release
//! ```
//! The ratio of the two medians is what the README reports per mode.

#[cfg(not(target_arch = "wasm32"))]
fn main() -> eframe::Result {
    let exit_after: Option<u64> = std::env::var("MANIPULAB_EXIT_AFTER_FRAMES")
        .ok()
        .and_then(|v| v.parse().ok());
    let panel = std::env::var_os("BARE_PANEL").is_some();
    let mut options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("bare window")
            .with_inner_size([1280.0, 800.0]),
        ..Default::default()
    };
    options.wgpu_options.surface.present_mode = egui_wgpu::wgpu::PresentMode::AutoNoVsync;
    eframe::run_native(
        "bare window",
        options,
        Box::new(move |_| {
            Ok(Box::new(Bare {
                exit_after,
                intervals: Vec::new(),
                last: None,
                frames: 0,
                panel,
            }))
        }),
    )
}

#[cfg(not(target_arch = "wasm32"))]
struct Bare {
    exit_after: Option<u64>,
    intervals: Vec<f64>,
    last: Option<std::time::Instant>,
    frames: u64,
    panel: bool,
}

#[cfg(not(target_arch = "wasm32"))]
impl eframe::App for Bare {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let now = std::time::Instant::now();
        if let Some(last) = self.last.replace(now) {
            self.intervals.push((now - last).as_secs_f64() * 1e3);
        }
        self.frames += 1;
        if self.panel {
            egui::CentralPanel::default().show(ui, |ui| {
                ui.label(format!("frame {}", self.frames));
            });
        } else {
            ui.label(format!("frame {}", self.frames));
        }
        ui.ctx().request_repaint();
        if self.exit_after.is_some_and(|n| self.frames == n) {
            let mut v = self.intervals.clone();
            v.sort_by(f64::total_cmp);
            let median = v.get(v.len() / 2).copied().unwrap_or(0.0);
            println!(
                "bare window: {} frames; median per frame: {median:.2} ms between frames",
                self.frames
            );
            ui.ctx().send_viewport_cmd(egui::ViewportCommand::Close);
        }
    }
}

#[cfg(target_arch = "wasm32")]
fn main() {}
