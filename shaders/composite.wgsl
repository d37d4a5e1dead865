// Composites a 3D view's rendered image into egui's frame: one texel per
// pixel, read with textureLoad (no sampler, no filtering) and written
// without blending. On a software rasteriser this costs a small fraction of
// drawing the same image through egui's textured, blended shader (README,
// "Frame cost").

struct Placement {
    // The view's top-left corner in framebuffer pixels.
    origin: vec2<f32>,
    _pad: vec2<f32>,
};

@group(0) @binding(0) var image: texture_2d<f32>;
@group(0) @binding(1) var<uniform> placement: Placement;

// One triangle that covers the viewport (egui sets it to the view's rect).
@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let x = f32(i32(i & 1u) * 4 - 1);
    let y = f32(i32(i >> 1u) * 4 - 1);
    return vec4<f32>(x, y, 0.0, 1.0);
}

// The image's texel under a frame pixel (its sRGB-encoded bytes, as egui
// shows texture bytes).
fn texel_at(frag: vec4<f32>) -> vec4<f32> {
    let size = vec2<i32>(textureDimensions(image));
    let texel = clamp(vec2<i32>(floor(frag.xy - placement.origin)), vec2<i32>(0), size - vec2<i32>(1));
    return textureLoad(image, texel, 0);
}

@fragment
fn fs_main(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    return texel_at(frag);
}

// The same for an sRGB target, which encodes what it is given: decode the
// image's sRGB bytes to linear first, so the pixel ends up unchanged.
@fragment
fn fs_srgb_target(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let c = texel_at(frag);
    let lo = c.rgb / 12.92;
    let hi = pow((c.rgb + vec3<f32>(0.055)) / 1.055, vec3<f32>(2.4));
    return vec4<f32>(select(hi, lo, c.rgb <= vec3<f32>(0.04045)), c.a);
}

