//! The two 3D views: their input (orbit, pan, zoom, hover), their
//! rendering (only when something they show changed) and their labels.

use web_time::Instant;

use super::camera::OrbitCamera;
use super::explore::{PickTarget, Pinned, pick};
use super::format::num;
use super::{ManipulabApp, VIEW_BACKGROUND, derive, draw, explore};

/// The two 3D views.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum View {
    /// The mechanism.
    Robot = 0,
    /// Its velocity polytopes.
    Velocity = 1,
}

impl ManipulabApp {
    pub(super) fn view_3d(
        &mut self,
        ui: &mut egui::Ui,
        which: View,
        rs: Option<&egui_wgpu::RenderState>,
    ) {
        let size = ui.available_size();
        let (rect, resp) = ui.allocate_exact_size(size, egui::Sense::click_and_drag());
        self.runtime.layout.view_rects[which as usize] = Some(rect);
        let name = match which {
            View::Robot => "robot view",
            View::Velocity => "velocity view",
        };
        self.runtime.harness.landmarks.insert(name.into(), rect);
        let cam = match which {
            View::Robot => self
                .state
                .robot_camera
                .get_or_insert_with(OrbitCamera::default),
            View::Velocity => self
                .state
                .velocity_camera
                .get_or_insert_with(derive::default_velocity_camera),
        };
        // Two fingers (or a trackpad's pinch) zoom and pan; one finger,
        // as the mouse, orbits.
        let touch = resp
            .hovered()
            .then(|| ui.input(egui::InputState::multi_touch))
            .flatten()
            .filter(|t| t.num_touches >= 2);
        if let Some(t) = touch {
            cam.zoom_by(t.zoom_delta);
            cam.pan(
                [t.translation_delta.x, t.translation_delta.y],
                rect.size().min_elem(),
            );
        } else if resp.dragged_by(egui::PointerButton::Primary) {
            let d = resp.drag_delta();
            cam.rotate([d.x, d.y]);
        }
        if resp.dragged_by(egui::PointerButton::Secondary) {
            let d = resp.drag_delta();
            cam.pan([d.x, d.y], rect.size().min_elem());
        }
        if resp.double_clicked() {
            cam.reset();
        }
        // The keyboard: a focused view keeps the arrows (egui would move
        // the focus with them) and turns, pans and zooms by them.
        if resp.has_focus() {
            ui.memory_mut(|m| {
                m.set_focus_lock_filter(
                    resp.id,
                    egui::EventFilter {
                        horizontal_arrows: true,
                        vertical_arrows: true,
                        ..Default::default()
                    },
                );
            });
            keys_move(ui, cam, rect.size().min_elem());
        }
        if resp.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                cam.zoom(scroll);
            }
            if touch.is_none() {
                // Ctrl + wheel and a trackpad's pinch.
                cam.zoom_by(ui.input(egui::InputState::zoom_delta));
            }
        }
        let cam = *cam;
        let dark = ui.visuals().dark_mode;
        let bg = VIEW_BACKGROUND[usize::from(!dark)];
        let ppp = ui.ctx().pixels_per_point();
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let px = [
            (rect.width() * ppp).round().max(1.0) as u32,
            (rect.height() * ppp).round().max(1.0) as u32,
        ];
        let painter = ui.painter_at(rect);
        let scene = match which {
            View::Robot => &self.derived.robot,
            View::Velocity => &self.derived.velocity,
        };
        match (&mut self.runtime.device.gpu, rs) {
            (Some(gpu), Some(rs)) if rect.width() >= 1.0 && rect.height() >= 1.0 => {
                let slot = &mut gpu.targets[which as usize];
                let t0 = Instant::now();
                let rendered =
                    gpu.renderer
                        .render(rs, slot, px, &cam, &scene.scene, scene.generation, bg);
                if rendered {
                    self.runtime.harness.stats.rendered(which as usize);
                }
                self.runtime.harness.stats.render_this_frame += t0.elapsed().as_secs_f64() * 1e3;
                if let Some(target) = slot.as_mut() {
                    let origin = [(rect.min.x * ppp).round(), (rect.min.y * ppp).round()];
                    let composite = gpu.renderer.composite(rs, target, origin);
                    painter.add(egui_wgpu::Callback::new_paint_callback(rect, composite));
                }
            }
            _ => {
                painter.rect_filled(rect, 0.0, ui.visuals().extreme_bg_color);
                painter.text(
                    rect.center(),
                    egui::Align2::CENTER_CENTER,
                    "3D view needs a wgpu device",
                    egui::FontId::proportional(14.0),
                    ui.visuals().weak_text_color(),
                );
            }
        }
        let title = match which {
            View::Robot => {
                let s = self.derived.shown();
                let names: Vec<String> = s.pose_ranges().iter().map(|r| r.0.to_string()).collect();
                let p = s.pose();
                format!(
                    "{} at ({}) = {}",
                    s.kind().title(),
                    names.join(", "),
                    crate::app::format::coords(&p)
                )
            }
            View::Velocity => match self
                .derived
                .evaluation()
                .velocity
                .as_ref()
                .and_then(|v| v.projection.as_ref())
            {
                Some(p) => format!("Velocity space: {p}"),
                None => "Velocity space".to_owned(),
            },
        };
        let summary = self.view_summary(which);
        super::a11y::describe(ui.ctx(), &resp, &title, &summary);
        painter.text(
            rect.left_top() + egui::vec2(8.0, 6.0),
            egui::Align2::LEFT_TOP,
            title,
            egui::FontId::proportional(13.0),
            ui.visuals().text_color(),
        );
        // Axis names at the axis tips.
        let labels: Vec<(String, [f32; 3])> = match which {
            View::Robot => vec![
                ("x".into(), [0.18, 0.0, 0.0]),
                ("y".into(), [0.0, 0.18, 0.0]),
                ("z".into(), [0.0, 0.0, 0.18]),
            ],
            View::Velocity => self
                .derived
                .evaluation()
                .velocity
                .as_ref()
                .map(|v| {
                    #[allow(clippy::cast_possible_truncation)]
                    let r = draw::axis_length(v) as f32 * 1.08;
                    v.rows
                        .iter()
                        .enumerate()
                        .map(|(k, name)| {
                            let mut p = [0.0; 3];
                            p[k] = r;
                            (name.clone(), p)
                        })
                        .collect()
                })
                .unwrap_or_default(),
        };
        for (name, p) in labels {
            if let Some(s) = cam.project(p, [rect.width(), rect.height()]) {
                painter.text(
                    rect.min + egui::vec2(s[0], s[1]),
                    egui::Align2::CENTER_CENTER,
                    name,
                    egui::FontId::proportional(14.0),
                    ui.visuals().strong_text_color(),
                );
            }
        }
        // The hint wraps onto more lines in a narrow view; a short view
        // leaves it out (the key map, F1, says it too).
        let hint = painter.layout(
            "drag or arrows: rotate · right-drag, two fingers or Shift+arrows: pan · wheel, pinch or +/−: zoom · double-click or Home: reset"
                .to_owned(),
            egui::FontId::proportional(11.0),
            ui.visuals().weak_text_color(),
            (rect.width() - 16.0).max(40.0),
        );
        if hint.size().y < 0.25 * rect.height() {
            let at = rect.left_bottom() + egui::vec2(8.0, -6.0 - hint.size().y);
            painter.galley(at, hint, ui.visuals().weak_text_color());
        }
        match which {
            View::Robot => {
                let e = self.derived.evaluation();
                let margin = self.derived.shown().bodies.margin();
                let hit = e
                    .clearance
                    .as_ref()
                    .filter(|c| c.distance < margin)
                    .map(|c| {
                        format!(
                            "interference: {} and {} are {} m apart (margin {} m)",
                            c.pair[0],
                            c.pair[1],
                            num(c.distance),
                            num(margin)
                        )
                    });
                if let Some(msg) = e.readout.as_ref().err().or(hit.as_ref()) {
                    let color = ui.visuals().error_fg_color;
                    let galley = painter.layout(
                        format!("⚠ {msg}"),
                        egui::FontId::proportional(14.0),
                        color,
                        (rect.width() - 24.0).max(40.0),
                    );
                    let pos = rect.center_bottom()
                        - egui::vec2(0.5 * galley.size().x, 26.0 + galley.size().y);
                    painter.rect_filled(
                        egui::Rect::from_min_size(pos, galley.size()).expand(4.0),
                        4.0,
                        ui.visuals().extreme_bg_color.gamma_multiply(0.85),
                    );
                    painter.galley(pos, galley, color);
                }
            }
            View::Velocity => {
                if self.derived.evaluation().velocity.is_none() {
                    painter.text(
                        rect.center(),
                        egui::Align2::CENTER_CENTER,
                        "no velocity polytope at this pose",
                        egui::FontId::proportional(14.0),
                        ui.visuals().weak_text_color(),
                    );
                }
                if let Some(pin) = self.hover_vertex(ui, &resp, rect, &cam) {
                    self.state.settings.display.pinned = pin;
                }
                self.pinned_readout(ui, rect);
            }
        }
    }

    /// What a 3D view shows, in words, for the accessibility tree: the
    /// mechanism's state and clearance, or the polytopes and their key
    /// numbers.
    fn view_summary(&self, which: View) -> String {
        let e = self.derived.evaluation();
        match which {
            View::Robot => {
                let margin = self.derived.shown().bodies.margin();
                let clearance = match &e.clearance {
                    Some(c) if c.distance < margin => format!(
                        "Interference: {} and {} are {} m apart.",
                        c.pair[0],
                        c.pair[1],
                        num(c.distance)
                    ),
                    Some(c) => format!(
                        "No interference: the closest bodies are {} m apart.",
                        num(c.distance)
                    ),
                    None => String::new(),
                };
                match &e.readout {
                    Ok(_) => format!(
                        "The mechanism at this pose, every joint within its limits. {clearance}"
                    ),
                    Err(m) => format!("The mechanism at this pose: {m}. {clearance}"),
                }
            }
            View::Velocity => match (&e.velocity, &e.readout) {
                (Some(v), Ok(r)) => format!(
                    "The velocity polytopes over {}: the mixed polytope has {} vertices and {} facets, volume m = {} {}, mu min = {} {}.",
                    v.rows.join(", "),
                    r.indices.summary.vertices,
                    r.indices.summary.facets,
                    num(r.indices.summary.volume),
                    r.units.volume,
                    num(r.indices.summary.mu_min),
                    r.units.speed
                ),
                _ => "No velocity polytope at this pose.".to_owned(),
            },
        }
    }

    /// The pinned direction's readout, in the velocity view's top right.
    fn pinned_readout(&self, ui: &egui::Ui, rect: egui::Rect) {
        let d = &self.derived.shown().display;
        let (Some(pin), Some(v)) = (d.pinned, &self.derived.evaluation().velocity) else {
            return;
        };
        let e = self.derived.evaluation();
        let unit = e.readout.as_ref().map_or("", |r| r.units.speed.as_str());
        let text = match pick::exit(v, pin.target, pin.direction) {
            Some(p) => format!(
                "pinned; click empty space to unpin\n{}",
                pick::pick_text(&p, &v.rows, &e.actuators, unit)
            ),
            None => "pinned direction: that polytope is not shown or not bounded here".to_owned(),
        };
        let painter = ui.painter_at(rect);
        let galley = painter.layout(
            text,
            egui::FontId::monospace(11.0),
            ui.visuals().text_color(),
            (rect.width() * 0.5).max(120.0),
        );
        let pos = rect.right_top() + egui::vec2(-8.0 - galley.size().x, 26.0);
        painter.rect_filled(
            egui::Rect::from_min_size(pos, galley.size()).expand(4.0),
            4.0,
            ui.visuals().extreme_bg_color.gamma_multiply(0.85),
        );
        painter.galley(pos, galley, ui.visuals().text_color());
    }

    /// Hover on the velocity view: near a vertex of the mixed polytope,
    /// which actuator speeds make it; elsewhere on a polytope's surface,
    /// the largest speed along the direction through that point and where
    /// each actuator stands (a parry3d ray cast, [`pick`]). Returns the new
    /// pinned direction on a click: `Some(None)` unpins.
    fn hover_vertex(
        &self,
        ui: &egui::Ui,
        resp: &egui::Response,
        rect: egui::Rect,
        cam: &OrbitCamera,
    ) -> Option<Option<Pinned>> {
        let v = self.derived.evaluation().velocity.as_ref()?;
        let d = &self.derived.shown().display;
        // A tap on a touch screen leaves no hover position: the tap's.
        let pos = resp.hover_pos().or(resp.interact_pointer_pos())?;
        let size = [rect.width(), rect.height()];
        let mut best: Option<(f32, usize, egui::Pos2)> = None;
        if d.mixed || d.sweep {
            for (k, vert) in v.boundary.vertices.iter().enumerate() {
                #[allow(clippy::cast_possible_truncation)]
                let p = vert.point.map(|x| x as f32);
                if let Some(s) = cam.project(p, size) {
                    let sp = rect.min + egui::vec2(s[0], s[1]);
                    let d = sp.distance(pos);
                    if d < 10.0 && best.is_none_or(|b| d < b.0) {
                        best = Some((d, k, sp));
                    }
                }
            }
        }
        let e = self.derived.evaluation();
        let marker = egui::Stroke::new(2.0, egui::Color32::from_rgb(250, 200, 20));
        let (text, id, pin) = if let Some((_, k, sp)) = best {
            ui.painter().circle_stroke(sp, 5.0, marker);
            let t = explore::vertex_text(&v.boundary.vertices[k], &v.rows, &e.actuators, e);
            let pin = Pinned {
                direction: v.boundary.vertices[k].point,
                target: PickTarget::Mixed,
            };
            (t, "vertex", Some(pin))
        } else {
            let local = pos - rect.min;
            let hit = cam
                .ray([local.x, local.y], size)
                .and_then(|(o, dir)| pick::pick(v, d, o, dir));
            match hit {
                Some((p, at)) => {
                    #[allow(clippy::cast_possible_truncation)]
                    if let Some(s) = cam.project(at.map(|x| x as f32), size) {
                        ui.painter().circle_filled(
                            rect.min + egui::vec2(s[0], s[1]),
                            3.5,
                            marker.color,
                        );
                    }
                    let unit = e.readout.as_ref().map_or("", |r| r.units.speed.as_str());
                    let t = pick::pick_text(&p, &v.rows, &e.actuators, unit);
                    let pin = Pinned {
                        direction: p.direction,
                        target: p.target,
                    };
                    (t, "pick", Some(pin))
                }
                None => {
                    return resp.clicked().then_some(None);
                }
            }
        };
        egui::Tooltip::always_open(
            ui.ctx().clone(),
            ui.layer_id(),
            resp.id.with(id),
            egui::PopupAnchor::Pointer,
        )
        .show(|ui| {
            ui.label(egui::RichText::new(format!("{text}\nclick: pin this direction")).monospace());
        });
        resp.clicked().then_some(pin)
    }
}

/// The keys of a focused 3D view: arrows turn it (Shift: pan), + and −
/// or PageUp and PageDown zoom, Home resets the camera.
fn keys_move(ui: &egui::Ui, cam: &mut OrbitCamera, side: f32) {
    use egui::Key;
    const STEP: f32 = 12.0;
    ui.input(|i| {
        let shift = i.modifiers.shift;
        let mut d = [0.0_f32; 2];
        for (k, v) in [
            (Key::ArrowLeft, [-STEP, 0.0]),
            (Key::ArrowRight, [STEP, 0.0]),
            (Key::ArrowUp, [0.0, -STEP]),
            (Key::ArrowDown, [0.0, STEP]),
        ] {
            if i.key_pressed(k) {
                d = [d[0] + v[0], d[1] + v[1]];
            }
        }
        if d != [0.0, 0.0] {
            if shift {
                cam.pan(d, side);
            } else {
                cam.rotate(d);
            }
        }
        if i.key_pressed(Key::Plus) || i.key_pressed(Key::Equals) || i.key_pressed(Key::PageUp) {
            cam.zoom_by(1.15);
        }
        if i.key_pressed(Key::Minus) || i.key_pressed(Key::PageDown) {
            cam.zoom_by(1.0 / 1.15);
        }
        if i.key_pressed(Key::Home) {
            cam.reset();
        }
    });
}
