//! Browser entry point of manipulab: starts the app on the page's canvas
//! (`#manipulab_canvas`), with eframe's wgpu renderer. Built twice by
//! `scripts/web-build`: for WebGPU alone (the bundle's folder; no
//! wgpu-core, wgpu-hal or naga, since the browser takes the WGSL as it is)
//! and, with the `webgl` feature, for WebGL2 as well (`gl/`), which
//! index.html loads where the browser gives no WebGPU adapter.
//!
//! Beside the app it provides what only a browser has:
//! * the Web Worker for long computations (today: the planner):
//!   `worker.js` (in this build's folder) loads this same module and drives [`TaskWorker`]; the
//!   page talks to it through [`WebWorkerBackend`];
//! * downloads for exports, and the current setup in the URL (`#s=…`), so
//!   a shared link restores it.

#[cfg(target_arch = "wasm32")]
mod entry {
    use std::cell::RefCell;
    use std::rc::Rc;

    use manipulab::app::export::Host;
    use manipulab::app::worker_client::{InlineBackend, WorkerBackend};
    use manipulab::worker::{Event, Request, WorkerCore};
    use wasm_bindgen::JsCast as _;
    use wasm_bindgen::prelude::{Closure, JsValue, wasm_bindgen};
    use web_time::Duration;

    fn show_status(document: &web_sys::Document, text: &str) {
        if let Some(el) = document.get_element_by_id("status") {
            el.set_inner_html(text);
        }
    }

    /// [`WorkerCore`] inside the Web Worker: JSON requests in, JSON arrays
    /// of events out (see `worker.js`).
    #[wasm_bindgen]
    pub struct TaskWorker {
        core: WorkerCore,
    }

    fn events_json(events: &[Event]) -> String {
        serde_json::to_string(events).unwrap_or_else(|_| "[]".into())
    }

    #[wasm_bindgen]
    impl TaskWorker {
        /// An idle worker.
        #[wasm_bindgen(constructor)]
        #[allow(clippy::new_without_default)]
        pub fn new() -> Self {
            Self {
                core: WorkerCore::new(),
            }
        }

        /// Act on one request (JSON); the events it causes (JSON array).
        pub fn handle(&mut self, request: &str) -> String {
            match serde_json::from_str::<Request>(request) {
                Ok(r) => events_json(&self.core.handle(r)),
                Err(e) => {
                    log::error!("manipulab worker: bad request {request:?}: {e}");
                    "[]".into()
                }
            }
        }

        /// Work for up to `ms` milliseconds; the events (JSON array).
        pub fn pump(&mut self, ms: f64) -> String {
            events_json(&self.core.pump(Duration::from_secs_f64(ms.max(0.0) / 1e3)))
        }

        /// Whether there is work to do.
        pub fn busy(&self) -> bool {
            self.core.busy()
        }
    }

    type Inbox = Rc<RefCell<Vec<Event>>>;

    /// The page's side of the Web Worker. If the worker cannot start (an
    /// old browser, or the page opened from `file://`), it falls back to
    /// in-frame steps and says so. If the worker's module traps (a panic in
    /// a solver aborts it: wasm has no unwinding), the running task is
    /// reported as failed and a fresh worker takes the next one; the job
    /// that crashed is not replayed.
    pub struct WebWorkerBackend {
        worker: Option<web_sys::Worker>,
        inbox: Inbox,
        failed: Rc<RefCell<Option<String>>>,
        crashed: Rc<RefCell<Option<String>>>,
        restarts: u32,
        fallback: Option<InlineBackend>,
        last_start: Option<Request>,
        _on_message: Option<Closure<dyn FnMut(web_sys::MessageEvent)>>,
        _on_error: Option<Closure<dyn FnMut(web_sys::Event)>>,
    }

    /// Most times a crashed worker is restarted before planning falls back
    /// to in-frame steps (a bounded loop, as every loop here).
    const MAX_RESTARTS: u32 = 20;

    /// The worker's script, in this build's folder of the bundle (relative
    /// to the page, index.html): it loads the module the page runs, which
    /// the browser already holds.
    const WORKER_SCRIPT: &str = if cfg!(feature = "webgl") {
        "./gl/worker.js"
    } else {
        "./worker.js"
    };

    impl WebWorkerBackend {
        /// The page's side of a worker; `worker.js` starts as a module
        /// worker with the first request, not before: two workers loading
        /// the module at start-up would compete with the page for the
        /// first frame. Its messages wake the app through [`wake`] (the
        /// context of the renderer running now: a lost GPU brings a new one).
        pub fn new() -> Self {
            Self {
                worker: None,
                inbox: Rc::default(),
                failed: Rc::default(),
                crashed: Rc::default(),
                restarts: 0,
                fallback: None,
                last_start: None,
                _on_message: None,
                _on_error: None,
            }
        }

        fn spawn(&mut self) {
            let opts = web_sys::WorkerOptions::new();
            opts.set_type(web_sys::WorkerType::Module);
            let worker = match web_sys::Worker::new_with_options(WORKER_SCRIPT, &opts) {
                Ok(w) => w,
                Err(e) => {
                    *self.failed.borrow_mut() = Some(format!("{e:?}"));
                    return;
                }
            };
            let on_message = {
                let (inbox, failed, crashed) = (
                    Rc::clone(&self.inbox),
                    Rc::clone(&self.failed),
                    Rc::clone(&self.crashed),
                );
                Closure::<dyn FnMut(_)>::new(move |e: web_sys::MessageEvent| {
                    let Some(text) = e.data().as_string() else {
                        return;
                    };
                    match serde_json::from_str::<Vec<Event>>(&text) {
                        Ok(ev) => {
                            // Progress alone: one frame for the messages of
                            // the next WORKER_FRAME, not one each; an end, a
                            // start or a failure at once.
                            let progress = ev.iter().all(|e| {
                                matches!(e, Event::Progress { .. } | Event::AtlasProgress { .. })
                            });
                            inbox.borrow_mut().extend(ev);
                            wake_after(if progress {
                                WORKER_FRAME
                            } else {
                                Duration::ZERO
                            });
                            return;
                        }
                        Err(_) => {
                            let v: serde_json::Value =
                                serde_json::from_str(&text).unwrap_or_default();
                            if let Some(why) = v.get("worker_panic").and_then(|w| w.as_str()) {
                                *crashed.borrow_mut() = Some(why.to_owned());
                            } else {
                                *failed.borrow_mut() = Some(text);
                            }
                        }
                    }
                    wake();
                })
            };
            let on_error = {
                let failed = Rc::clone(&self.failed);
                // A script that fails to load raises a plain Event, not an
                // ErrorEvent.
                Closure::<dyn FnMut(_)>::new(move |e: web_sys::Event| {
                    let why = e.dyn_ref::<web_sys::ErrorEvent>().map_or_else(
                        || "worker.js failed to load".to_owned(),
                        web_sys::ErrorEvent::message,
                    );
                    *failed.borrow_mut() = Some(why);
                    wake();
                })
            };
            worker.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
            worker.set_onerror(Some(on_error.as_ref().unchecked_ref()));
            self.worker = Some(worker);
            self._on_message = Some(on_message);
            self._on_error = Some(on_error);
        }

        /// A crashed worker: the running task's failure, and a new worker.
        fn recover(&mut self) -> Vec<Event> {
            let Some(why) = self.crashed.borrow_mut().take() else {
                return Vec::new();
            };
            log::error!("manipulab: the planner's Web Worker crashed ({why}); restarting it");
            if let Some(w) = self.worker.take() {
                w.terminate();
            }
            let mut out = Vec::new();
            if let Some(Request::Start(task)) = self.last_start.take() {
                let id = task.id();
                out.push(Event::Failed {
                    id,
                    method: None,
                    error: format!(
                        "internal error: the solver crashed in the Web Worker ({why}); the task was stopped, a new worker takes the next one"
                    ),
                });
                out.push(Event::Done { id });
            }
            self.restarts += 1;
            if self.restarts > MAX_RESTARTS {
                *self.failed.borrow_mut() = Some(format!("crashed {} times", self.restarts));
            } else {
                self.spawn();
            }
            out
        }

        fn fall_back(&mut self) {
            if self.fallback.is_some() {
                return;
            }
            let Some(reason) = self.failed.borrow().clone() else {
                return;
            };
            log::error!("manipulab: the planner's Web Worker failed ({reason}); planning in-frame");
            if let Some(w) = self.worker.take() {
                w.terminate();
            }
            let mut inline = InlineBackend::new(Duration::from_millis(6));
            if let Some(r) = self.last_start.take() {
                inline.send(r);
            }
            self.fallback = Some(inline);
        }
    }

    impl WorkerBackend for WebWorkerBackend {
        fn send(&mut self, request: Request) {
            if self.worker.is_none() && self.failed.borrow().is_none() && self.fallback.is_none() {
                self.spawn();
            }
            self.fall_back();
            if let Some(f) = self.fallback.as_mut() {
                f.send(request);
                return;
            }
            match &request {
                Request::Start(_) => self.last_start = Some(request.clone()),
                // A stopped job is not replayed by the fallback.
                Request::Stop => self.last_start = None,
                Request::Pause | Request::Resume | Request::InjectFault { .. } => {}
            }
            if let (Some(w), Ok(text)) = (&self.worker, serde_json::to_string(&request))
                && let Err(e) = w.post_message(&JsValue::from_str(&text))
            {
                *self.failed.borrow_mut() = Some(format!("{e:?}"));
            }
        }

        fn poll(&mut self) -> Vec<Event> {
            let mut out = std::mem::take(&mut *self.inbox.borrow_mut());
            out.extend(self.recover());
            self.fall_back();
            if let Some(f) = self.fallback.as_mut() {
                out.extend(f.poll());
            }
            // Forget the job once it has ended (events of older jobs do not
            // count).
            if let Some(Request::Start(task)) = &self.last_start
                && out.iter().any(|e| {
                    e.id() == task.id() && matches!(e, Event::Done { .. } | Event::Stopped { .. })
                })
            {
                self.last_start = None;
            }
            out
        }

        fn name(&self) -> &'static str {
            if self.fallback.is_some() {
                "in-frame steps (the Web Worker failed; see the console)"
            } else {
                "Web Worker"
            }
        }

        fn in_frame(&self) -> bool {
            self.fallback.is_some()
        }
    }

    /// Let the browser download `url` as `name` (a click on an `<a download>`).
    /// The anchor is in the page while it is clicked (some browsers ignore
    /// a detached one).
    fn download(document: &web_sys::Document, url: &str, name: &str) -> Result<String, String> {
        let err = |e: JsValue| format!("cannot download {name}: {e:?}");
        let a: web_sys::HtmlAnchorElement = document
            .create_element("a")
            .map_err(err)?
            .dyn_into()
            .map_err(|_| "not an anchor".to_owned())?;
        a.set_href(url);
        a.set_download(name);
        let body = document.body().ok_or_else(|| "no body".to_owned())?;
        body.append_child(&a).map_err(err)?;
        a.click();
        a.remove();
        Ok(format!("downloaded {name}"))
    }

    /// Downloads, and the setup in the URL.
    struct WebHost;

    impl Host for WebHost {
        fn save(&self, name: &str, mime: &str, bytes: &[u8]) -> Result<String, String> {
            let err = |e: JsValue| format!("cannot download {name}: {e:?}");
            let document = web_sys::window()
                .and_then(|w| w.document())
                .ok_or_else(|| "no document".to_owned())?;
            let parts = js_sys::Array::of1(&js_sys::Uint8Array::from(bytes));
            let opts = web_sys::BlobPropertyBag::new();
            opts.set_type(mime);
            let blob = web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &opts)
                .map_err(err)?;
            let url = web_sys::Url::create_object_url_with_blob(&blob).map_err(err)?;
            let done = download(&document, &url, name);
            // Revoke once the download has started, not at once.
            let revoke = Closure::once_into_js(move || {
                let _ = web_sys::Url::revoke_object_url(&url);
            });
            if let Some(w) = web_sys::window() {
                let _ = w.set_timeout_with_callback_and_timeout_and_arguments_0(
                    revoke.unchecked_ref(),
                    10_000,
                );
            }
            done
        }

        fn save_png(&self, name: &str, image: &eframe::egui::ColorImage) -> Result<String, String> {
            let err = |e: JsValue| format!("cannot save {name}: {e:?}");
            let document = web_sys::window()
                .and_then(|w| w.document())
                .ok_or_else(|| "no document".to_owned())?;
            let [w, h] = image.size;
            let (w, h) = (
                u32::try_from(w).map_err(|e| e.to_string())?,
                u32::try_from(h).map_err(|e| e.to_string())?,
            );
            let canvas: web_sys::HtmlCanvasElement = document
                .create_element("canvas")
                .map_err(err)?
                .dyn_into()
                .map_err(|_| "not a canvas".to_owned())?;
            canvas.set_width(w);
            canvas.set_height(h);
            let ctx: web_sys::CanvasRenderingContext2d = canvas
                .get_context("2d")
                .map_err(err)?
                .ok_or_else(|| "no 2d context".to_owned())?
                .dyn_into()
                .map_err(|_| "not a 2d context".to_owned())?;
            let bytes: Vec<u8> = image
                .pixels
                .iter()
                .flat_map(eframe::egui::Color32::to_array)
                .collect();
            let data = web_sys::ImageData::new_with_u8_clamped_array_and_sh(
                wasm_bindgen::Clamped(&bytes),
                w,
                h,
            )
            .map_err(err)?;
            ctx.put_image_data(&data, 0.0, 0.0).map_err(err)?;
            let url = canvas.to_data_url_with_type("image/png").map_err(err)?;
            download(&document, &url, name)
        }

        fn share_state(&self, link: &str, saved: &str) {
            let Some(w) = web_sys::window() else { return };
            // The page's own persistence: the state a reload (or the next
            // visit) starts from when its link has none. Small: it names
            // the files' texts, which are in localStorage once each
            // (`LocalStore`).
            if !saved.is_empty()
                && let Ok(Some(storage)) = w.local_storage()
            {
                let _ = storage.set_item(manipulab::app::STORAGE_KEY, saved);
            }
            // The link carries the files that fit an address, and names
            // the others (the app says so and offers them).
            let encoded: String = js_sys::encode_uri_component(link).into();
            // Keeps the query: a page opened with `?tour=URL#s=…` shows the
            // setup, not the tour (index.html).
            if let Ok(h) = w.history() {
                let _ =
                    h.replace_state_with_url(&JsValue::NULL, "", Some(&format!("#s={encoded}")));
            }
        }

        fn share_tour_step(&self, step: usize) {
            let Some(w) = web_sys::window() else { return };
            if let Ok(h) = w.history() {
                // Keeps the query: `?tour=URL#tour=N` names a step of that tour.
                let _ =
                    h.replace_state_with_url(&JsValue::NULL, "", Some(&format!("#tour={step}")));
            }
        }

        fn prefers_reduced_motion(&self) -> bool {
            web_sys::window()
                .and_then(|w| {
                    w.match_media("(prefers-reduced-motion: reduce)")
                        .ok()
                        .flatten()
                })
                .is_some_and(|m| m.matches())
        }

        fn has_file_picker(&self) -> bool {
            true
        }

        fn shares_links(&self) -> bool {
            true
        }

        fn open_file_picker(&self) {
            // The page's hidden file input (index.html) reads the file and
            // hands it to `load_mechanism`.
            if let Some(el) = web_sys::window()
                .and_then(|w| w.document())
                .and_then(|d| d.get_element_by_id("mechanism-file"))
                && let Ok(input) = el.dyn_into::<web_sys::HtmlElement>()
            {
                input.click();
            }
        }

        fn toggle_fullscreen(&self, _ctx: &eframe::egui::Context) {
            let Some(d) = web_sys::window().and_then(|w| w.document()) else {
                return;
            };
            if d.fullscreen_element().is_some() {
                d.exit_fullscreen();
            } else if let Some(root) = d.document_element()
                && let Err(e) = root.request_fullscreen()
            {
                log::warn!("manipulab: full screen refused: {e:?}");
            }
        }
    }

    /// The texts of the saved state's mechanism files in the page's
    /// localStorage, one item each (`manipulab-text-<id>`), with an index
    /// of their sizes and last use (`manipulab-texts`), shared by the
    /// page's tabs. The browser's quota (about 5 million characters in
    /// Chromium) bounds it besides the store's own bounds.
    struct LocalStore;

    /// The prefix of a text's item.
    const TEXT_KEY: &str = "manipulab-text-";
    /// The index: a line `<id> <characters> <last use in ms>` per text.
    const INDEX_KEY: &str = "manipulab-texts";

    impl LocalStore {
        fn storage() -> Option<web_sys::Storage> {
            web_sys::window()?.local_storage().ok().flatten()
        }

        /// The index, read within its bounds (a line per text, at most
        /// four times the store's bound of texts).
        fn index() -> Vec<manipulab::app::persist::Stored> {
            let text = Self::storage().and_then(|s| s.get_item(INDEX_KEY).ok().flatten());
            let text = text.filter(|t| t.len() <= 64 * 1024).unwrap_or_default();
            text.lines()
                .filter_map(|l| {
                    let mut w = l.split(' ');
                    let id = w.next()?;
                    let bytes = w.next()?.parse().ok()?;
                    let used = w.next()?.parse().ok()?;
                    manipulab::app::persist::is_id(id).then(|| manipulab::app::persist::Stored {
                        id: id.to_owned(),
                        bytes,
                        used,
                    })
                })
                .take(4 * manipulab::app::persist::MAX_STORED)
                .collect()
        }

        fn write_index(index: &[manipulab::app::persist::Stored]) {
            let text: String = index
                .iter()
                .map(|s| format!("{} {} {}\n", s.id, s.bytes, s.used))
                .collect();
            if let Some(s) = Self::storage() {
                let _ = s.set_item(INDEX_KEY, &text);
            }
        }

        fn now() -> u64 {
            let ms = js_sys::Date::now();
            if ms.is_finite() && ms > 0.0 {
                #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
                let ms = ms as u64;
                ms
            } else {
                0
            }
        }
    }

    impl manipulab::app::persist::TextStore for LocalStore {
        fn place(&self) -> String {
            "this browser's storage".into()
        }

        fn get(&self, id: &str) -> Result<Option<String>, String> {
            if !manipulab::app::persist::is_id(id) {
                return Err("the state names a text by something that is not an id".into());
            }
            let storage = Self::storage().ok_or("this page has no localStorage")?;
            let text = storage
                .get_item(&format!("{TEXT_KEY}{id}"))
                .map_err(|_| "localStorage refused to be read".to_owned())?;
            match text {
                Some(t) if t.len() > manipulab::described::MAX_FILE => Err(format!(
                    "its stored text is {} bytes, at most {}",
                    t.len(),
                    manipulab::described::MAX_FILE
                )),
                t => Ok(t),
            }
        }

        fn has(&self, id: &str) -> bool {
            Self::index().iter().any(|s| s.id == id)
                && Self::storage()
                    .and_then(|s| s.get_item(&format!("{TEXT_KEY}{id}")).ok().flatten())
                    .is_some()
        }

        fn put(&mut self, id: &str, text: &str) -> Result<(), String> {
            let storage = Self::storage().ok_or("this page has no localStorage")?;
            storage
                .set_item(&format!("{TEXT_KEY}{id}"), text)
                .map_err(|_| {
                    "this browser's storage is full (its quota, about 5 million characters in Chromium)"
                        .to_owned()
                })?;
            let mut index = Self::index();
            index.retain(|s| s.id != id);
            index.push(manipulab::app::persist::Stored {
                id: id.to_owned(),
                bytes: text.len() as u64,
                used: Self::now(),
            });
            Self::write_index(&index);
            Ok(())
        }

        fn touch(&mut self, id: &str) {
            let mut index = Self::index();
            if let Some(s) = index.iter_mut().find(|s| s.id == id) {
                s.used = Self::now();
                Self::write_index(&index);
            }
        }

        fn remove(&mut self, id: &str) {
            if let Some(s) = Self::storage() {
                let _ = s.remove_item(&format!("{TEXT_KEY}{id}"));
            }
            let mut index = Self::index();
            let n = index.len();
            index.retain(|s| s.id != id);
            if index.len() != n {
                Self::write_index(&index);
            }
        }

        fn list(&self) -> Vec<manipulab::app::persist::Stored> {
            Self::index()
        }
    }

    /// The saved state in localStorage, or `None`; one that cannot be read
    /// is kept under a key of its own (`manipulab-v2.unreadable-<ms>`, the
    /// newest [`manipulab::app::persist::MAX_ASIDE`]), and the notice says
    /// where.
    fn saved_state_text() -> (Option<String>, Option<String>) {
        let Some(storage) = LocalStore::storage() else {
            return (None, None);
        };
        let key = manipulab::app::STORAGE_KEY;
        let Some(text) = storage.get_item(key).ok().flatten() else {
            return (None, None);
        };
        let Err(why) = manipulab::app::saved_state(&text) else {
            return (Some(text), None);
        };
        let prefix = format!("{key}.unreadable-");
        let aside = format!("{prefix}{}", LocalStore::now());
        let notice = match storage.set_item(&aside, &text) {
            Ok(()) => {
                // The newest few, by their time.
                let n = storage.length().unwrap_or(0);
                let mut kept: Vec<(u64, String)> = (0..n)
                    .filter_map(|i| storage.key(i).ok().flatten())
                    .filter_map(|k| Some((k.strip_prefix(&prefix)?.parse().ok()?, k)))
                    .collect();
                while kept.len() > manipulab::app::persist::MAX_ASIDE {
                    let Some(k) = (0..kept.len()).min_by_key(|&k| kept[k].0) else {
                        break;
                    };
                    let _ = storage.remove_item(&kept.swap_remove(k).1);
                }
                format!(
                    "⚠ the saved state could not be read ({why}); it is kept in this browser's localStorage as {aside}; started from the defaults"
                )
            }
            Err(_) => format!(
                "⚠ the saved state could not be read ({why}) nor kept aside (the browser's storage is full); started from the defaults"
            ),
        };
        (None, Some(notice))
    }

    /// The tour the page's `#tour=N` names (the built-in one), when the
    /// page has no `?tour=URL` (whose tour the page fetches and passes to
    /// [`load_tour`]).
    fn tour_from_url() -> Option<(Result<manipulab::app::tour::Tour, String>, usize)> {
        let location = web_sys::window()?.location();
        let search = location.search().unwrap_or_default();
        // As index.html's URLSearchParams: a `tour` parameter of its own.
        if search
            .trim_start_matches('?')
            .split('&')
            .any(|kv| kv == "tour" || kv.starts_with("tour="))
        {
            return None;
        }
        let step = manipulab::app::tour::step_from_fragment(&location.hash().ok()?)?;
        Some((manipulab::app::tour::builtin(), step - 1))
    }

    /// The page's own background and the GPU line's colours follow the
    /// app's theme (its panels' fill and text), so that a lost canvas,
    /// hidden until the new one is in, does not flash the dark page
    /// behind a light app. Set when the colour changes.
    fn page_background() {
        thread_local! {
            static SHOWN: std::cell::Cell<Option<[u8; 4]>> = const { std::cell::Cell::new(None) };
        }
        let Some((fill, text)) = CONTEXT.with(|c| {
            c.borrow().as_ref().map(|ctx| {
                let v = &ctx.global_style().visuals;
                (v.panel_fill.to_array(), v.text_color().to_array())
            })
        }) else {
            return;
        };
        if SHOWN.with(std::cell::Cell::get) == Some(fill) {
            return;
        }
        let Some(root) = web_sys::window()
            .and_then(|w| w.document())
            .and_then(|d| d.document_element())
        else {
            return;
        };
        let css = |c: [u8; 4]| format!("rgb({}, {}, {})", c[0], c[1], c[2]);
        let style = format!(
            "--manipulab-bg: {}; --manipulab-fg: {}; background: {}",
            css(fill),
            css(text),
            css(fill)
        );
        if root.set_attribute("style", &style).is_ok() {
            SHOWN.with(|s| s.set(Some(fill)));
        }
    }

    /// A fragment that changed while the app runs, followed as a load
    /// follows it: `#s=…` applies the setup (or says why it cannot), and
    /// `#tour=N` goes to step N of the tour that runs (the page's own
    /// `?tour=URL` one, once loaded), else starts the built-in one there.
    fn follow_fragment(app: &mut manipulab::app::ManipulabApp) {
        let Some(hash) = web_sys::window().and_then(|w| w.location().hash().ok()) else {
            return;
        };
        if let Some(state) = manipulab::app::state_from_fragment(&hash) {
            match state {
                // A setup link shows that setup, not a tour's step (as on
                // a load): the tour is left first, so that a step still
                // to be entered does not replace the setup a frame later.
                Ok(p) => {
                    app.leave_tour();
                    app.apply_state(p);
                }
                Err(e) => app.add_notice(&format!(
                    "⚠ the setup in this link could not be used ({e}); the view is unchanged"
                )),
            }
            return;
        }
        let Some(step) = manipulab::app::tour::step_from_fragment(&hash) else {
            return;
        };
        let running = app.tour().map(|(t, _)| t.steps.len());
        match running {
            Some(n) => app.tour_go((step - 1).min(n.saturating_sub(1))),
            None => match tour_from_url() {
                Some((Ok(t), k)) => app.start_tour(t, k),
                Some((Err(e), _)) => app.add_notice(&format!("⚠ {e}")),
                None => {}
            },
        }
    }

    /// The setup in the page's URL, if any (`#s=<JSON, URI-encoded>`), or
    /// why it cannot be used.
    fn state_from_url() -> Option<Result<manipulab::app::State, String>> {
        let hash = web_sys::window()?.location().hash().ok()?;
        manipulab::app::state_from_fragment(&hash)
    }

    thread_local! {
        static STATUS: RefCell<String> = const { RefCell::new(String::new()) };
        /// A script asked since the last frame: the next frame builds the status.
        static WANTED: std::cell::Cell<bool> = const { std::cell::Cell::new(true) };
        /// A fault to inject into the planner on the next frame.
        static FAULT: std::cell::Cell<Option<u32>> = const { std::cell::Cell::new(None) };
        /// A tour the page fetched (`?tour=URL`), or why it could not.
        static TOUR: RefCell<Option<Result<String, String>>> = const { RefCell::new(None) };
        /// Mechanism files the page read (a file picked or dropped, or
        /// `?mechanism=URL`), or why one could not be read.
        static MECHANISMS: RefCell<Vec<Result<(String, String), String>>> = const { RefCell::new(Vec::new()) };
        /// The page's fragment changed since the last frame.
        static HASH_CHANGED: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
        /// The app's context, to ask for that frame.
        static CONTEXT: RefCell<Option<eframe::egui::Context>> = const { RefCell::new(None) };
    }

    /// The running app's status as JSON (see `ManipulabApp::status_json`):
    /// the page exposes it as `window.manipulab_query()` for scripts and
    /// the browser test. Empty until the first frame.
    #[wasm_bindgen]
    pub fn query() -> String {
        // The status is built by the frame after a query, not every frame:
        // this answers with the latest one and asks for the next.
        WANTED.with(|w| w.set(true));
        wake();
        STATUS.with(|s| s.borrow().clone())
    }

    /// For the browser test: make the running plan's step after
    /// `after_steps` more steps panic in the Web Worker
    /// (`window.manipulab_inject_fault(n)`).
    #[wasm_bindgen]
    pub fn inject_fault(after_steps: u32) {
        FAULT.with(|f| f.set(Some(after_steps)));
        wake();
    }

    /// Ask the app for a frame (from outside one: a query, a fetched tour).
    fn wake() {
        wake_after(Duration::ZERO);
    }

    /// Ask the app for a frame within `d` (several asks in that time make
    /// one frame).
    fn wake_after(d: Duration) {
        CONTEXT.with(|c| {
            if let Some(ctx) = c.borrow().as_ref() {
                ctx.request_repaint_after(d);
            }
        });
    }

    /// How long the Web Workers' progress waits for its frame: each frame
    /// costs the page's painting, which on a CPU rasteriser (SwiftShader)
    /// took as much CPU as the workers' own work during an atlas run, at
    /// the twenty frames a second a frame per message gave
    /// (docs/PERFORMANCE.md, *The browser's pool*).
    const WORKER_FRAME: Duration = Duration::from_millis(250);

    /// The text of the tour the page's `?tour=URL` names: the app starts it
    /// on the next frame, at the step of `#tour=N` (else the first).
    #[wasm_bindgen]
    pub fn load_tour(text: String) {
        TOUR.with(|t| *t.borrow_mut() = Some(Ok(text)));
        wake();
    }

    /// A mechanism file the page read (its name and text): the app opens
    /// it on the next frame (docs/MECHANISM-FILES.md).
    #[wasm_bindgen]
    pub fn load_mechanism(name: String, text: String) {
        MECHANISMS.with(|m| m.borrow_mut().push(Ok((name, text))));
        wake();
    }

    /// The page could not read a mechanism file: said in the notice line.
    #[wasm_bindgen]
    pub fn mechanism_failed(why: String) {
        MECHANISMS.with(|m| m.borrow_mut().push(Err(why)));
        wake();
    }

    /// The page's fragment changed (`hashchange`: a step or setup link
    /// opened in the tab that shows the app, or `location.hash` set by a
    /// script): the next frame follows it as a load would. The app's own
    /// rewrites of the fragment (`history.replaceState`) fire no event.
    #[wasm_bindgen]
    pub fn hash_changed() {
        HASH_CHANGED.with(|h| h.set(true));
        wake();
    }

    /// The page could not fetch its `?tour=URL`: said in the notice line.
    #[wasm_bindgen]
    pub fn tour_failed(why: String) {
        TOUR.with(|t| *t.borrow_mut() = Some(Err(why)));
        wake();
    }

    thread_local! {
        /// The actions the page's accessibility mirror asked for since the
        /// last frame (web/a11y.js), for the next frame's input.
        static A11Y_ACTIONS: RefCell<Vec<eframe::egui::Event>> = const { RefCell::new(Vec::new()) };
        /// The last tree handed to the page's mirror, to hand a tree only
        /// when it changed.
        static A11Y_TREE: RefCell<String> = const { RefCell::new(String::new()) };
        /// When the last tree was built.
        static A11Y_AT: std::cell::Cell<Option<web_time::Instant>> = const { std::cell::Cell::new(None) };
    }

    /// How often, at most, the page's mirror gets a new tree without
    /// input (docs/ACCESSIBILITY.md, *What it costs*).
    const MIRROR_EVERY: Duration = Duration::from_millis(100);

    /// An action of assistive technology on the page's mirror of node
    /// `target` (`click`, `focus`, `inc`, `dec`, or `set` to `value`):
    /// the app takes it on the next frame. Unknown targets and actions
    /// are dropped (src/app/a11y.rs, `action_event`).
    #[wasm_bindgen]
    pub fn a11y_action(target: &str, action: &str, value: f64) {
        if let Some(e) = manipulab::app::a11y::action_event(target, action, value) {
            A11Y_ACTIONS.with(|a| {
                let mut a = a.borrow_mut();
                // Bounded: a page that floods actions loses the oldest.
                if a.len() >= 256 {
                    a.remove(0);
                }
                a.push(e);
            });
            wake();
        }
    }

    /// egui's AccessKit tree into the page: the plugin turns AccessKit on,
    /// hands each changed tree to `window.manipulab_a11y` (web/a11y.js)
    /// and feeds the mirror's actions to egui.
    struct DomMirror;

    impl eframe::egui::Plugin for DomMirror {
        fn debug_name(&self) -> &'static str {
            "manipulab DOM mirror"
        }

        fn setup(&mut self, ctx: &eframe::egui::Context) {
            ctx.enable_accesskit();
        }

        fn input_hook(&mut self, ctx: &eframe::egui::Context, input: &mut eframe::egui::RawInput) {
            A11Y_ACTIONS.with(|a| input.events.append(&mut a.borrow_mut()));
            // The tree at most every MIRROR_EVERY, and at once after
            // input (a key, a pointer, an action): a sweep's frames
            // need not rebuild it each (egui builds it only while
            // AccessKit is on). A skipped frame asks for the frame that
            // mirrors its tree.
            let now = web_time::Instant::now();
            let since = A11Y_AT
                .with(std::cell::Cell::get)
                .map(|t| now.duration_since(t));
            // The first frame goes without (its widgets' nodes cost it
            // time the page's first paint waits for): the tree comes with
            // the frame MIRROR_EVERY later.
            let Some(since) = since else {
                A11Y_AT.with(|t| t.set(Some(now)));
                ctx.disable_accesskit();
                ctx.request_repaint_after(MIRROR_EVERY);
                return;
            };
            let due = since >= MIRROR_EVERY || !input.events.is_empty();
            if due {
                ctx.enable_accesskit();
                A11Y_AT.with(|t| t.set(Some(now)));
            } else {
                ctx.disable_accesskit();
                ctx.request_repaint_after(MIRROR_EVERY.saturating_sub(since));
            }
        }

        fn output_hook(
            &mut self,
            ctx: &eframe::egui::Context,
            output: &mut eframe::egui::FullOutput,
        ) {
            let Some(update) = output.platform_output.accesskit_update.take() else {
                return;
            };
            let t0 = now_ms();
            let json = manipulab::app::a11y::tree_json(&update, ctx.zoom_factor());
            startup_mark("a11y tree", t0, now_ms());
            let changed = A11Y_TREE.with(|t| {
                let mut t = t.borrow_mut();
                let changed = *t != json;
                if changed {
                    t.clone_from(&json);
                }
                changed
            });
            if !changed {
                return;
            }
            let Some(window) = web_sys::window() else {
                return;
            };
            if let Ok(f) = js_sys::Reflect::get(&window, &JsValue::from_str("manipulab_a11y"))
                && let Some(f) = f.dyn_ref::<js_sys::Function>()
                && let Err(e) = f.call1(&JsValue::NULL, &JsValue::from_str(&json))
            {
                log::warn!("manipulab: the accessibility mirror failed: {e:?}");
            }
        }
    }

    /// The app, shared with the renderer running it: a renderer that loses
    /// its GPU is dropped and a new one takes up the same app.
    type SharedApp = Rc<RefCell<manipulab::app::ManipulabApp>>;

    /// The app as eframe runs it: a handle on the [`SharedApp`].
    struct Hosted(SharedApp);

    /// Milliseconds since the page's navigation began.
    fn now_ms() -> f64 {
        web_sys::window()
            .and_then(|w| w.performance())
            .map_or(0.0, |p| p.now())
    }

    thread_local! {
        /// What the start cost, for the load-time figures: (what, from, to)
        /// in ms since navigation, the app's creation and its first frames.
        static STARTUP: RefCell<Vec<(&'static str, f64, f64)>> = const { RefCell::new(Vec::new()) };
    }

    /// Note a step of the start, and hand the steps so far to the page
    /// (`window.manipulab_startup`, JSON), up to the first frames.
    fn startup_mark(what: &'static str, from: f64, to: f64) {
        let json = STARTUP.with(|s| {
            let mut s = s.borrow_mut();
            if s.len() >= 24 {
                return None;
            }
            s.push((what, from, to));
            Some(serde_json::to_string(&*s).unwrap_or_default())
        });
        if let (Some(json), Some(w)) = (json, web_sys::window()) {
            let _ = js_sys::Reflect::set(&w, &"manipulab_startup".into(), &json.into());
        }
    }

    impl eframe::App for Hosted {
        fn ui(&mut self, ui: &mut eframe::egui::Ui, frame: &mut eframe::Frame) {
            let t0 = now_ms();
            if let Ok(mut app) = self.0.try_borrow_mut() {
                eframe::App::ui(&mut *app, ui, frame);
            }
            startup_mark("frame", t0, now_ms());
        }

        fn clear_color(&self, visuals: &eframe::egui::Visuals) -> [f32; 4] {
            self.0
                .try_borrow()
                .map_or([0.0; 4], |app| eframe::App::clear_color(&*app, visuals))
        }
    }

    /// Where the page stands with its GPU.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    enum Gpu {
        /// A renderer runs.
        Running,
        /// The GPU went away; waiting for the browser to restore it (or
        /// for the time-out that rebuilds the renderer anyway).
        Lost,
        /// A new renderer is starting.
        Restoring,
    }

    thread_local! {
        static APP: RefCell<Option<SharedApp>> = const { RefCell::new(None) };
        static RUNNER: RefCell<Option<eframe::WebRunner>> = const { RefCell::new(None) };
        static GPU: std::cell::Cell<Gpu> = const { std::cell::Cell::new(Gpu::Running) };
        /// Renderers started since the loss began, for the bound below.
        static ATTEMPTS: std::cell::Cell<u32> = const { std::cell::Cell::new(0) };
        /// The lost canvas had the keyboard focus: the new one takes it.
        static FOCUSED: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
        /// Losses seen since the page loaded: a retry timer set for one
        /// loss does nothing in a later one (it would restore that one
        /// before its wait, while its notice is still to be read).
        static LOSSES: std::cell::Cell<u64> = const { std::cell::Cell::new(0) };
    }

    /// How long the page waits for the browser to restore a lost WebGL
    /// context before it builds a new renderer on a new canvas, ms.
    const RESTORE_WAIT_MS: i32 = 3000;
    /// How long the page waits after a lost WebGPU device before it asks
    /// for a new one, ms.
    const WEBGPU_WAIT_MS: i32 = 250;
    /// New renderers tried for one loss before the page reloads itself
    /// from the saved state.
    const MAX_ATTEMPTS: u32 = 3;

    /// A line over the canvas while the GPU is away (read out by screen
    /// readers: `role="status"`); `None` removes it.
    fn gpu_notice(text: Option<&str>) {
        let Some(document) = web_sys::window().and_then(|w| w.document()) else {
            return;
        };
        let el = document.get_element_by_id("gpu-status");
        match (text, el) {
            (None, Some(el)) => el.remove(),
            (None, None) => {}
            (Some(t), Some(el)) => el.set_text_content(Some(t)),
            (Some(t), None) => {
                if let (Ok(el), Some(body)) = (document.create_element("div"), document.body()) {
                    el.set_id("gpu-status");
                    let _ = el.set_attribute("role", "status");
                    el.set_text_content(Some(t));
                    let _ = body.append_child(&el);
                }
            }
        }
    }

    /// The GPU went away (`webglcontextlost`, or WebGPU's `device.lost`):
    /// stop the renderer before it draws on a dead context, say so, and
    /// come back with the same app on a new canvas: for WebGL when the
    /// browser restores the context or after [`RESTORE_WAIT_MS`], for
    /// WebGPU (which asks for a new device, and has no restore event) after
    /// [`WEBGPU_WAIT_MS`].
    fn gpu_lost(why: &str, wait_ms: i32) {
        if GPU.with(std::cell::Cell::get) != Gpu::Running {
            return;
        }
        GPU.with(|g| g.set(Gpu::Lost));
        let loss = LOSSES.with(|l| {
            l.set(l.get() + 1);
            l.get()
        });
        log::warn!("manipulab: the GPU was lost ({why}); restoring");
        forget_webgpu_device();
        if let Some(runner) = RUNNER.with(|r| r.borrow_mut().take()) {
            runner.destroy();
        }
        // A lost canvas shows the browser's broken-canvas picture: hide it
        // behind the page's own background until the new one is in, which
        // takes over its keyboard focus.
        if let Some(d) = web_sys::window().and_then(|w| w.document())
            && let Some(c) = d.get_element_by_id("manipulab_canvas")
        {
            let focused = d.active_element().is_some_and(|a| a == c);
            FOCUSED.with(|f| f.set(f.get() || focused));
            let _ = c.set_attribute("style", "display: none");
        }
        gpu_notice(Some(&format!(
            "The browser took the GPU away ({why}). Restoring, with the same setup…"
        )));
        let retry = Closure::once_into_js(move || {
            if LOSSES.with(std::cell::Cell::get) == loss {
                restore_gpu();
            }
        });
        if let Some(w) = web_sys::window() {
            let _ = w.set_timeout_with_callback_and_timeout_and_arguments_0(
                retry.unchecked_ref(),
                wait_ms,
            );
        }
    }

    /// The WebGPU device the page's hook holds (index.html) is the lost
    /// one: forget it, so that its end (also when the old renderer drops
    /// it) is not taken for a new loss.
    fn forget_webgpu_device() {
        if let Some(w) = web_sys::window() {
            let _ = js_sys::Reflect::set(&w, &"manipulab_gpu_device".into(), &JsValue::NULL);
        }
    }

    /// Start a new renderer for the app on a fresh canvas (the lost one's
    /// context cannot be trusted: its resources are gone even once the
    /// browser restores it).
    fn restore_gpu() {
        if GPU.with(std::cell::Cell::get) != Gpu::Lost {
            return;
        }
        GPU.with(|g| g.set(Gpu::Restoring));
        let attempt = ATTEMPTS.with(|a| {
            a.set(a.get() + 1);
            a.get()
        });
        let Some(document) = web_sys::window().and_then(|w| w.document()) else {
            return;
        };
        let fresh = document
            .create_element("canvas")
            .ok()
            .and_then(|e| e.dyn_into::<web_sys::HtmlCanvasElement>().ok());
        let old = document.get_element_by_id("manipulab_canvas");
        let (Some(fresh), Some(old)) = (fresh, old) else {
            return;
        };
        fresh.set_id("manipulab_canvas");
        if old.replace_with_with_node_1(&fresh).is_err() {
            return;
        }
        wasm_bindgen_futures::spawn_local(async move {
            match launch(fresh.clone()).await {
                Ok(()) => {
                    GPU.with(|g| g.set(Gpu::Running));
                    ATTEMPTS.with(|a| a.set(0));
                    gpu_notice(None);
                    if FOCUSED.with(|f| f.replace(false)) {
                        let _ = fresh.focus();
                    }
                }
                Err(e) if attempt < MAX_ATTEMPTS => {
                    log::warn!("manipulab: no new renderer yet ({e:?}); trying again");
                    GPU.with(|g| g.set(Gpu::Running));
                    gpu_lost("no new renderer yet", RESTORE_WAIT_MS);
                }
                Err(e) => {
                    log::error!("manipulab: no new renderer ({e:?}); reloading the saved state");
                    gpu_notice(Some(
                        "The GPU did not come back. Reloading, with the saved setup…",
                    ));
                    save_now();
                    reload_into_webgl();
                }
            }
        });
    }

    /// Reload the page; from the WebGPU build into the fallback build,
    /// which has WebGL2 as well (the fallback itself just reloads: it has
    /// nowhere further to go). index.html reads a word in sessionStorage
    /// or, where storage is refused, `?gl=1` in the address.
    fn reload_into_webgl() {
        let Some(w) = web_sys::window() else {
            return;
        };
        if !cfg!(feature = "webgl") {
            let stored = w
                .session_storage()
                .ok()
                .flatten()
                .is_some_and(|s| s.set_item(WEBGL_WORD, "1").is_ok());
            if !stored {
                let search = w.location().search().unwrap_or_default();
                let search = match search.trim_start_matches('?') {
                    "" => "gl=1".to_owned(),
                    q => format!("{q}&gl=1"),
                };
                let _ = w.location().set_search(&search);
                return;
            }
        }
        let _ = w.location().reload();
    }

    /// The sessionStorage key of that word (index.html's `FALLBACK`).
    const WEBGL_WORD: &str = "manipulab-webgl";

    /// Write the app's state to the page's storage now (a reload starts
    /// from it; its files' texts are in the store already).
    fn save_now() {
        let json = APP.with(|a| {
            a.borrow().as_ref().and_then(|app| {
                app.try_borrow_mut()
                    .ok()
                    .map(|mut app| app.saved_state_json())
            })
        });
        if let (Some(json), Some(w)) = (json, web_sys::window())
            && let Ok(Some(storage)) = w.local_storage()
        {
            let _ = storage.set_item(manipulab::app::STORAGE_KEY, &json);
        }
    }

    /// The page's script reports that the WebGPU device it watches was lost
    /// (`window.manipulab_gpu_device.lost`, index.html).
    #[wasm_bindgen]
    pub fn webgpu_lost(why: &str) {
        let why = why.trim_end_matches('.');
        gpu_lost(&format!("WebGPU device lost: {why}"), WEBGPU_WAIT_MS);
    }

    /// Listen for the canvas's WebGL context going away and coming back.
    /// The listeners live as long as the page (a canvas is replaced only
    /// after a loss, at most [`MAX_ATTEMPTS`] times each).
    fn watch_context(canvas: &web_sys::HtmlCanvasElement) {
        let lost = Closure::<dyn FnMut(web_sys::Event)>::new(|e: web_sys::Event| {
            // Without this the browser never restores the context.
            e.prevent_default();
            gpu_lost("WebGL context lost", RESTORE_WAIT_MS);
        });
        // Only the canvas on the page: a replaced one restored late is not
        // the loss at hand.
        let this = canvas.clone();
        let restored = Closure::<dyn FnMut(web_sys::Event)>::new(move |_: web_sys::Event| {
            if this.is_connected() {
                restore_gpu();
            }
        });
        let _ = canvas
            .add_event_listener_with_callback("webglcontextlost", lost.as_ref().unchecked_ref());
        let _ = canvas.add_event_listener_with_callback(
            "webglcontextrestored",
            restored.as_ref().unchecked_ref(),
        );
        lost.forget();
        restored.forget();
    }

    /// A new app, set up from the page: the saved state, the link's setup
    /// and tour, the workers, and the page's hooks.
    fn new_app(cc: &eframe::CreationContext<'_>) -> manipulab::app::ManipulabApp {
        // The state this page saved last (localStorage, JSON), its files'
        // texts beside it in localStorage.
        let (saved, kept_aside) = saved_state_text();
        let mut app = manipulab::app::ManipulabApp::with_saved_in(
            saved.as_deref(),
            Some(Box::new(LocalStore)),
            cc.wgpu_render_state.as_ref(),
        );
        app.set_host(Box::new(WebHost));
        // Each backend of the worker client is a Web Worker: a plan and an
        // atlas run side by side, each in its own, and an atlas's cells
        // are shared among one Web Worker per core (at most 8).
        let cores = web_sys::window()
            .map(|w| w.navigator().hardware_concurrency())
            .filter(|n| n.is_finite() && *n >= 1.0)
            .map_or(1, |n| n.min(8.0) as usize);
        let mut client = app.worker().borrow_mut();
        client.set_factory(|_| Box::new(WebWorkerBackend::new()));
        client.set_parallelism(cores);
        drop(client);
        match state_from_url() {
            Some(Ok(p)) => app.apply_state(p),
            Some(Err(e)) => app.add_notice(&format!(
                "⚠ the setup in this link could not be used ({e}); started from the defaults"
            )),
            None => {}
        }
        match tour_from_url() {
            Some((Ok(t), step)) => app.start_tour(t, step),
            Some((Err(e), _)) => app.add_notice(&format!("⚠ {e}")),
            None => {}
        }
        if let Some(n) = kept_aside {
            app.add_notice(&n);
        }
        // The step a `?tour=URL#tour=N` link names, read now: the app's
        // links rewrite the fragment before the page has fetched the tour.
        let first_step = web_sys::window()
            .and_then(|w| w.location().hash().ok())
            .and_then(|h| manipulab::app::tour::step_from_fragment(&h))
            .map_or(0, |n| n - 1);
        app.set_frame_hook(Box::new(move |app| {
            match TOUR.with(|t| t.borrow_mut().take()) {
                Some(Ok(text)) => match manipulab::app::tour::parse(&text) {
                    Ok(t) => {
                        app.start_tour(t, first_step);
                        // Entered on the next frame.
                        wake();
                    }
                    Err(e) => {
                        app.add_notice(&format!("⚠ the tour in this link could not be used: {e}"));
                    }
                },
                Some(Err(e)) => {
                    app.add_notice(&format!("⚠ the tour in this link could not be loaded: {e}"));
                }
                None => {}
            }
            if HASH_CHANGED.with(std::cell::Cell::take) {
                follow_fragment(app);
            }
            page_background();
            for m in MECHANISMS.with(|m| std::mem::take(&mut *m.borrow_mut())) {
                match m {
                    // A file that cannot be used is said in the notice line.
                    Ok((name, text)) => {
                        let _ = app.open_mechanism(&name, &text);
                    }
                    Err(e) => {
                        app.add_notice(&format!("⚠ the mechanism file could not be read: {e}"));
                    }
                }
            }
            if let Some(n) = FAULT.with(std::cell::Cell::take) {
                app.planning_mut().inject_fault(n);
            }
            if WANTED.with(|w| w.replace(false)) {
                STATUS.with(|s| *s.borrow_mut() = app.status_json());
            }
        }));
        app
    }

    /// Run the app on `canvas`: a new app the first time, the same one
    /// after a lost GPU.
    async fn launch(canvas: web_sys::HtmlCanvasElement) -> Result<(), JsValue> {
        let t0 = now_ms();
        startup_mark("launch", t0, t0);
        let runner = eframe::WebRunner::new();
        runner
            .start(
                canvas.clone(),
                eframe::WebOptions::default(),
                Box::new(|cc| {
                    let t0 = now_ms();
                    manipulab::app::install_fonts(&cc.egui_ctx);
                    startup_mark("fonts", t0, now_ms());
                    cc.egui_ctx.add_plugin(DomMirror);
                    CONTEXT.with(|c| *c.borrow_mut() = Some(cc.egui_ctx.clone()));
                    let app = APP.with(|a| a.borrow().clone());
                    let app = match app {
                        Some(app) => {
                            if let Ok(mut a) = app.try_borrow_mut() {
                                a.reattach(cc.wgpu_render_state.as_ref());
                                a.add_notice(
                                    "the browser took the GPU away and gave it back: the setup, the tour and the plans are as they were",
                                );
                            }
                            app
                        }
                        None => {
                            let t0 = now_ms();
                            let app = Rc::new(RefCell::new(new_app(cc)));
                            startup_mark("app created", t0, now_ms());
                            APP.with(|a| *a.borrow_mut() = Some(Rc::clone(&app)));
                            app
                        }
                    };
                    Ok(Box::new(Hosted(app)))
                }),
            )
            .await?;
        watch_context(&canvas);
        RUNNER.with(|r| *r.borrow_mut() = Some(runner));
        wake();
        Ok(())
    }

    /// Runs when the module loads (on the page, and in the worker, where
    /// there is no window and it does nothing).
    #[wasm_bindgen(start)]
    pub fn start() {
        eframe::WebLogger::init(log::LevelFilter::Warn).ok();
        let Some(document) = web_sys::window().and_then(|w| w.document()) else {
            return;
        };
        wasm_bindgen_futures::spawn_local(async move {
            let Some(canvas) = document
                .get_element_by_id("manipulab_canvas")
                .and_then(|e| e.dyn_into::<web_sys::HtmlCanvasElement>().ok())
            else {
                log::error!("manipulab: no <canvas id=\"manipulab_canvas\"> on the page");
                return;
            };
            match launch(canvas).await {
                Ok(()) => {
                    if let Some(el) = document.get_element_by_id("status") {
                        el.remove();
                    }
                }
                // A browser that gave a WebGPU adapter but no device, or
                // a surface the app cannot use: the WebGL2 build, once.
                Err(e) if !cfg!(feature = "webgl") => {
                    log::warn!("manipulab: WebGPU did not start ({e:?}); loading the WebGL2 build");
                    show_status(&document, "WebGPU did not start: loading the WebGL2 build…");
                    reload_into_webgl();
                }
                Err(e) => {
                    show_status(&document, "manipulab could not start: see the console.");
                    log::error!("manipulab: failed to start: {e:?}");
                }
            }
        });
    }
}
