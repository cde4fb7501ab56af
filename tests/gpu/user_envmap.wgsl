// A shader of a user of `sds shader`, written from docs/gpu.md alone: an environment map stored
// in Peirce-style quincuncial layout with the equal-area Lambert projection and Shirley's method
// (`quincuncial/lambert/shirley`), one square texture of W x W texels covering the whole sphere.
//
// Build the module by putting the generated code in front of this file:
//
//     sds shader quincuncial/lambert/shirley --name env > envmap.wgsl
//     cat tests/gpu/user_envmap.wgsl >> envmap.wgsl
//
// The generated code brings env_forward / env_inverse (and its own example kernel env_main on
// group 0, bindings 0 and 1, which this file leaves alone: it uses bindings 2 to 4).
//
// Two kernels:
//   lookup: unit directions (x, y, z; z the north pole) -> texture coordinates uv in [0, 1]^2
//           (u east, v north at the map centre, as the square's x and y), what a sampler needs;
//   bake:   texel (i, j) of the W x W map -> the unit direction its centre shows.

struct Params {
    count: u32,   // lookup: number of directions
    width: u32,   // bake: W, the texture's side in texels
}

@group(0) @binding(2) var<uniform> params: Params;
@group(0) @binding(3) var<storage, read> dirs_in: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read_write> out: array<vec4<f32>>;

// (lon, lat) in radians of a unit vector. The builtin atan2 is a few ulp off on some drivers
// (docs/gpu.md); that is well below a texel here. asin(z) would be far worse next to the poles,
// so the latitude is atan2(z, |(x, y)|) too.
fn to_lonlat(d: vec3<f32>) -> vec2<f32> {
    return vec2<f32>(atan2(d.y, d.x), atan2(d.z, length(d.xy)));
}

fn from_lonlat(ll: vec2<f32>) -> vec3<f32> {
    let c = cos(ll.y);
    return vec3<f32>(c * cos(ll.x), c * sin(ll.x), sin(ll.y));
}

@compute @workgroup_size(64)
fn lookup(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if (i >= params.count) {
        return;
    }
    let d = normalize(dirs_in[i].xyz);
    let sq = env_forward(to_lonlat(d));  // the square [-1, 1]^2
    out[i] = vec4<f32>(0.5 * sq + 0.5, 0.0, 0.0);
}

@compute @workgroup_size(8, 8)
fn bake(@builtin(global_invocation_id) id: vec3<u32>) {
    let w = params.width;
    if (id.x >= w || id.y >= w) {
        return;
    }
    // texel centres; row j = 0 at the bottom (v = y = -1 side)
    let uv = (vec2<f32>(id.xy) + 0.5) / f32(w);
    let ll = env_inverse(2.0 * uv - 1.0);
    out[id.y * w + id.x] = vec4<f32>(from_lonlat(ll), 0.0);
}
