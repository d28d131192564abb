// Lab normal_mapping: the GLSL tasks (reference solution).

// Task 5b. Slide "Stockage" read backwards: [0,1] -> [-1,1], then renormalised,
// since 8-bit quantisation and filtering shorten the vector.
vec3 decode_normal(vec3 rgb) {
    return normalize(rgb * 2.0 - 1.0);
}

// Task 6. Slide "Utilisation du repère tangent", steps 3 to 7: the interpolated
// N and T' renormalised, B' = m (N x T'), the map read and remapped, then
// tangent -> object (the matrix (T' B' N)) -> view (the normal matrix).
vec3 shading_normal(vec3 n, vec4 t, vec3 texel, mat3 normal_matrix) {
    vec3 N = normalize(n);
    vec3 T = normalize(t.xyz);
    vec3 B = t.w * cross(N, T);
    vec3 n_object = mat3(T, B, N) * decode_normal(texel);
    return normalize(normal_matrix * n_object);
}
