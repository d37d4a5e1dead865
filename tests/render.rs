//! What a user sees, rendered: the app in egui_kittest on a real wgpu device
//! (a software one on CI: Mesa's lavapipe on Vulkan, else the GL llvmpipe),
//! compared against committed snapshots (`tests/snapshots/`) and checked
//! pixel by pixel where the 3D views must show the robot and the polytopes.
//! The pixel checks do not read the snapshots, so a blank, black or empty
//! view fails even after `UPDATE_SNAPSHOTS=1` has rewritten them.
//!
//! Also here: the desktop app under Xvfb (starts, draws a frame that is not
//! blank, closes cleanly when asked).
#![cfg(feature = "app")]
// A test fails by panicking: unwrap and expect say where.
#![allow(clippy::expect_used, clippy::unwrap_used)]

use egui_kittest::kittest::Queryable as _;
use egui_kittest::{Harness, SnapshotOptions};
use image::RgbaImage;
use manipulab::app::model::{Preset, Settings, Shown};
use manipulab::app::plan::Status;
use manipulab::app::render::srgb_encode;
use manipulab::app::{Animation, ManipulabApp, Mode, State, Sweep, VIEW_BACKGROUND, View};
use manipulab::robots::pu3rpr::Pu3rpr;
use std::time::{Duration, Instant};

mod common;

const SIZE: [f32; 2] = [1280.0, 800.0];

/// The app at `state`, rendered with wgpu, its index plots computed.
fn harness(state: State) -> Harness<'static, ManipulabApp> {
    harness_animated(state, Animation::default())
}

/// [`harness`] with the sweeps at `animation`.
fn harness_animated(state: State, animation: Animation) -> Harness<'static, ManipulabApp> {
    let rs = egui_kittest::wgpu::create_render_state(
        egui_kittest::wgpu::default_wgpu_setup(),
        egui_wgpu::RendererOptions::PREDICTABLE,
    );
    let i = rs.adapter.get_info();
    eprintln!(
        "wgpu adapter: {} ({:?}, {:?})",
        i.name, i.backend, i.device_type
    );
    let mut app = ManipulabApp::with_render_state(State::default(), Some(&rs));
    app.apply_state(state);
    app.animation = animation;
    app.set_stable_text(true);
    let mut h = on_device(app, rs);
    assert!(
        h.state().has_gpu(),
        "the harness gave the app no wgpu device"
    );
    settle(&mut h);
    h
}

/// `app` as the whole window of a harness that renders with `rs`.
fn on_device(app: ManipulabApp, rs: egui_wgpu::RenderState) -> Harness<'static, ManipulabApp> {
    let builder = Harness::builder()
        .with_size(egui::vec2(SIZE[0], SIZE[1]))
        .with_pixels_per_point(1.0)
        .with_max_steps(64)
        .renderer(egui_kittest::wgpu::WgpuTestRenderer::from_render_state(
            rs.clone(),
        ));
    common::build(builder, app, Some(rs))
}

/// Finish the background index jobs (the plots), then let the UI settle.
fn settle(h: &mut Harness<'_, ManipulabApp>) {
    h.run_steps(2);
    h.state_mut().finish_plot_jobs();
    h.run();
}

fn state(preset: Option<Preset>) -> State {
    let mut settings = Settings::default();
    if let Some(p) = preset {
        p.apply(&mut settings);
    }
    State {
        settings,
        ..State::default()
    }
}

/// Rasterisers differ in the last bit of anti-aliased edges and text
/// (lavapipe on Vulkan and llvmpipe on GL differ in 14 pixels of these
/// pictures); a missing or moved polytope changes thousands. Each pixel may
/// differ by egui's default colour distance (0.6); at most 200 of the
/// 1 024 000 pixels may exceed it.
fn options() -> SnapshotOptions {
    SnapshotOptions::new().threshold(0.6).max_failed_pixels(200)
}

fn snapshot(h: &mut Harness<'_, ManipulabApp>, name: &str) -> RgbaImage {
    let img = h.render().expect("render");
    egui_kittest::image_snapshot_options(&img, name, &options());
    img
}

/// A rectangle of the image (points = pixels at 1 pixel per point).
#[derive(Clone, Copy, Debug)]
struct Px {
    x0: u32,
    y0: u32,
    x1: u32,
    y1: u32,
}

impl Px {
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    fn of(r: egui::Rect, img: &RgbaImage) -> Self {
        let c = |v: f32, hi: u32| (v.round().max(0.0) as u32).min(hi);
        Self {
            x0: c(r.min.x, img.width()),
            y0: c(r.min.y, img.height()),
            x1: c(r.max.x, img.width()),
            y1: c(r.max.y, img.height()),
        }
    }

    fn pixels<'a>(&self, img: &'a RgbaImage) -> impl Iterator<Item = [u8; 3]> + 'a {
        let s = *self;
        (s.y0..s.y1).flat_map(move |y| {
            (s.x0..s.x1).map(move |x| {
                let p = img.get_pixel(x, y).0;
                [p[0], p[1], p[2]]
            })
        })
    }

    fn area(&self) -> usize {
        ((self.x1 - self.x0) * (self.y1 - self.y0)) as usize
    }
}

/// Linear RGB to 8-bit sRGB, as the views encode it.
fn srgb8(c: [f64; 3]) -> [u8; 3] {
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    c.map(|v| (srgb_encode(v) * 255.0).round() as u8)
}

fn distance(a: [u8; 3], b: [u8; 3]) -> u32 {
    (0..3).map(|k| u32::from(a[k].abs_diff(b[k]))).sum()
}

/// Colour distance (sum over channels) above which a pixel is not the
/// background.
const DRAWN: u32 = 24;

/// The 3D view is drawn: its most common colour is the view's clear colour
/// (so it is neither black nor egui's placeholder), and enough of it is
/// something else. Returns the background.
fn assert_view_drawn(img: &RgbaImage, view: Px, dark: bool, what: &str) -> [u8; 3] {
    let mut counts = std::collections::HashMap::new();
    for p in view.pixels(img) {
        *counts.entry(p).or_insert(0usize) += 1;
    }
    let (&bg, _) = counts
        .iter()
        .max_by_key(|(_, n)| **n)
        .expect("an empty view");
    let want = srgb8(VIEW_BACKGROUND[usize::from(!dark)]);
    assert!(
        distance(bg, want) <= 12,
        "{what}: the view's background is {bg:?}, want the clear colour {want:?}"
    );
    let drawn = view
        .pixels(img)
        .filter(|&p| distance(p, bg) > DRAWN)
        .count();
    #[allow(clippy::cast_precision_loss)]
    let f = drawn as f64 / view.area() as f64;
    assert!(
        f > 0.03,
        "{what}: only {:.2} % of the view differs from its background",
        100.0 * f
    );
    assert!(counts.len() > 200, "{what}: only {} colours", counts.len());
    bg
}

/// Fraction of the pixels in a 5 × 5 patch around `p` (view points) that
/// differ from the background.
fn drawn_near(img: &RgbaImage, view: Px, bg: [u8; 3], p: [f32; 2]) -> f64 {
    let mut n = 0;
    let mut hit = 0;
    for dy in -2i32..=2 {
        for dx in -2i32..=2 {
            #[allow(clippy::cast_possible_truncation)]
            let (x, y) = (
                view.x0 as i32 + p[0].round() as i32 + dx,
                view.y0 as i32 + p[1].round() as i32 + dy,
            );
            if x < view.x0 as i32
                || y < view.y0 as i32
                || x >= view.x1 as i32
                || y >= view.y1 as i32
            {
                continue;
            }
            #[allow(clippy::cast_sign_loss)]
            let q = img.get_pixel(x as u32, y as u32).0;
            n += 1;
            if distance([q[0], q[1], q[2]], bg) > DRAWN {
                hit += 1;
            }
        }
    }
    if n == 0 {
        0.0
    } else {
        f64::from(hit) / f64::from(n)
    }
}

/// Convex hull of points (Andrew's monotone chain), counter-clockwise.
fn hull(mut p: Vec<[f32; 2]>) -> Vec<[f32; 2]> {
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let cross = |o: [f32; 2], a: [f32; 2], b: [f32; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut h: Vec<[f32; 2]> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = h.len();
        let pts: Box<dyn Iterator<Item = &[f32; 2]>> = if pass == 0 {
            Box::new(p.iter())
        } else {
            Box::new(p.iter().rev())
        };
        for &q in pts {
            while h.len() >= start + 2 && cross(h[h.len() - 2], h[h.len() - 1], q) <= 0.0 {
                h.pop();
            }
            h.push(q);
        }
        h.pop();
    }
    h
}

/// The velocity view shows the mixed polytope where its vertices project:
/// points inside its outline are drawn, points just outside mostly are not.
fn assert_polytope_where_projected(h: &mut Harness<'_, ManipulabApp>, img: &RgbaImage) {
    let app = h.state();
    let rect = app.view_rect(View::Velocity).expect("velocity view");
    let view = Px::of(rect, img);
    let dark = h.ctx.theme() == egui::Theme::Dark;
    let bg = assert_view_drawn(img, view, dark, "velocity view");
    let v = app.evaluation().velocity.as_ref().expect("a polytope");
    let cam = app.state.velocity_camera.expect("framed");
    let size = [rect.width(), rect.height()];
    #[allow(clippy::cast_possible_truncation)]
    let projected: Vec<[f32; 2]> = v
        .boundary
        .vertices
        .iter()
        .filter_map(|vert| cam.project(vert.point.map(|x| x as f32), size))
        .collect();
    assert!(
        projected.len() >= 8,
        "{} vertices projected",
        projected.len()
    );
    let outline = hull(projected);
    #[allow(clippy::cast_precision_loss)]
    let n = outline.len() as f32;
    let c = outline
        .iter()
        .fold([0.0f32; 2], |a, p| [a[0] + p[0] / n, a[1] + p[1] / n]);
    let at = |t: f32, p: [f32; 2]| [c[0] + t * (p[0] - c[0]), c[1] + t * (p[1] - c[1])];
    let inside: Vec<f64> = std::iter::once(c)
        .chain(outline.iter().flat_map(|&p| [at(0.35, p), at(0.8, p)]))
        .map(|p| drawn_near(img, view, bg, p))
        .collect();
    #[allow(clippy::cast_precision_loss)]
    let inside_share = inside.iter().filter(|&&f| f > 0.5).count() as f64 / inside.len() as f64;
    assert!(
        inside_share > 0.9,
        "inside the polytope's outline only {:.0} % of the samples are drawn: {inside:?}",
        100.0 * inside_share
    );
    let outside: Vec<f64> = outline
        .iter()
        .map(|&p| drawn_near(img, view, bg, at(1.3, p)))
        .collect();
    #[allow(clippy::cast_precision_loss)]
    let outside_share = outside.iter().filter(|&&f| f > 0.5).count() as f64 / outside.len() as f64;
    assert!(
        outside_share < 0.4,
        "outside the polytope's outline {:.0} % of the samples are drawn: {outside:?}",
        100.0 * outside_share
    );
}

/// The robot view is drawn, with something at the platform's centre.
fn assert_robot_drawn(h: &mut Harness<'_, ManipulabApp>, img: &RgbaImage) {
    let app = h.state();
    let rect = app.view_rect(View::Robot).expect("robot view");
    let view = Px::of(rect, img);
    let dark = h.ctx.theme() == egui::Theme::Dark;
    let bg = assert_view_drawn(img, view, dark, "robot view");
    let s = app.shown_settings();
    // The PU-3RPR's pose is (z, α, β): its platform's centre from its
    // points; the 3-RPC's and a file's first coordinates are a position.
    let centre = if s.robot == Shown::builtin_named("pu3rpr").unwrap() {
        let r = Pu3rpr::new(Default::default()).expect("geometry");
        let p = r.platform_points(s.pose().p3());
        [0, 1, 2].map(|k| (p[0][k] + p[1][k] + p[2][k]) / 3.0)
    } else {
        s.pose().p3()
    };
    #[allow(clippy::cast_possible_truncation)]
    let p = app
        .state
        .robot_camera
        .expect("a robot camera")
        .project(centre.map(|x| x as f32), [rect.width(), rect.height()])
        .expect("the platform is in front of the camera");
    let f = drawn_near(img, view, bg, p);
    assert!(f > 0.5, "nothing drawn at the platform centre {p:?} ({f})");
}

#[test]
fn snapshot_rpc3_mixed_at_the_table3_pose() {
    // Table 3's pose (z = 0.4 m) with Fig. 4's mixed limits.
    let mut h = harness(state(Some(Preset::Fig4Low)));
    assert!((h.state().state.settings.pose_of("rpc3")[2] - 0.4).abs() < 1e-12);
    let img = snapshot(&mut h, "rpc3_mixed_table3_pose");
    assert_robot_drawn(&mut h, &img);
    assert_polytope_where_projected(&mut h, &img);
}

#[test]
fn snapshot_pu3rpr_at_the_start_of_the_sec83_path() {
    let mut h = harness(state(Some(Preset::Sec83N0)));
    assert_eq!(
        h.state().state.settings.robot,
        Shown::builtin_named("pu3rpr").unwrap()
    );
    let img = snapshot(&mut h, "pu3rpr_sec83_start");
    assert_robot_drawn(&mut h, &img);
    assert_polytope_where_projected(&mut h, &img);
}

#[test]
fn snapshot_sweep_at_a_fixed_phase() {
    let mut s = state(None);
    s.settings.display.sweep = true;
    let still = Sweep {
        phase: 0.3,
        playing: false,
    };
    let mut h = harness_animated(
        s,
        Animation {
            velocity_sweep: still,
            ..Animation::default()
        },
    );
    let img = snapshot(&mut h, "sweep_phase_0_3");
    assert_robot_drawn(&mut h, &img);
    assert_polytope_where_projected(&mut h, &img);
}

#[test]
fn snapshot_workspace_heat_map() {
    // The PU-3RPR's α-β slice at z = 0.5 (the Fig. 4 kind of map).
    let mut h = harness(state(Some(Preset::Sec83N0)));
    let img = h.render().expect("render");
    let rect = *h
        .state()
        .landmarks()
        .get("heat map")
        .expect("the heat map is on screen");
    let map = Px::of(rect, &img);
    let crop = image::imageops::crop_imm(&img, map.x0, map.y0, map.x1 - map.x0, map.y1 - map.y0)
        .to_image();
    egui_kittest::image_snapshot_options(&crop, "heat_map_pu3rpr", &options());
    // The map is a colour ramp, not a flat fill: many distinct colours in
    // its middle, where the image sits.
    let mid = Px {
        x0: map.x0 + (map.x1 - map.x0) / 4,
        y0: map.y0 + (map.y1 - map.y0) / 4,
        x1: map.x1 - (map.x1 - map.x0) / 4,
        y1: map.y1 - (map.y1 - map.y0) / 4,
    };
    let colours: std::collections::HashSet<[u8; 3]> = mid.pixels(&img).collect();
    assert!(
        colours.len() > 20,
        "the heat map has {} colours",
        colours.len()
    );
}

/// Issue #22, item 8, natively: the app taken up by a new window context
/// and a new wgpu device (what the browser does when its GPU context is
/// lost) keeps its state and draws again: both 3D views, and the heat map,
/// whose texture lived in the old context.
#[test]
fn a_new_gpu_and_context_take_up_the_same_app() {
    let mut h = harness(state(Some(Preset::Sec83N0)));
    let before = h.render().expect("render");
    let map = |h: &Harness<'_, ManipulabApp>, img: &RgbaImage| {
        let rect = *h
            .state()
            .landmarks()
            .get("heat map")
            .expect("the heat map is on screen");
        let m = Px::of(rect, img);
        let mid = Px {
            x0: m.x0 + (m.x1 - m.x0) / 4,
            y0: m.y0 + (m.y1 - m.y0) / 4,
            x1: m.x1 - (m.x1 - m.x0) / 4,
            y1: m.y1 - (m.y1 - m.y0) / 4,
        };
        mid.pixels(img)
            .collect::<std::collections::HashSet<_>>()
            .len()
    };
    let colours_before = map(&h, &before);
    let state_before = h.state().state_json();
    let mut app = h.into_state();
    let rs = egui_kittest::wgpu::create_render_state(
        egui_kittest::wgpu::default_wgpu_setup(),
        egui_wgpu::RendererOptions::PREDICTABLE,
    );
    app.reattach(Some(&rs));
    let mut h = on_device(app, rs);
    settle(&mut h);
    let after = h.render().expect("render");
    assert_eq!(h.state().gpu_restores(), 1);
    assert_eq!(h.state().state_json(), state_before);
    assert_robot_drawn(&mut h, &after);
    let dark = h.ctx.theme() == egui::Theme::Dark;
    let velocity = h.state().view_rect(View::Velocity).expect("velocity view");
    assert_view_drawn(&after, Px::of(velocity, &after), dark, "velocity view");
    let colours_after = map(&h, &after);
    assert!(
        colours_after > 20 && colours_after * 2 > colours_before,
        "the heat map has {colours_after} colours after, {colours_before} before"
    );
}

#[test]
fn snapshot_planning_after_a_fixed_seed_run() {
    let mut s = state(Some(Preset::Sec83N1));
    s.mode = Mode::Plan;
    s.plan = manipulab::planning::PlanSpec::paper(1.0);
    s.plan.ga.seed = 5;
    let mut h = harness(s);
    assert_eq!(h.state().state.mode, Mode::Plan);
    let ctx = h.ctx.clone();
    let settings = h.state().state.settings.clone();
    let spec = h.state().state.plan.clone();
    h.state_mut()
        .planning_mut()
        .start(&ctx, &spec, &settings)
        .expect("start");
    let t0 = Instant::now();
    while h.state().planning().run.status != Status::Done {
        assert!(
            t0.elapsed() < Duration::from_secs(120),
            "the run did not finish"
        );
        std::thread::sleep(Duration::from_millis(20));
        h.step();
    }
    h.run();
    let img = snapshot(&mut h, "planning_sec83_n1_seed5");
    assert_robot_drawn(&mut h, &img);
    assert_polytope_where_projected(&mut h, &img);
}

#[test]
fn snapshot_concepts_mixed_polygon_with_the_sweep() {
    let mut s = state(None);
    s.mode = Mode::Concepts;
    s.concepts.example = manipulab::app::concepts::Example::Mixed;
    let still = Sweep {
        phase: 0.3,
        playing: false,
    };
    let mut h = harness_animated(
        s,
        Animation {
            concepts_sweep: still,
            ..Animation::default()
        },
    );
    let img = snapshot(&mut h, "concepts_mixed_sweep");
    // The plot is drawn: many colours where the polygons are.
    let rect = *h
        .state()
        .landmarks()
        .get("concepts plot")
        .expect("the plot is on screen");
    let plot = Px::of(rect, &img);
    let colours: std::collections::HashSet<[u8; 3]> = plot.pixels(&img).collect();
    assert!(
        colours.len() > 50,
        "the concepts plot has {} colours",
        colours.len()
    );
}

/// The desktop app in a real window on a virtual display: it starts,
/// renders a frame that is not blank and closes cleanly when asked.
/// Needs `Xvfb` (apt package xvfb); without it the test says so and passes,
/// unless `MANIPULAB_REQUIRE_XVFB` is set (CI sets it).
#[test]
fn the_desktop_app_starts_under_xvfb_and_exits_cleanly() {
    let required = std::env::var_os("MANIPULAB_REQUIRE_XVFB").is_some();
    let xvfb = std::process::Command::new("Xvfb")
        .args([
            "-displayfd",
            "1",
            "-screen",
            "0",
            "1280x800x24",
            "-nolisten",
            "tcp",
        ])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::null())
        .spawn();
    let mut xvfb = match xvfb {
        Ok(x) => x,
        Err(e) => {
            assert!(!required, "cannot start Xvfb: {e}");
            eprintln!("skipped: cannot start Xvfb ({e}); install the apt package xvfb");
            return;
        }
    };
    let mut display = String::new();
    {
        use std::io::BufRead as _;
        let out = xvfb.stdout.take().expect("Xvfb's stdout");
        std::io::BufReader::new(out)
            .read_line(&mut display)
            .expect("Xvfb's display number");
    }
    let display = format!(":{}", display.trim());
    let dir = std::env::temp_dir().join(format!("manipulab-xvfb-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let shot = dir.join("window.png");
    let mut app = std::process::Command::new(env!("CARGO_BIN_EXE_manipulab"))
        .arg("app")
        .env("DISPLAY", &display)
        .env("MANIPULAB_EXIT_AFTER_FRAMES", "10")
        .env("MANIPULAB_SCREENSHOT", &shot)
        // Its own storage: no state saved by an earlier run is restored.
        .env("XDG_DATA_HOME", &dir)
        .env("HOME", &dir)
        .env_remove("WAYLAND_DISPLAY")
        .current_dir(&dir)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    let status = loop {
        if let Some(s) = app.try_wait().unwrap() {
            break Some(s);
        }
        if t0.elapsed() > Duration::from_secs(120) {
            app.kill().ok();
            break None;
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let out = app.wait_with_output().unwrap();
    xvfb.kill().ok();
    xvfb.wait().ok();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let status =
        status.unwrap_or_else(|| panic!("the app did not exit within 120 s\n{stdout}\n{stderr}"));
    assert!(status.success(), "exit status {status}\n{stdout}\n{stderr}");
    assert!(
        stdout.contains(" frames;") && stdout.contains("3D views rendered with wgpu"),
        "{stdout}\n{stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    let img = image::open(&shot)
        .unwrap_or_else(|e| panic!("no screenshot at {}: {e}\n{stdout}", shot.display()))
        .to_rgba8();
    assert_eq!(img.dimensions(), (1280, 800), "window size");
    // Not blank: the window has its panels and both 3D views have content.
    let colours: std::collections::HashSet<[u8; 3]> =
        img.pixels().map(|p| [p.0[0], p.0[1], p.0[2]]).collect();
    assert!(
        colours.len() > 500,
        "only {} colours in the window",
        colours.len()
    );
    // The central band holds the two 3D views; each half of it must show
    // more than its background.
    for (name, x0, x1) in [("robot", 300, 620), ("velocity", 660, 970)] {
        let view = Px {
            x0,
            y0: 60,
            x1,
            y1: 500,
        };
        // The theme follows the system's: either view background.
        let bg = VIEW_BACKGROUND
            .map(srgb8)
            .into_iter()
            .max_by_key(|&b| view.pixels(&img).filter(|&p| distance(p, b) <= 4).count())
            .unwrap_or_default();
        let n = view
            .pixels(&img)
            .filter(|&p| distance(p, bg) > DRAWN)
            .count();
        let bg_n = view.pixels(&img).filter(|&p| distance(p, bg) <= 4).count();
        assert!(
            n > view.area() / 50 && bg_n > view.area() / 4,
            "the {name} view: {n} drawn and {bg_n} background pixels of {}",
            view.area()
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// Pixels of a view that differ between two pictures by more than a
/// rounding step.
fn view_changes(a: &RgbaImage, b: &RgbaImage, view: Px) -> usize {
    view.pixels(a)
        .zip(view.pixels(b))
        .filter(|(p, q)| p.iter().zip(q).any(|(x, y)| x.abs_diff(*y) > 2))
        .count()
}

#[test]
fn an_idle_frame_renders_no_3d_view() {
    let mut h = harness(state(None));
    let [robot, velocity] = h.state().stats().renders();
    assert!(robot >= 1 && velocity >= 1, "both views were rendered");
    let first = h.render().expect("render");
    // Idle frames: nothing a view shows changes, so neither renders, and
    // the frame still shows both (composited from their last render).
    h.run_steps(10);
    assert_eq!(h.state().stats().renders(), [robot, velocity]);
    let idle = h.render().expect("render");
    let rect = h.state().view_rect(View::Velocity).expect("velocity view");
    assert_eq!(view_changes(&first, &idle, Px::of(rect, &idle)), 0);
    let status: serde_json::Value =
        serde_json::from_str(&h.state_mut().status_json()).expect("status JSON");
    assert_eq!(status["renders"]["velocity"], velocity);
    // Turning the velocity camera renders that view only.
    if let Some(c) = h.state_mut().state.velocity_camera.as_mut() {
        c.rotate([30.0, 0.0]);
    }
    h.run();
    assert_eq!(h.state().stats().renders(), [robot, velocity + 1]);
    // A new pose changes both views: each renders once more.
    h.state_mut().state.settings.pose_mut()[2] = 0.45;
    h.run();
    assert_eq!(h.state().stats().renders(), [robot + 1, velocity + 2]);
}

#[test]
fn reset_after_a_restored_state_redraws_both_views() {
    // A restored state (Table 3's prismatic robot at z = 0.4) ...
    let mut h = harness(state(Some(Preset::Table3)));
    let restored = h.render().expect("render");
    let renders = h.state().stats().renders();
    // ... then Reset: both views show the default robot and polytopes.
    h.get_by_label("Reset to defaults").click();
    settle(&mut h);
    let after = h.state().stats().renders();
    assert!(after[0] > renders[0] && after[1] > renders[1], "{after:?}");
    let reset = h.render().expect("render");
    let mut fresh = harness(state(None));
    let default = fresh.render().expect("render");
    for which in [View::Robot, View::Velocity] {
        let rect = h.state().view_rect(which).expect("view");
        let view = Px::of(rect, &reset);
        assert!(
            view_changes(&restored, &reset, view) > 1000,
            "{which:?} still shows the restored state"
        );
        // Anti-aliased edges may round differently: a handful of pixels.
        let left = view_changes(&default, &reset, view);
        assert!(
            left < 50,
            "{which:?}: {left} pixels differ from a fresh app"
        );
    }
}

/// A virtual display of its own (`Xvfb -displayfd`): the server and its
/// display name, or `None` (said) where Xvfb cannot start and it is not
/// required (`MANIPULAB_REQUIRE_XVFB`).
fn start_xvfb() -> Option<(std::process::Child, String)> {
    let required = std::env::var_os("MANIPULAB_REQUIRE_XVFB").is_some();
    let spawned = std::process::Command::new("Xvfb")
        .args(["-displayfd", "1", "-screen", "0", "1280x800x24"])
        .args(["-nolisten", "tcp"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::null())
        .spawn();
    let mut xvfb = match spawned {
        Ok(x) => x,
        Err(e) => {
            assert!(!required, "cannot start Xvfb: {e}");
            eprintln!("skipped: cannot start Xvfb ({e}); install the apt package xvfb");
            return None;
        }
    };
    let mut display = String::new();
    {
        use std::io::BufRead as _;
        let out = xvfb.stdout.take().expect("Xvfb's stdout");
        std::io::BufReader::new(out)
            .read_line(&mut display)
            .expect("Xvfb's display number");
    }
    Some((xvfb, format!(":{}", display.trim())))
}

/// `manipulab app ARGS` on `display` for 5 frames, with its storage in
/// `dir` (`XDG_DATA_HOME`): its standard output, after checking that it
/// closed cleanly within 120 s.
fn run_app_in(display: &str, dir: &std::path::Path, args: &[&std::ffi::OsStr]) -> String {
    let mut app = std::process::Command::new(env!("CARGO_BIN_EXE_manipulab"))
        .arg("app")
        .args(args)
        .env("DISPLAY", display)
        .env("MANIPULAB_EXIT_AFTER_FRAMES", "5")
        .env("XDG_DATA_HOME", dir.join("data"))
        .env("HOME", dir)
        .env_remove("WAYLAND_DISPLAY")
        .current_dir(dir)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    let status = loop {
        if let Some(s) = app.try_wait().unwrap() {
            break Some(s);
        }
        if t0.elapsed() > Duration::from_secs(120) {
            app.kill().ok();
            break None;
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let out = app.wait_with_output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        status.is_some_and(|s| s.success()),
        "exit status {status:?} (none: it did not exit within 120 s)\n{stdout}\n{stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    stdout
}

/// A bundled mechanism file padded with comment lines to about 900 KB.
fn big_file(k: usize) -> (String, String) {
    let (name, text) = manipulab::app::mechanism_file::EXAMPLES[k];
    let mut t = text.to_owned();
    let mut n = 0;
    while t.len() < 900_000 {
        t.push_str(&format!("# padding line {n:06}: {}\n", "x".repeat(60)));
        n += 1;
    }
    (format!("big-{name}"), t)
}

/// Issue #34, item 9, as a user meets it: `manipulab app --mechanism
/// big1.toml`, closed; the same with a second 900 KB file; then
/// `manipulab`: what it saves at its close (eframe's `app.ron`) still has
/// the theme, the pose and both files, whose texts are where the state
/// says (in it, or stored beside it by their id), each as it was.
#[test]
fn two_big_files_and_the_state_survive_restarts_under_xvfb() {
    let Some((mut xvfb, display)) = start_xvfb() else {
        return;
    };
    let dir = std::env::temp_dir().join(format!("manipulab-big-{}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    std::fs::create_dir_all(&dir).unwrap();
    let files = [big_file(0), big_file(3)];
    for (name, text) in &files {
        std::fs::write(dir.join(name), text).unwrap();
    }
    let settings = dir.join("settings.json");
    std::fs::write(
        &settings,
        r#"{"theme": "Dark", "settings": {"rpc3_pose": [0.01, 0.02, 0.45]}}"#,
    )
    .unwrap();
    let os = |s: &str| std::ffi::OsString::from(s);
    run_app_in(
        &display,
        &dir,
        &[
            &os("--settings"),
            settings.as_os_str(),
            &os("--mechanism"),
            dir.join(&files[0].0).as_os_str(),
        ],
    );
    run_app_in(
        &display,
        &dir,
        &[&os("--mechanism"), dir.join(&files[1].0).as_os_str()],
    );
    let third = run_app_in(&display, &dir, &[]);
    xvfb.kill().ok();
    xvfb.wait().ok();
    assert!(!third.contains("notice"), "{third}");
    let store = dir.join("data").join("manipulab");
    let ron_text = std::fs::read_to_string(store.join("app.ron")).unwrap();
    let kv: std::collections::HashMap<String, String> = ron::from_str(&ron_text).unwrap();
    let state: serde_json::Value = serde_json::from_str(&kv[manipulab::app::STORAGE_KEY]).unwrap();
    assert_eq!(state["theme"], "Dark", "app.ron: {} bytes", ron_text.len());
    assert_eq!(
        state["settings"]["builtins"]["rpc3"]["pose"],
        serde_json::json!([0.01, 0.02, 0.45])
    );
    assert_eq!(state["settings"]["robot"], serde_json::json!({"File": 1}));
    let saved = state["settings"]["files"].as_array().unwrap();
    assert_eq!(saved.len(), 2);
    for (f, (name, text)) in saved.iter().zip(&files) {
        assert!(f["name"].as_str().unwrap().ends_with(name.as_str()));
        let back = match (f["text"].as_str(), f["text_id"].as_str()) {
            (Some(t), _) => t.to_owned(),
            (None, Some(id)) => {
                std::fs::read_to_string(store.join("mechanism-files").join(format!("{id}.toml")))
                    .unwrap()
            }
            _ => panic!("{name}: neither a text nor an id in the state"),
        };
        assert!(back == *text, "{name}: the text came back changed");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// Issue #34, item 9: a saved state that cannot be read is kept, renamed
/// beside it, and the notice says where; the app starts from the defaults
/// and its next save does not overwrite it.
#[test]
fn an_unreadable_saved_state_is_kept_aside_under_xvfb() {
    let Some((mut xvfb, display)) = start_xvfb() else {
        return;
    };
    let dir = std::env::temp_dir().join(format!("manipulab-aside-{}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    let store = dir.join("data").join("manipulab");
    std::fs::create_dir_all(&store).unwrap();
    let broken = "{\n    \"manipulab-v2\": \"{\\\"settings\\\": {\\\"robot\\\": \n";
    std::fs::write(store.join("app.ron"), broken).unwrap();
    let out = run_app_in(&display, &dir, &[]);
    xvfb.kill().ok();
    xvfb.wait().ok();
    let aside: Vec<std::path::PathBuf> = std::fs::read_dir(&store)
        .unwrap()
        .filter_map(|e| Some(e.ok()?.path()))
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("app.ron.unreadable-"))
        })
        .collect();
    assert_eq!(aside.len(), 1, "{aside:?}\n{out}");
    assert_eq!(std::fs::read_to_string(&aside[0]).unwrap(), broken);
    assert!(
        out.contains("could not be read") && out.contains(&aside[0].display().to_string()),
        "{out}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
