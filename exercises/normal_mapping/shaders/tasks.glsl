// Lab normal_mapping: the GLSL tasks. Replace each body, and delete its
// `#pragma labs_todo` line when you are done: the grader reports a task
// still marked as not implemented.

// Task 5b. Decode a texel of the normal map (each channel in [0,1]) into a unit
// normal in [-1,1]^3. See the slide "Stockage" and docs/labs/normal_mapping.md.
vec3 decode_normal(vec3 rgb) {
#pragma labs_todo(decode_normal)
    return vec3(0.0, 0.0, 1.0);
}

// Task 6. The view-space shading normal from the interpolated normal `n` and
// tangent `t` (xyz = T', w = m, both in object space), the texel of the normal
// map, and the object-to-view normal matrix. Steps 3 to 7 of the slide
// "Utilisation du repère tangent".
vec3 shading_normal(vec3 n, vec4 t, vec3 texel, mat3 normal_matrix) {
#pragma labs_todo(shading_normal)
    return normalize(normal_matrix * normalize(n));
}
