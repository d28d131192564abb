// Lab environment_mapping: the GLSL tasks. Replace each body, and delete its
// `#pragma labs_todo` line when you are done: the grader reports a task still
// marked as not implemented.

// Task 1b. The reflected vector of a fragment, in world space. `p` is the point
// and `n` its interpolated normal (not unit), both in view space; the eye is at
// view space's origin. `view_to_world` takes view-space directions to world
// space, where the cube map is stored. Return a unit vector.
// See the slide "Spherical mapping" and docs/labs/environment_mapping.md.
vec3 world_reflection(vec3 p, vec3 n, mat3 view_to_world) {
#pragma labs_todo(world_reflection)
    return vec3(0.0, 1.0, 0.0);
}

// Task 2b. The sphere map's (s, t) of a unit view-space direction r
// (GL_SPHERE_MAP). Never NaN, also where r = (0, 0, -1).
vec2 sphere_map_st(vec3 r) {
#pragma labs_todo(sphere_map_st)
    return vec2(0.5);
}
