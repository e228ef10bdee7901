// FXAA (after T. Lottes' FXAA 3.11 "console" variant) as a full-screen pass on the GPU,
// the same algorithm and constants as the CPU reference `fxaa::apply_cpu`: the input
// holds sRGB-encoded colour (the scene pass encodes it, `shader.wgsl` fs_encoded), so
// luma and blends work in the encoded values as FXAA is meant to. A pixel whose luma
// contrast with its four diagonal neighbours is below the threshold is left alone; else
// the edge direction follows from the luma gradient and the pixel is blended from
// bilinear taps along the edge. The outermost rows and columns are left alone.

@group(0) @binding(0) var src: texture_2d<f32>;
@group(0) @binding(1) var bilinear: sampler;

const EDGE_THRESHOLD_MIN: f32 = 0.0312;
const EDGE_THRESHOLD: f32 = 0.125;
const REDUCE_MIN: f32 = 0.0078125;   // 1/128
const REDUCE_MUL: f32 = 0.125;       // 1/8
const SPAN_MAX: f32 = 8.0;

// one triangle covering the viewport (vertices 0, 1, 2)
@vertex
fn vs_full(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

fn luma(c: vec3<f32>) -> f32 {
    return dot(c, vec3<f32>(0.299, 0.587, 0.114));
}

@fragment
fn fs_fxaa(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let size = vec2<i32>(textureDimensions(src));
    let p = vec2<i32>(pos.xy);
    let m = textureLoad(src, p, 0).rgb;
    if (p.x == 0 || p.y == 0 || p.x + 1 >= size.x || p.y + 1 >= size.y) {
        return vec4<f32>(m, 1.0);
    }
    let l_m = luma(m);
    let l_nw = luma(textureLoad(src, p + vec2<i32>(-1, -1), 0).rgb);
    let l_ne = luma(textureLoad(src, p + vec2<i32>(1, -1), 0).rgb);
    let l_sw = luma(textureLoad(src, p + vec2<i32>(-1, 1), 0).rgb);
    let l_se = luma(textureLoad(src, p + vec2<i32>(1, 1), 0).rgb);
    let l_min = min(l_m, min(min(l_nw, l_ne), min(l_sw, l_se)));
    let l_max = max(l_m, max(max(l_nw, l_ne), max(l_sw, l_se)));
    if (l_max - l_min < max(EDGE_THRESHOLD_MIN, l_max * EDGE_THRESHOLD)) {
        return vec4<f32>(m, 1.0);
    }
    var dir = vec2<f32>(-((l_nw + l_ne) - (l_sw + l_se)), (l_nw + l_sw) - (l_ne + l_se));
    let reduce = max((l_nw + l_ne + l_sw + l_se) * (0.25 * REDUCE_MUL), REDUCE_MIN);
    let rcp_min = 1.0 / (min(abs(dir.x), abs(dir.y)) + reduce);
    dir = clamp(dir * rcp_min, vec2<f32>(-SPAN_MAX), vec2<f32>(SPAN_MAX));
    let texel = 1.0 / vec2<f32>(size);
    let c = pos.xy;
    let a = 0.5 * (textureSampleLevel(src, bilinear, (c + dir * (1.0 / 3.0 - 0.5)) * texel, 0.0).rgb
        + textureSampleLevel(src, bilinear, (c + dir * (2.0 / 3.0 - 0.5)) * texel, 0.0).rgb);
    let b = 0.5 * a + 0.25 * (textureSampleLevel(src, bilinear, (c - 0.5 * dir) * texel, 0.0).rgb
        + textureSampleLevel(src, bilinear, (c + 0.5 * dir) * texel, 0.0).rgb);
    let l_b = luma(b);
    if (l_b < l_min || l_b > l_max) {
        return vec4<f32>(a, 1.0);
    }
    return vec4<f32>(b, 1.0);
}
