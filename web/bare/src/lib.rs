//! A bare eframe page: a heading, a slider and a label in egui's central
//! panel, with the app's two text fonts, on the same eframe, egui and wgpu
//! as the app's web bundle. `scripts/web-build` builds it beside the app
//! (target/web-bare, a WebGPU build and a WebGL2 one in `gl/`) and the
//! browser test loads it the way it loads the app, so that the app's load
//! time is measured beside what eframe alone costs (docs/WEB.md, *Load
//! time*). Natively the crate is empty.
#![cfg(target_arch = "wasm32")]

/// The page's app: what a first frame of eframe draws, and no more.
#[derive(Default)]
pub struct Bare {
    /// Frames drawn, for the page (`frames()`).
    pub frames: u32,
    /// The slider's value.
    pub value: f64,
}

impl Bare {
    /// The app's two text fonts (its `install_fonts` adds them the same
    /// way), so that the bare page shapes and rasterises the same glyphs.
    pub fn install_fonts(ctx: &eframe::egui::Context) {
        use eframe::egui::{FontData, FontDefinitions, FontFamily};
        let mut fonts = FontDefinitions::empty();
        for (name, bytes, family) in [
            (
                "ubuntu",
                &include_bytes!("../../../assets/fonts/Ubuntu-Light-subset.ttf")[..],
                FontFamily::Proportional,
            ),
            (
                "hack",
                &include_bytes!("../../../assets/fonts/Hack-Regular-subset.ttf")[..],
                FontFamily::Monospace,
            ),
        ] {
            fonts.font_data.insert(
                name.into(),
                std::sync::Arc::new(FontData::from_static(bytes)),
            );
            fonts.families.entry(family).or_default().push(name.into());
        }
        ctx.set_fonts(fonts);
    }
}

impl eframe::App for Bare {
    fn ui(&mut self, ui: &mut eframe::egui::Ui, _frame: &mut eframe::Frame) {
        self.frames = self.frames.saturating_add(1);
        eframe::egui::CentralPanel::default().show(ui, |ui| {
            ui.heading("bare eframe");
            ui.add(eframe::egui::Slider::new(&mut self.value, 0.0..=1.0).text("z"));
            ui.label(format!("frame {}", self.frames));
        });
    }
}

mod web {
    use std::cell::Cell;

    use wasm_bindgen::JsCast as _;
    use wasm_bindgen::prelude::wasm_bindgen;

    thread_local! {
        static FRAMES: Cell<u32> = const { Cell::new(0) };
    }

    /// The frames drawn so far (0 until the first), for the page.
    #[wasm_bindgen]
    pub fn frames() -> u32 {
        FRAMES.with(Cell::get)
    }

    /// Counts its frames into `FRAMES`.
    struct Counted(super::Bare);

    impl eframe::App for Counted {
        fn ui(&mut self, ui: &mut eframe::egui::Ui, frame: &mut eframe::Frame) {
            self.0.ui(ui, frame);
            FRAMES.with(|f| f.set(self.0.frames));
        }
    }

    #[wasm_bindgen(start)]
    pub fn start() {
        let Some(document) = web_sys::window().and_then(|w| w.document()) else {
            return;
        };
        wasm_bindgen_futures::spawn_local(async move {
            let Some(canvas) = document
                .get_element_by_id("bare_canvas")
                .and_then(|e| e.dyn_into::<web_sys::HtmlCanvasElement>().ok())
            else {
                return;
            };
            let started = eframe::WebRunner::new()
                .start(
                    canvas,
                    eframe::WebOptions::default(),
                    Box::new(|cc| {
                        super::Bare::install_fonts(&cc.egui_ctx);
                        Ok(Box::new(Counted(super::Bare::default())))
                    }),
                )
                .await;
            if let Err(e) = started {
                log::error!("bare eframe: failed to start: {e:?}");
            }
        });
    }
}
