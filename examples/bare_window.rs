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
//! The ratio of the two medians is what docs/PERFORMANCE.md reports per mode.
//!
//! More baselines, to tell egui's cost from the rasteriser's:
//! `BARE_PANEL=1` adds one `CentralPanel` (one window-sized layer of egui
//! fill, egui's textured and blended shader); `BARE_QUAD=1` instead draws
//! one window-sized quad through a paint callback with a minimal pipeline
//! (a constant colour, no texture, no blending). `BARE_WIDGETS=N` adds N
//! small rounded rects with a word in each (50 × 20 points), the size of a
//! button: what a shape costs apart from its pixels. `BARE_NODITHER=1`
//! turns off egui-wgpu's dithering (it made no difference on lavapipe).

#[cfg(not(target_arch = "wasm32"))]
fn main() -> eframe::Result {
    let exit_after: Option<u64> = std::env::var("MANIPULAB_EXIT_AFTER_FRAMES")
        .ok()
        .and_then(|v| v.parse().ok());
    let panel = std::env::var_os("BARE_PANEL").is_some();
    // `BARE_QUAD=blend` blends it (premultiplied alpha, as egui does),
    // `BARE_QUAD=tex` samples a texture (bilinear, as egui does) and
    // `BARE_QUAD=texblend` does both: which of egui's two steps costs.
    let quad_kind = std::env::var("BARE_QUAD").ok();
    let quad = quad_kind.is_some();
    let widgets: usize = std::env::var("BARE_WIDGETS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0);
    let mut options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("bare window")
            .with_inner_size([1280.0, 800.0]),
        ..Default::default()
    };
    options.wgpu_options.surface.present_mode = egui_wgpu::wgpu::PresentMode::AutoNoVsync;
    if std::env::var_os("BARE_NODITHER").is_some() {
        options.dithering = false;
    }
    eframe::run_native(
        "bare window",
        options,
        Box::new(move |cc| {
            if quad && let Some(rs) = &cc.wgpu_render_state {
                let kind = quad_kind.as_deref().unwrap_or("");
                let pipeline = quad_pipeline(rs, kind.contains("blend"), kind.contains("tex"));
                rs.renderer.write().callback_resources.insert(pipeline);
            }
            Ok(Box::new(Bare {
                exit_after,
                intervals: Vec::new(),
                last: None,
                frames: 0,
                panel,
                quad,
                widgets,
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
    quad: bool,
    widgets: usize,
}

#[cfg(not(target_arch = "wasm32"))]
impl eframe::App for Bare {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let now = std::time::Instant::now();
        if let Some(last) = self.last.replace(now) {
            self.intervals.push((now - last).as_secs_f64() * 1e3);
        }
        self.frames += 1;
        if self.quad {
            let rect = ui.ctx().content_rect();
            ui.painter()
                .add(egui_wgpu::Callback::new_paint_callback(rect, Quad));
        }
        for k in 0..self.widgets {
            #[allow(clippy::cast_precision_loss)]
            let (col, row) = ((k % 20) as f32, (k / 20) as f32);
            let r = egui::Rect::from_min_size(
                egui::pos2(10.0 + col * 60.0, 40.0 + row * 30.0),
                egui::vec2(50.0, 20.0),
            );
            let p = ui.painter();
            p.rect_filled(r, 2.0, egui::Color32::from_gray(60));
            p.text(
                r.center(),
                egui::Align2::CENTER_CENTER,
                "text",
                egui::FontId::proportional(12.0),
                egui::Color32::WHITE,
            );
        }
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

/// The minimal pipeline of `BARE_QUAD`: one triangle over the viewport.
#[cfg(not(target_arch = "wasm32"))]
struct QuadPipeline(
    egui_wgpu::wgpu::RenderPipeline,
    Option<egui_wgpu::wgpu::BindGroup>,
);

#[cfg(not(target_arch = "wasm32"))]
fn quad_pipeline(rs: &egui_wgpu::RenderState, blend: bool, tex: bool) -> QuadPipeline {
    use egui_wgpu::wgpu;
    let fs = if tex {
        "@group(0) @binding(0) var t: texture_2d<f32>;
         @group(0) @binding(1) var s: sampler;
         @fragment fn fs(@builtin(position) p: vec4<f32>) -> @location(0) vec4<f32> {
             return vec4<f32>(0.1, 0.1, 0.12, 1.0) * textureSample(t, s, p.xy / 2048.0);
         }"
    } else {
        "@fragment fn fs() -> @location(0) vec4<f32> {
             return vec4<f32>(0.1, 0.1, 0.12, 1.0);
         }"
    };
    let shader = rs
        .device
        .create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("bare quad"),
            source: wgpu::ShaderSource::Wgsl(
                format!(
                    "@vertex fn vs(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {{
                         let x = f32(i32(i & 1u) * 4 - 1);
                         let y = f32(i32(i >> 1u) * 4 - 1);
                         return vec4<f32>(x, y, 0.0, 1.0);
                     }}
                     {fs}"
                )
                .into(),
            ),
        });
    let (bind_layout, bind) = if tex {
        let bl = rs
            .device
            .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("bare quad"),
                entries: &[
                    wgpu::BindGroupLayoutEntry {
                        binding: 0,
                        visibility: wgpu::ShaderStages::FRAGMENT,
                        ty: wgpu::BindingType::Texture {
                            sample_type: wgpu::TextureSampleType::Float { filterable: true },
                            view_dimension: wgpu::TextureViewDimension::D2,
                            multisampled: false,
                        },
                        count: None,
                    },
                    wgpu::BindGroupLayoutEntry {
                        binding: 1,
                        visibility: wgpu::ShaderStages::FRAGMENT,
                        ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                        count: None,
                    },
                ],
            });
        let texture = rs.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("bare quad"),
            size: wgpu::Extent3d {
                width: 64,
                height: 64,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba8Unorm,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        let sampler = rs.device.create_sampler(&wgpu::SamplerDescriptor {
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let bg = rs.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("bare quad"),
            layout: &bl,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(&view),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::Sampler(&sampler),
                },
            ],
        });
        (Some(bl), Some(bg))
    } else {
        (None, None)
    };
    let layouts: Vec<Option<&wgpu::BindGroupLayout>> = bind_layout.iter().map(Some).collect();
    let layout = rs
        .device
        .create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("bare quad"),
            bind_group_layouts: &layouts,
            immediate_size: 0,
        });
    QuadPipeline(
        rs.device
            .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("bare quad"),
                layout: Some(&layout),
                vertex: wgpu::VertexState {
                    module: &shader,
                    entry_point: Some("vs"),
                    compilation_options: wgpu::PipelineCompilationOptions::default(),
                    buffers: &[],
                },
                primitive: wgpu::PrimitiveState::default(),
                depth_stencil: None,
                multisample: wgpu::MultisampleState::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &shader,
                    entry_point: Some("fs"),
                    compilation_options: wgpu::PipelineCompilationOptions::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format: rs.target_format,
                        blend: blend.then_some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING),
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            }),
        bind,
    )
}

#[cfg(not(target_arch = "wasm32"))]
struct Quad;

#[cfg(not(target_arch = "wasm32"))]
impl egui_wgpu::CallbackTrait for Quad {
    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        pass: &mut egui_wgpu::wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        if let Some(QuadPipeline(p, bind)) = resources.get::<QuadPipeline>() {
            pass.set_pipeline(p);
            if let Some(b) = bind {
                pass.set_bind_group(0, b, &[]);
            }
            pass.draw(0..3, 0..1);
        }
    }
}

#[cfg(target_arch = "wasm32")]
fn main() {}
