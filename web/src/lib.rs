//! Browser entry point of manipulab: starts the app on the page's canvas
//! (`#manipulab_canvas`), with eframe's wgpu renderer (WebGPU where the
//! browser has it, WebGL2 otherwise). Built by `scripts/web-build`.

#[cfg(target_arch = "wasm32")]
mod entry {
    use wasm_bindgen::JsCast as _;
    use wasm_bindgen::prelude::wasm_bindgen;

    fn show_status(document: &web_sys::Document, text: &str) {
        if let Some(el) = document.get_element_by_id("status") {
            el.set_inner_html(text);
        }
    }

    /// Runs when the module loads.
    #[wasm_bindgen(start)]
    pub fn start() {
        eframe::WebLogger::init(log::LevelFilter::Warn).ok();
        wasm_bindgen_futures::spawn_local(async {
            let Some(document) = web_sys::window().and_then(|w| w.document()) else {
                return;
            };
            let Some(canvas) = document
                .get_element_by_id("manipulab_canvas")
                .and_then(|e| e.dyn_into::<web_sys::HtmlCanvasElement>().ok())
            else {
                log::error!("manipulab: no <canvas id=\"manipulab_canvas\"> on the page");
                return;
            };
            let started = eframe::WebRunner::new()
                .start(
                    canvas,
                    eframe::WebOptions::default(),
                    Box::new(|cc| Ok(Box::new(manipulab::app::ManipulabApp::new(cc)))),
                )
                .await;
            match started {
                Ok(()) => {
                    if let Some(el) = document.get_element_by_id("status") {
                        el.remove();
                    }
                }
                Err(e) => {
                    show_status(&document, "manipulab could not start: see the console.");
                    log::error!("manipulab: failed to start: {e:?}");
                }
            }
        });
    }
}
