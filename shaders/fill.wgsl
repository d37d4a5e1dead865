// A solid fill (the plots' backgrounds): one colour over the viewport
// (egui sets it to the callback's rect), no texture, no blending. On a
// software rasteriser this costs a small fraction of egui's textured,
// blended fill of the same rect (README, "Frame cost"). The colour is
// sRGB-encoded, as egui's colours are.

struct Fill {
    color: vec4<f32>,
};

@group(0) @binding(0) var<uniform> fill: Fill;

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let x = f32(i32(i & 1u) * 4 - 1);
    let y = f32(i32(i >> 1u) * 4 - 1);
    return vec4<f32>(x, y, 0.0, 1.0);
}

@fragment
fn fs_main() -> @location(0) vec4<f32> {
    return fill.color;
}

// For an sRGB target, which encodes what it is given: decode first.
@fragment
fn fs_srgb_target() -> @location(0) vec4<f32> {
    let c = fill.color;
    let lo = c.rgb / 12.92;
    let hi = pow((c.rgb + vec3<f32>(0.055)) / 1.055, vec3<f32>(2.4));
    return vec4<f32>(select(hi, lo, c.rgb <= vec3<f32>(0.04045)), c.a);
}
