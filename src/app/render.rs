//! The wgpu renderer of the 3D views (shaders in `shaders/scene.wgsl`).
//!
//! Each view renders offscreen into its own MSAA colour and depth targets,
//! resolved into a texture: the view owns its depth buffer and sample count
//! whatever the surrounding egui pass uses, and it renders only when what
//! it shows changed. Every frame the texture is composited into egui's pass
//! by a paint callback with its own pipeline (`shaders/composite.wgsl`: one
//! `textureLoad` per pixel, no blending), which on a software rasteriser
//! costs a small fraction of an egui image of the same size.

use egui_wgpu::RenderState;
use egui_wgpu::wgpu;
use egui_wgpu::wgpu::util::DeviceExt;

use super::camera::OrbitCamera;
use super::scene::{LineVertex, MeshVertex, Scene};

/// Not an sRGB format: egui samples a texture's bytes as gamma-encoded
/// values (its own textures are), so the shaders write sRGB-encoded colour
/// (`encode` in the shader) and the clear colour is encoded here.
const COLOR: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// The sRGB encoding of a linear RGB component in `[0, 1]`.
pub fn srgb_encode(v: f64) -> f64 {
    let v = v.clamp(0.0, 1.0);
    if v <= 0.003_130_8 {
        12.92 * v
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}
const DEPTH: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Uniforms {
    view_proj: [[f32; 4]; 4],
    eye: [f32; 4],
    light: [f32; 4],
}

/// Pipelines shared by all views.
pub struct Renderer3d {
    opaque: wgpu::RenderPipeline,
    back: wgpu::RenderPipeline,
    front: wgpu::RenderPipeline,
    lines: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    samples: u32,
    submit_ms: std::cell::Cell<f64>,
    composite: wgpu::RenderPipeline,
    composite_layout: wgpu::BindGroupLayout,
}

/// One view's targets and the egui texture that shows it.
pub struct ViewTarget {
    size: [u32; 2],
    msaa: Option<wgpu::TextureView>,
    resolve_view: wgpu::TextureView,
    depth: wgpu::TextureView,
    uniforms: wgpu::Buffer,
    bind: wgpu::BindGroup,
    geometry: Option<(u64, Geometry)>,
    /// What the resolved image shows: the scene generation, camera and
    /// background it was rendered with (its size is the target's).
    shown: Option<(u64, OrbitCamera, [f64; 3])>,
    /// The image's placement in the frame (pixels), as last written.
    placement: wgpu::Buffer,
    placed_at: Option<[f32; 2]>,
    /// The resolved image and its placement, for the composite pipeline.
    composite_bind: wgpu::BindGroup,
}

/// Where the composite shader reads a view's image (`shaders/composite.wgsl`).
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Placement {
    origin: [f32; 2],
    pad: [f32; 2],
}

/// The paint callback of an [`overlay_pipeline`]: one triangle over the
/// callback's rect with one bind group (a view's image, a fill's colour).
pub struct Overlay {
    pub(super) pipeline: wgpu::RenderPipeline,
    pub(super) bind: wgpu::BindGroup,
}

impl egui_wgpu::CallbackTrait for Overlay {
    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        _resources: &egui_wgpu::CallbackResources,
    ) {
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.bind, &[]);
        pass.draw(0..3, 0..1);
    }
}

/// A scene uploaded to vertex buffers.
struct Geometry {
    opaque: Option<(wgpu::Buffer, u32)>,
    lines: Option<(wgpu::Buffer, u32)>,
    bodies: Vec<(wgpu::Buffer, u32)>,
}

impl Geometry {
    fn upload(device: &wgpu::Device, scene: &Scene) -> Self {
        let buffer = |label, bytes: &[u8], n: usize| {
            (
                device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some(label),
                    contents: bytes,
                    usage: wgpu::BufferUsages::VERTEX,
                }),
                count(n),
            )
        };
        Self {
            opaque: (!scene.opaque.is_empty()).then(|| {
                buffer(
                    "opaque",
                    bytemuck::cast_slice(&scene.opaque),
                    scene.opaque.len(),
                )
            }),
            lines: (!scene.lines.is_empty()).then(|| {
                buffer(
                    "lines",
                    bytemuck::cast_slice(&scene.lines),
                    scene.lines.len(),
                )
            }),
            bodies: scene
                .translucent
                .iter()
                .filter(|b| !b.is_empty())
                .map(|b| buffer("body", bytemuck::cast_slice(b), b.len()))
                .collect(),
        }
    }
}

fn mesh_layout() -> wgpu::VertexBufferLayout<'static> {
    const ATTRS: [wgpu::VertexAttribute; 3] =
        wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x4];
    wgpu::VertexBufferLayout {
        array_stride: size_of::<MeshVertex>() as wgpu::BufferAddress,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &ATTRS,
    }
}

fn line_layout() -> wgpu::VertexBufferLayout<'static> {
    const ATTRS: [wgpu::VertexAttribute; 2] =
        wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x4];
    wgpu::VertexBufferLayout {
        array_stride: size_of::<LineVertex>() as wgpu::BufferAddress,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &ATTRS,
    }
}

impl Renderer3d {
    /// Build the pipelines on egui's device.
    pub fn new(rs: &RenderState) -> Self {
        let device = &rs.device;
        let flags = rs.adapter.get_texture_format_features(COLOR).flags;
        let want = msaa_from_env().unwrap_or(4);
        let samples = if want > 1 && flags.sample_count_supported(want) {
            want
        } else {
            1
        };
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("manipulab scene"),
            source: wgpu::ShaderSource::Wgsl(include_str!("../../shaders/scene.wgsl").into()),
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("manipulab uniforms"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("manipulab scene"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let blend = wgpu::BlendState {
            color: wgpu::BlendComponent {
                src_factor: wgpu::BlendFactor::SrcAlpha,
                dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha,
                operation: wgpu::BlendOperation::Add,
            },
            alpha: wgpu::BlendComponent::OVER,
        };
        let make = |label: &str,
                    vs: &str,
                    fs: &str,
                    buffer: wgpu::VertexBufferLayout<'static>,
                    topology: wgpu::PrimitiveTopology,
                    depth_write: bool| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &shader,
                    entry_point: Some(vs),
                    compilation_options: wgpu::PipelineCompilationOptions::default(),
                    buffers: &[Some(buffer)],
                },
                primitive: wgpu::PrimitiveState {
                    topology,
                    cull_mode: None,
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH,
                    depth_write_enabled: Some(depth_write),
                    depth_compare: Some(wgpu::CompareFunction::LessEqual),
                    stencil: wgpu::StencilState::default(),
                    bias: wgpu::DepthBiasState::default(),
                }),
                multisample: wgpu::MultisampleState {
                    count: samples,
                    ..Default::default()
                },
                fragment: Some(wgpu::FragmentState {
                    module: &shader,
                    entry_point: Some(fs),
                    compilation_options: wgpu::PipelineCompilationOptions::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format: COLOR,
                        blend: Some(blend),
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let (composite, composite_layout) = composite_pipeline(rs);
        let tri = wgpu::PrimitiveTopology::TriangleList;
        Self {
            opaque: make("opaque", "vs_mesh", "fs_mesh", mesh_layout(), tri, true),
            back: make(
                "back faces",
                "vs_mesh",
                "fs_back",
                mesh_layout(),
                tri,
                false,
            ),
            front: make(
                "front faces",
                "vs_mesh",
                "fs_front",
                mesh_layout(),
                tri,
                false,
            ),
            lines: make(
                "lines",
                "vs_line",
                "fs_line",
                line_layout(),
                wgpu::PrimitiveTopology::LineList,
                true,
            ),
            layout,
            samples,
            submit_ms: std::cell::Cell::new(0.0),
            composite,
            composite_layout,
        }
    }

    /// Time spent in `queue.submit` since the last call, ms: with a
    /// software rasteriser (lavapipe, llvmpipe) the rasterising happens
    /// there, on the CPU; on a GPU it is a hand-off.
    pub fn take_submit_ms(&self) -> f64 {
        self.submit_ms.replace(0.0)
    }

    fn target(&self, rs: &RenderState, size: [u32; 2], old: Option<ViewTarget>) -> ViewTarget {
        let device = &rs.device;
        let extent = wgpu::Extent3d {
            width: size[0],
            height: size[1],
            depth_or_array_layers: 1,
        };
        let tex = |label, format, samples, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: extent,
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let resolve = tex(
            "view colour",
            COLOR,
            1,
            wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_SRC,
        );
        let resolve_view = resolve.create_view(&wgpu::TextureViewDescriptor::default());
        let msaa = (self.samples > 1).then(|| {
            tex(
                "view msaa",
                COLOR,
                self.samples,
                wgpu::TextureUsages::RENDER_ATTACHMENT,
            )
            .create_view(&wgpu::TextureViewDescriptor::default())
        });
        let depth = tex(
            "view depth",
            DEPTH,
            self.samples,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        )
        .create_view(&wgpu::TextureViewDescriptor::default());
        let (uniforms, bind, placement) = match old {
            Some(o) => (o.uniforms, o.bind, o.placement),
            None => {
                let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("view uniforms"),
                    size: size_of::<Uniforms>() as wgpu::BufferAddress,
                    usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                });
                let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("view uniforms"),
                    layout: &self.layout,
                    entries: &[wgpu::BindGroupEntry {
                        binding: 0,
                        resource: uniforms.as_entire_binding(),
                    }],
                });
                let placement = device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("view placement"),
                    size: size_of::<Placement>() as wgpu::BufferAddress,
                    usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                });
                (uniforms, bind, placement)
            }
        };
        let composite_bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("view composite"),
            layout: &self.composite_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(&resolve_view),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: placement.as_entire_binding(),
                },
            ],
        });
        ViewTarget {
            geometry: None,
            shown: None,
            size,
            msaa,
            resolve_view,
            depth,
            uniforms,
            bind,
            placement,
            placed_at: None,
            composite_bind,
        }
    }

    /// Render `scene` seen by `camera` into `slot` (created or resized as
    /// needed) at `size` pixels; returns whether it was rendered now. It is rendered only when the target is
    /// new (a new size, or a new renderer with its own sample count) or
    /// `generation`, `camera` or `background` (the theme) changed since the
    /// last render: an idle frame submits no work. The scene's vertex
    /// buffers are uploaded again only when `generation` changed.
    #[allow(clippy::too_many_arguments)]
    pub fn render(
        &self,
        rs: &RenderState,
        slot: &mut Option<ViewTarget>,
        size: [u32; 2],
        camera: &OrbitCamera,
        scene: &Scene,
        generation: u64,
        background: [f64; 3],
    ) -> bool {
        let size = [size[0].clamp(1, 8192), size[1].clamp(1, 8192)];
        if slot.as_ref().is_none_or(|t| t.size != size) {
            let old = slot.take();
            *slot = Some(self.target(rs, size, old));
        }
        let Some(t) = slot.as_mut() else {
            unreachable!("the view target was just created")
        };
        let key = (generation, *camera, background);
        if t.shown == Some(key) {
            return false;
        }
        t.shown = Some(key);
        if t.geometry.as_ref().is_none_or(|(g, _)| *g != generation) {
            t.geometry = Some((generation, Geometry::upload(&rs.device, scene)));
        }
        let t = &*t;
        let Some((_, geo)) = &t.geometry else {
            unreachable!("the geometry was just uploaded")
        };
        #[allow(clippy::cast_precision_loss)]
        let aspect = size[0] as f32 / size[1] as f32;
        let eye = camera.eye();
        let back = nalgebra::Vector3::from(eye) - nalgebra::Vector3::from(camera.target);
        let light = back.normalize() + nalgebra::Vector3::new(0.3, -0.2, 0.8);
        let u = Uniforms {
            view_proj: camera.view_projection(aspect).into(),
            eye: [eye[0], eye[1], eye[2], 1.0],
            light: [light.x, light.y, light.z, 0.0],
        };
        rs.queue
            .write_buffer(&t.uniforms, 0, bytemuck::bytes_of(&u));
        let device = &rs.device;
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("manipulab view"),
        });
        {
            let (view, resolve_target) = match &t.msaa {
                Some(m) => (m, Some(&t.resolve_view)),
                None => (&t.resolve_view, None),
            };
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("manipulab view"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view,
                    depth_slice: None,
                    resolve_target,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color {
                            r: srgb_encode(background[0]),
                            g: srgb_encode(background[1]),
                            b: srgb_encode(background[2]),
                            a: 1.0,
                        }),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &t.depth,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_bind_group(0, &t.bind, &[]);
            if let Some((b, n)) = &geo.opaque {
                pass.set_pipeline(&self.opaque);
                pass.set_vertex_buffer(0, b.slice(..));
                pass.draw(0..*n, 0..1);
            }
            if let Some((b, n)) = &geo.lines {
                pass.set_pipeline(&self.lines);
                pass.set_vertex_buffer(0, b.slice(..));
                pass.draw(0..*n, 0..1);
            }
            for (b, n) in &geo.bodies {
                pass.set_vertex_buffer(0, b.slice(..));
                pass.set_pipeline(&self.back);
                pass.draw(0..*n, 0..1);
                pass.set_pipeline(&self.front);
                pass.draw(0..*n, 0..1);
            }
        }
        let commands = encoder.finish();
        let t0 = web_time::Instant::now();
        rs.queue.submit([commands]);
        self.submit_ms
            .set(self.submit_ms.get() + t0.elapsed().as_secs_f64() * 1e3);
        true
    }

    /// The paint callback that shows `target`'s image with its top-left
    /// corner at `origin` (frame pixels); add it over the view's rect.
    pub fn composite(
        &self,
        rs: &RenderState,
        target: &mut ViewTarget,
        origin: [f32; 2],
    ) -> Overlay {
        if target.placed_at != Some(origin) {
            let p = Placement {
                origin,
                pad: [0.0; 2],
            };
            rs.queue
                .write_buffer(&target.placement, 0, bytemuck::bytes_of(&p));
            target.placed_at = Some(origin);
        }
        Overlay {
            pipeline: self.composite.clone(),
            bind: target.composite_bind.clone(),
        }
    }
}

/// The composite pipeline and its bind group layout, for egui's pass: its
/// target format, one sample, no depth. An sRGB target gets the variant that
/// decodes the image's sRGB bytes first (the target encodes them again).
fn composite_pipeline(rs: &RenderState) -> (wgpu::RenderPipeline, wgpu::BindGroupLayout) {
    let device = &rs.device;
    let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("manipulab composite"),
        entries: &[
            wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: false },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                count: None,
            },
            wgpu::BindGroupLayoutEntry {
                binding: 1,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            },
        ],
    });
    let pipeline = overlay_pipeline(
        rs,
        "manipulab composite",
        include_str!("../../shaders/composite.wgsl"),
        &layout,
    );
    (pipeline, layout)
}

/// A pipeline that draws into egui's pass over a paint callback's rect:
/// `vs_main` (one triangle over the viewport) and `fs_main`, or
/// `fs_srgb_target` on an sRGB target; one sample, no depth, no blending.
pub(super) fn overlay_pipeline(
    rs: &RenderState,
    label: &str,
    source: &str,
    layout: &wgpu::BindGroupLayout,
) -> wgpu::RenderPipeline {
    let device = &rs.device;
    let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(label),
        bind_group_layouts: &[Some(layout)],
        immediate_size: 0,
    });
    let fs = if rs.target_format.is_srgb() {
        "fs_srgb_target"
    } else {
        "fs_main"
    };
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout: Some(&pipeline_layout),
        vertex: wgpu::VertexState {
            module: &shader,
            entry_point: Some("vs_main"),
            compilation_options: wgpu::PipelineCompilationOptions::default(),
            buffers: &[],
        },
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil: None,
        multisample: wgpu::MultisampleState::default(),
        fragment: Some(wgpu::FragmentState {
            module: &shader,
            entry_point: Some(fs),
            compilation_options: wgpu::PipelineCompilationOptions::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: rs.target_format,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// `MANIPULAB_MSAA=1|2|4|8` overrides the sample count (native only).
fn msaa_from_env() -> Option<u32> {
    #[cfg(not(target_arch = "wasm32"))]
    {
        std::env::var("MANIPULAB_MSAA").ok()?.parse().ok()
    }
    #[cfg(target_arch = "wasm32")]
    {
        None
    }
}

fn count(n: usize) -> u32 {
    u32::try_from(n).unwrap_or(u32::MAX)
}

#[cfg(test)]
mod tests {
    use super::srgb_encode;

    #[test]
    fn srgb_encoding_matches_the_standard() {
        // IEC 61966-2-1: the linear segment, its joint, and mid-grey.
        assert!((srgb_encode(0.0)).abs() < 1e-15);
        assert!((srgb_encode(1.0) - 1.0).abs() < 1e-12);
        assert!((srgb_encode(0.002) - 0.025_84).abs() < 1e-12);
        assert!((srgb_encode(0.003_130_8) - 0.040_45).abs() < 1e-4);
        assert!((srgb_encode(0.214_041) - 0.5).abs() < 1e-5);
        // Out of range is clamped.
        assert!((srgb_encode(2.0) - 1.0).abs() < 1e-12);
        assert!(srgb_encode(-1.0).abs() < 1e-15);
    }
}
