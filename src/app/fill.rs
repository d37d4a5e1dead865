//! Solid fills drawn by a minimal pipeline (`shaders/fill.wgsl`) instead of
//! egui's mesh shader: the plots' backgrounds. On a software rasteriser
//! (lavapipe, SwiftShader) egui's textured, blended fill of a rect costs
//! many times a plain one (docs/PERFORMANCE.md, *Frame cost on a software rasteriser*); the plots' backgrounds
//! are the largest rects egui would fill.

use egui_plot::{Plot, PlotResponse, PlotUi};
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
