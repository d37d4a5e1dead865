//! Solid fills drawn by a minimal pipeline (`shaders/fill.wgsl`) instead of
//! egui's mesh shader: the plots' backgrounds. On a software rasteriser
//! (lavapipe, SwiftShader) egui's textured, blended fill of a rect costs
//! many times a plain one (docs/PERFORMANCE.md, *Frame cost on a software rasteriser*); the plots' backgrounds
//! are the largest rects egui would fill.

use egui_plot::{AxisHints, GridInput, GridMark, Plot, PlotResponse, PlotUi};
use egui_wgpu::RenderState;
use egui_wgpu::wgpu;

use super::render::{Overlay, overlay_pipeline};

/// The fill pipeline and its colour (one colour for every fill of a frame:
/// the theme's `extreme_bg_color`, which egui_plot would paint).
pub struct Fills {
    pipeline: wgpu::RenderPipeline,
    bind: wgpu::BindGroup,
    color: wgpu::Buffer,
    queue: wgpu::Queue,
    written: std::cell::Cell<Option<[f32; 4]>>,
}

impl Fills {
    /// The pipeline on egui's device, for its target format.
    pub fn new(rs: &RenderState) -> Self {
        let device = &rs.device;
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("manipulab fill"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let color = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("manipulab fill colour"),
            size: 16,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("manipulab fill"),
            layout: &layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: color.as_entire_binding(),
            }],
        });
        Self {
            pipeline: overlay_pipeline(
                rs,
                "manipulab fill",
                include_str!("../../shaders/fill.wgsl"),
                &layout,
            ),
            bind,
            color,
            queue: rs.queue.clone(),
            written: std::cell::Cell::new(None),
        }
    }

    /// A callback that fills its rect with `color` (opaque; every fill of
    /// a frame has the last colour asked for).
    fn fill(&self, color: egui::Color32) -> Overlay {
        let c = color.to_normalized_gamma_f32();
        if self.written.get() != Some(c) {
            self.queue
                .write_buffer(&self.color, 0, bytemuck::cast_slice(&c));
            self.written.set(Some(c));
        }
        Overlay {
            pipeline: self.pipeline.clone(),
            bind: self.bind.clone(),
        }
    }
}

/// Show `plot`, its background filled by `fills` when there are (else by
/// egui_plot itself): the same rect, colour and outline, drawn under the
/// plot's content.
pub fn show_plot<R>(
    ui: &mut egui::Ui,
    fills: Option<&Fills>,
    plot: Plot<'_>,
    content: impl FnOnce(&mut PlotUi<'_>) -> R,
) -> PlotResponse<R> {
    let plot = plot.x_grid_spacer(nice_grid).y_grid_spacer(nice_grid);
    let Some(fills) = fills else {
        return plot.show(ui, content);
    };
    // Two slots under everything the plot paints: the fill, its outline.
    let under = [
        ui.painter().add(egui::Shape::Noop),
        ui.painter().add(egui::Shape::Noop),
    ];
    let response = plot.show_background(false).show(ui, content);
    let rect = *response.transform.frame();
    let visuals = ui.visuals();
    let painter = ui.painter().with_clip_rect(rect);
    painter.set(
        under[0],
        egui_wgpu::Callback::new_paint_callback(rect, fills.fill(visuals.extreme_bg_color)),
    );
    painter.set(
        under[1],
        egui::epaint::RectShape::stroke(
            rect,
            2,
            visuals.widgets.noninteractive.bg_stroke,
            egui::StrokeKind::Inside,
        ),
    );
    response
}

/// An x axis whose tick labels show wherever they fit: labels from 32
/// points apart (egui_plot's 60 left a 300-point axis over a range of 0.5
/// without any), the fit check of egui_plot keeping them from overlapping.
pub fn x_axis<'a>(label: impl Into<egui::WidgetText>) -> AxisHints<'a> {
    AxisHints::new_x()
        .label(label)
        .label_spacing(32.0..=40.0)
        .formatter(tick_text)
}

/// A y axis as [`x_axis`]: labels from 16 points apart.
pub fn y_axis<'a>(label: impl Into<egui::WidgetText>) -> AxisHints<'a> {
    AxisHints::new_y()
        .label(label)
        .label_spacing(16.0..=22.0)
        .formatter(tick_text)
}

/// A tick's label with as many decimals as its step needs (0.55 at a step
/// of 0.05: egui_plot's own formatter chose its decimals by the range,
/// which printed 0.55 and 0.65 as 0.6 and 0.7).
#[allow(clippy::needless_pass_by_value)] // egui_plot's formatter takes the mark by value
pub fn tick_text(mark: GridMark, _range: &std::ops::RangeInclusive<f64>) -> String {
    let step = mark.step_size.abs();
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let decimals = if step.is_finite() && step > 0.0 {
        (-step.log10() - 1e-9).ceil().clamp(0.0, 12.0) as usize
    } else {
        3
    };
    let text = format!("{:.*}", decimals, mark.value);
    // No "-0.00".
    if text
        .trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        text.trim_start_matches('-').to_owned()
    } else {
        text
    }
}

/// Grid marks at 1, 2 or 5 × 10ᵏ, three nested levels from the smallest
/// step egui_plot asks for: its default has powers of ten alone, so a short
/// axis (0.35 to 0.8) had one labelled mark or none. Each value carries
/// the largest step it is a multiple of. At most 2 000 marks (a degenerate
/// range gives none).
#[allow(clippy::needless_pass_by_value)] // egui_plot's spacer takes its input by value
pub fn nice_grid(input: GridInput) -> Vec<GridMark> {
    let (lo, hi) = input.bounds;
    let base = input.base_step_size.abs();
    if !(lo.is_finite() && hi.is_finite() && base.is_finite() && base > 0.0 && hi > lo) {
        return Vec::new();
    }
    let p = 10f64.powf(base.log10().floor());
    let ladder = [1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0].map(|m| m * p);
    let Some(k) = ladder.iter().position(|s| *s >= base * (1.0 - 1e-9)) else {
        return Vec::new();
    };
    // Nested levels, each a multiple of the one below, so that labels of
    // two levels never mix (2, 4, 5, 6, 8): 1 → 5 → 10, 2 → 10 → 20,
    // 5 → 10 → 50.
    let s0 = ladder[k];
    let steps = match k % 3 {
        2 => [s0, 2.0 * s0, 10.0 * s0],
        _ => [s0, 5.0 * s0, 10.0 * s0],
    };
    let (first, last) = ((lo / steps[0]).ceil(), (hi / steps[0]).floor());
    let count = last - first;
    if count.is_nan() || count >= 2000.0 {
        return Vec::new();
    }
    let multiple = |v: f64, s: f64| ((v / s) - (v / s).round()).abs() < 1e-6;
    let mut marks = Vec::new();
    let mut i = first;
    while i <= last {
        let value = i * steps[0];
        let step_size = if multiple(value, steps[2]) {
            steps[2]
        } else if multiple(value, steps[1]) {
            steps[1]
        } else {
            steps[0]
        };
        marks.push(GridMark { value, step_size });
        i += 1.0;
    }
    marks
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_have_the_decimals_of_their_step() {
        let t = |value: f64, step_size: f64| tick_text(GridMark { value, step_size }, &(0.0..=1.0));
        assert_eq!(t(0.55, 0.05), "0.55");
        assert_eq!(t(0.6, 0.1), "0.6");
        assert_eq!(t(0.6, 0.02), "0.60");
        assert_eq!(t(20.0, 5.0), "20");
        assert_eq!(t(-1e-17, 0.1), "0.0");
        assert_eq!(t(0.001, 0.001), "0.001");
        assert_eq!(t(1.0, f64::NAN), "1.000");
    }

    #[test]
    fn nice_grid_marks_one_two_five() {
        let m = nice_grid(GridInput {
            bounds: (0.35, 0.8),
            base_step_size: 0.013,
        });
        // Steps 0.02, 0.1, 0.2: 0.36 … 0.8.
        assert_eq!(m.len(), 23);
        let at = |v: f64| {
            m.iter()
                .find(|g| (g.value - v).abs() < 1e-9)
                .map(|g| g.step_size)
        };
        assert!((at(0.5).unwrap() - 0.1).abs() < 1e-12);
        assert!((at(0.4).unwrap() - 0.2).abs() < 1e-12);
        assert!((at(0.7).unwrap() - 0.1).abs() < 1e-12);
        assert!((at(0.36).unwrap() - 0.02).abs() < 1e-12);
        // Five marks at 0.1 or coarser in range, not one.
        assert_eq!(m.iter().filter(|g| g.step_size > 0.099).count(), 5);
        // The levels nest: every mark of a level is one of the level below.
        for k in [0.013, 0.04, 0.07, 3.0, 700.0] {
            let m = nice_grid(GridInput {
                bounds: (-1.0, 1000.0),
                base_step_size: k,
            });
            let small = m.iter().map(|g| g.step_size).fold(f64::INFINITY, f64::min);
            for g in &m {
                let r = g.step_size / small;
                assert!(
                    (r - r.round()).abs() < 1e-9,
                    "step {} over {small}",
                    g.step_size
                );
            }
        }
        for bad in [
            (0.0, 0.0),
            (1.0, 0.0),
            (f64::NAN, 1.0),
            (0.0, f64::INFINITY),
        ] {
            assert!(
                nice_grid(GridInput {
                    bounds: bad,
                    base_step_size: 0.1
                })
                .is_empty()
            );
        }
        assert!(
            nice_grid(GridInput {
                bounds: (0.0, 1.0),
                base_step_size: 0.0
            })
            .is_empty()
        );
        assert!(
            nice_grid(GridInput {
                bounds: (-1e308, 1e308),
                base_step_size: 1e-300
            })
            .is_empty()
        );
        assert!(
            nice_grid(GridInput {
                bounds: (0.0, 1e6),
                base_step_size: 1e-3
            })
            .is_empty()
        );
    }
}
