// Lab relief_mapping: the GLSL tasks. Replace each body, and delete its
// `#pragma labs_todo` line when you are done: the grader reports a task still
// marked as not implemented. Read docs/labs/relief_mapping.md first.
//
// Given by the provided code (relief_mapping/height.glsl): height_at(uv), depth_at(uv)
// = 1 - height_at(uv), texel_size(). `v` is the unit view vector in tangent space,
// towards the eye (v.z = N.V > 0); `scale` is the depth of height 0 under the
// polygon, in texture units.

// Task 1. Bump mapping: the height's gradient by central differences one texel
// apart, in texture units, and the normal of the surface z = scale (h - 1).
vec3 bump_normal(vec2 uv, float scale) {
#pragma labs_todo(bump_normal)
    return vec3(0.0, 0.0, 1.0);
}

// Task 2a. Parallax mapping: the ray towards the eye, followed from uv down to the
// depth read at uv (see the handout: derive the shift from v).
vec2 parallax(vec2 uv, vec3 v, float scale) {
#pragma labs_todo(parallax)
    return uv;
}

// Task 2b. With offset limiting (Welsh 2004): a shift that never exceeds scale.
vec2 parallax_limited(vec2 uv, vec3 v, float scale) {
#pragma labs_todo(parallax_limited)
    return uv;
}

// Task 3a. Tatarchuk's layer count: max_layers at grazing angles, min_layers
// looking straight on, linear in N.V in between, rounded to the nearest integer.
float layer_count(float n_dot_v, float min_layers, float max_layers) {
#pragma labs_todo(layer_count)
    return max_layers;
}

// Task 3b. The linear search: layer i at depth i / layers, where the ray of task
// 2a reaches that depth; the first layer at or under the surface
// (i / layers >= depth_at), at most `layers` steps, with an early exit.
// Returns (uv, depth) of that layer.
vec3 linear_search(vec2 uv, vec3 v, float scale, float layers) {
#pragma labs_todo(linear_search)
    return vec3(uv, 0.0);
}

// Task 3c. Parallax occlusion mapping: intersect the ray between the layer found
// (`below`) and the one before it with the straight line between the depths read
// at both; return uv_below + w (uv_above - uv_below).
vec2 occlusion_interpolate(vec3 below, vec3 v, float scale, float layers) {
#pragma labs_todo(occlusion_interpolate)
    return below.xy;
}

// Task 4. Relief mapping: `refinements` halvings of the interval between the layer
// before `below` and `below`; return the lower end's uv.
vec2 binary_refine(vec3 below, vec3 v, float scale, float layers, int refinements) {
#pragma labs_todo(binary_refine)
    return below.xy;
}

// Task 5. Displacement mapping: p moved along the unit normal n onto the surface
// of the height field (this runs in the tessellation evaluation shader).
vec3 displace(vec3 p, vec3 n, vec2 uv, float scale) {
#pragma labs_todo(displace)
    return p;
}
