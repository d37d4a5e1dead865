// manipulab 3D views: lit translucent/opaque triangles and lines.
//
// Colours arrive in linear RGB with straight alpha; the target is sRGB.
// Lighting is two-sided Blinn-Phong with a key light that follows the
// camera. Translucent convex bodies are drawn twice, back faces first
// (fs_back) and front faces second (fs_front), which sorts a convex body
// exactly; facing is decided from the outward normal and the eye, so it
// does not depend on triangle winding.

struct Uniforms {
    view_proj: mat4x4<f32>,
    eye: vec4<f32>,
    light: vec4<f32>,
};

@group(0) @binding(0) var<uniform> u: Uniforms;

struct MeshIn {
    @location(0) pos: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
};

struct MeshOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
};

@vertex
fn vs_mesh(v: MeshIn) -> MeshOut {
    var o: MeshOut;
    o.clip = u.view_proj * vec4<f32>(v.pos, 1.0);
    o.world = v.pos;
    o.normal = v.normal;
    o.color = v.color;
    return o;
}

// The views render into a plain (non-sRGB) 8-bit texture that egui shows
// as it shows its own textures, as gamma-encoded values: colours are lit
// in linear RGB and encoded to sRGB on output.
fn encode(rgb: vec3<f32>) -> vec3<f32> {
    let c = clamp(rgb, vec3<f32>(0.0), vec3<f32>(1.0));
    let lo = c * 12.92;
    let hi = 1.055 * pow(c, vec3<f32>(1.0 / 2.4)) - vec3<f32>(0.055);
    return select(hi, lo, c <= vec3<f32>(0.0031308));
}

fn shade(f: MeshOut, n_in: vec3<f32>) -> vec4<f32> {
    let view = normalize(u.eye.xyz - f.world);
    var n = normalize(n_in);
    if (dot(n, view) < 0.0) {
        n = -n;
    }
    let l = normalize(u.light.xyz);
    let diffuse = max(dot(n, l), 0.0);
    let fill = max(dot(n, -l), 0.0) * 0.2;
    let h = normalize(l + view);
    let spec = pow(max(dot(n, h), 0.0), 48.0) * 0.3;
    let rgb = f.color.rgb * (0.32 + 0.6 * diffuse + fill) + vec3<f32>(spec) * f.color.a;
    return vec4<f32>(encode(rgb), f.color.a);
}

@fragment
fn fs_mesh(f: MeshOut) -> @location(0) vec4<f32> {
    return shade(f, f.normal);
}

fn facing(f: MeshOut) -> f32 {
    return dot(f.normal, u.eye.xyz - f.world);
}

@fragment
fn fs_back(f: MeshOut) -> @location(0) vec4<f32> {
    if (facing(f) > 0.0) {
        discard;
    }
    return shade(f, f.normal);
}

@fragment
fn fs_front(f: MeshOut) -> @location(0) vec4<f32> {
    if (facing(f) <= 0.0) {
        discard;
    }
    return shade(f, f.normal);
}

struct LineIn {
    @location(0) pos: vec3<f32>,
    @location(1) color: vec4<f32>,
};

struct LineOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
};

@vertex
fn vs_line(v: LineIn) -> LineOut {
    var o: LineOut;
    o.clip = u.view_proj * vec4<f32>(v.pos, 1.0);
    // Pull lines slightly towards the eye so edges win over their faces.
    o.clip.z = o.clip.z - 0.0005 * o.clip.w;
    o.color = v.color;
    return o;
}

@fragment
fn fs_line(f: LineOut) -> @location(0) vec4<f32> {
    return vec4<f32>(encode(f.color.rgb), f.color.a);
}
