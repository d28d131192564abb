// Lab environment_mapping: the GLSL tasks (reference solution).

// Task 1b. The eye is view space's origin, so u = p: from the eye to the point.
// Both u and the interpolated normal renormalised, r = u - 2n(n·u), and r taken
// back to world space, where the environment is stored.
vec3 world_reflection(vec3 p, vec3 n, mat3 view_to_world) {
    vec3 r = reflect(normalize(p), normalize(n));
    return view_to_world * r;
}

// Task 2b. GL_SPHERE_MAP. At r = (0, 0, -1), m = 0: any point of the rim is
// that direction; this one is the rim's +s end.
vec2 sphere_map_st(vec3 r) {
    float m = 2.0 * sqrt(r.x * r.x + r.y * r.y + (r.z + 1.0) * (r.z + 1.0));
    if (m == 0.0) {
        return vec2(1.0, 0.5);
    }
    return r.xy / m + 0.5;
}
