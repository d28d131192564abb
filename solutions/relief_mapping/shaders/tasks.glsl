// Lab relief_mapping: the GLSL tasks (reference solution). Given by the scaffold
// (relief_mapping/height.glsl): height_at(uv), depth_at(uv) = 1 - height_at(uv),
// texel_size(). `v` is the unit view vector in tangent space, towards the eye
// (v.z = N.V > 0); `scale` the depth of height 0 under the polygon, in texture units.

// Task 1. Bump mapping: the height's gradient by central differences one texel
// apart, in texture units, and the normal of the surface z = scale (h - 1).
vec3 bump_normal(vec2 uv, float scale) {
    vec2 d = texel_size();
    float hu = (height_at(uv + vec2(d.x, 0.0)) - height_at(uv - vec2(d.x, 0.0))) / (2.0 * d.x);
    float hv = (height_at(uv + vec2(0.0, d.y)) - height_at(uv - vec2(0.0, d.y))) / (2.0 * d.y);
    return normalize(vec3(-scale * hu, -scale * hv, 1.0));
}

// Task 2a. Parallax mapping: the ray through uv, followed down to the depth read at uv.
vec2 parallax(vec2 uv, vec3 v, float scale) {
    return uv - v.xy / v.z * (scale * depth_at(uv));
}

// Task 2b. With offset limiting (Welsh 2004): no division by v.z.
vec2 parallax_limited(vec2 uv, vec3 v, float scale) {
    return uv - v.xy * (scale * depth_at(uv));
}

// Task 3a. Tatarchuk's layer count lerp(max, min, N.V), rounded to the nearest integer.
float layer_count(float n_dot_v, float min_layers, float max_layers) {
    return floor(mix(max_layers, min_layers, clamp(n_dot_v, 0.0, 1.0)) + 0.5);
}

// Task 3b. The linear search: layer i at depth i / layers and uv - i * delta, with
// delta = v.xy / v.z * scale / layers; the first layer at or under the surface
// (i / layers >= depth_at), at most `layers` steps. Returns (uv, depth) of that layer.
vec3 linear_search(vec2 uv, vec3 v, float scale, float layers) {
    float step = 1.0 / layers;
    vec2 delta = v.xy / v.z * (scale * step);
    int n = int(layers);
    int i = 0;
    for (; i < n; ++i) {
        if (float(i) * step >= depth_at(uv - float(i) * delta)) {
            break; // early exit: the layers under the surface are never read
        }
    }
    return vec3(uv - float(i) * delta, float(i) * step);
}

// Task 3c. Parallax occlusion mapping: the ray between the layer found (`below`)
// and the one before it, against the straight line between the depths read at
// both; uv_below + w (uv_above - uv_below), exact when both are the same point.
vec2 occlusion_interpolate(vec3 below, vec3 v, float scale, float layers) {
    float step = 1.0 / layers;
    vec2 delta = v.xy / v.z * (scale * step);
    vec2 above = below.xy + delta;
    float after = depth_at(below.xy) - below.z;          // <= 0: under the surface
    float before = depth_at(above) - (below.z - step);   // > 0: above it
    float w = after / (after - before);
    return below.xy + w * (above - below.xy);
}

// Task 4. Relief mapping: `refinements` halvings of the interval between the layer
// before `below` and `below`; returns the lowest end's uv (a point at or under the surface).
vec2 binary_refine(vec3 below, vec3 v, float scale, float layers, int refinements) {
    float step = 1.0 / layers;
    vec2 delta = v.xy / v.z * (scale * step);
    vec3 a = vec3(below.xy + delta, below.z - step);
    vec3 b = below;
    for (int i = 0; i < refinements; ++i) {
        vec3 m = 0.5 * (a + b);
        if (m.z >= depth_at(m.xy)) {
            b = m;
        } else {
            a = m;
        }
    }
    return b.xy;
}

// Task 5. Displacement mapping: p moved along the unit normal n to the surface
// z = scale (h - 1), in the tessellation evaluation shader.
vec3 displace(vec3 p, vec3 n, vec2 uv, float scale) {
    return p + n * (scale * (height_at(uv) - 1.0));
}
