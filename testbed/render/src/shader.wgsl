// Lit, vertex-coloured triangles: one directional light (a key light from the upper
// front left), hemispherical ambient and a weak specular; the floor, drawn by its own
// entry points (`vs_floor`, `fs_floor*`), gets a 5 cm checker so depth and motion read
// easily. `fs_main` and `fs_floor` write linear light into an sRGB target; `fs_encoded`
// and `fs_floor_encoded` write the encoded values into the FXAA pass's input.
//
// Kept cheap per pixel for CPU rasterisers (llvmpipe runs every pixel through the whole
// shader, masking rather than skipping branches): the light direction comes normalised
// in the uniforms, the specular power is five squarings, the colour (one per object) is
// a flat varying, not interpolated, and the floor's flat faces take their normal flat,
// without the renormalisation and the silhouette bend the rig's curved surfaces need.

struct Globals {
    view_proj: mat4x4<f32>,
    to_light: vec4<f32>,    // unit vector towards the light, world space
    eye: vec4<f32>,         // camera position
};

@group(0) @binding(0) var<uniform> g: Globals;

struct VsIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) colour: vec4<f32>,
};

struct VsOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) @interpolate(flat) colour: vec4<f32>,
};

@vertex
fn vs_main(v: VsIn) -> VsOut {
    var o: VsOut;
    o.clip = g.view_proj * vec4<f32>(v.position, 1.0);
    o.world = v.position;
    o.normal = v.normal;
    o.colour = v.colour;
    return o;
}

// x^40 by squaring (x^32 x^8): a handful of multiplies instead of pow's log2 and exp2.
fn pow40(x: f32) -> f32 {
    let x2 = x * x;
    let x4 = x2 * x2;
    let x8 = x4 * x4;
    let x16 = x8 * x8;
    let x32 = x16 * x16;
    return x32 * x8;
}

// The light reflected towards the eye (unit vector `v`) from a surface of unit normal
// `n` and colour `base` (linear light).
fn light(n: vec3<f32>, v: vec3<f32>, base: vec3<f32>) -> vec3<f32> {
    let l = g.to_light.xyz;
    let diffuse = max(dot(n, l), 0.0);
    let hemi = 0.5 + 0.5 * n.z;
    let ambient = mix(0.16, 0.32, hemi);
    let h = normalize(l + v);
    let spec = pow40(max(dot(n, h), 0.0)) * 0.18;
    return base * (ambient + 0.78 * diffuse) + vec3<f32>(spec);
}

fn shade(i: VsOut) -> vec3<f32> {
    var n = normalize(i.normal);
    let v = normalize(g.eye.xyz - i.world);
    // Back faces are culled, so every fragment is on a face turned to the camera; near a
    // silhouette its interpolated normal may still tip a little away from the viewer.
    // Flipping such a normal (the old two-sided rule) lit the rim as the far side: a dark
    // or light seam along every tube. Bend it into the plane facing the viewer instead,
    // which joins the neighbouring fragments' shading continuously.
    let nv = dot(n, v);
    if (nv < 0.0) {
        n = normalize(n - v * nv + v * 1e-3);
    }
    return light(n, v, i.colour.rgb);
}

struct FloorOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) @interpolate(flat) normal: vec3<f32>,
    @location(2) @interpolate(flat) colour: vec4<f32>,
};

@vertex
fn vs_floor(v: VsIn) -> FloorOut {
    var o: FloorOut;
    o.clip = g.view_proj * vec4<f32>(v.position, 1.0);
    o.world = v.position;
    o.normal = v.normal;
    o.colour = v.colour;
    return o;
}

// The floor slab: flat faces (each triangle's normal is its face's, of unit length, and
// turned to the eye, as back faces are culled) and a 5 cm checker, its odd squares at
// 0.78 of the colour.
fn shade_floor(i: FloorOut) -> vec3<f32> {
    let c = floor(i.world.x / 0.05) + floor(i.world.y / 0.05);
    let odd = c - 2.0 * floor(c / 2.0);
    let v = normalize(g.eye.xyz - i.world);
    return light(i.normal, v, i.colour.rgb * mix(1.0, 0.78, odd));
}

@fragment
fn fs_floor(i: FloorOut) -> @location(0) vec4<f32> {
    return vec4<f32>(shade_floor(i), 1.0);
}

// Into an sRGB target (the hardware encodes): linear light out.
@fragment
fn fs_main(i: VsOut) -> @location(0) vec4<f32> {
    return vec4<f32>(shade(i), 1.0);
}

// sRGB encoding of a linear channel value (IEC 61966-2-1).
fn encode(c: vec3<f32>) -> vec3<f32> {
    let x = clamp(c, vec3<f32>(0.0), vec3<f32>(1.0));
    let hi = 1.055 * pow(x, vec3<f32>(1.0 / 2.4)) - vec3<f32>(0.055);
    return select(hi, 12.92 * x, x <= vec3<f32>(0.0031308));
}

// Into a plain UNORM target that FXAA reads next (fxaa.wgsl): the encoded values, as
// FXAA works on perceptual values.
@fragment
fn fs_encoded(i: VsOut) -> @location(0) vec4<f32> {
    return vec4<f32>(encode(shade(i)), 1.0);
}

@fragment
fn fs_floor_encoded(i: FloorOut) -> @location(0) vec4<f32> {
    return vec4<f32>(encode(shade_floor(i)), 1.0);
}
