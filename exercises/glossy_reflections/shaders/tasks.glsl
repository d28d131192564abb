// Lab glossy_reflections: the GLSL tasks. Replace each body, and delete its
// `#pragma labs_todo` line when you are done: the grader reports a task still
// marked as not implemented. The provided glossy_reflections/lobe.glsl is
// included before this file: lobe_frame(z), ggx_alpha(roughness),
// phong_exponent(roughness), the codes PHONG and GGX, and radiance(l, lod), the
// environment along l at level lod. See docs/labs/glossy_reflections.md.

// Task 1d. The i-th of n Hammersley points: (i/n, the radical inverse of i in
// base 2). bitfieldReverse is GLSL 4.00's.
vec2 hammersley(uint i, uint n) {
#pragma labs_todo(hammersley)
    return vec2(0.0);
}

// Task 1e. Sample u of the lobe, in world space (xyz), and its density per
// solid angle (w), as tasks 1b and 1c: PHONG about r = 2 (n·v) n - v with
// phong_exponent(roughness) in lobe_frame(r); GGX's half vector about n with
// ggx_alpha(roughness) in lobe_frame(n), l = 2 (v·h) h - v.
vec4 lobe_sample(vec2 u, int lobe, float roughness, vec3 n, vec3 v) {
#pragma labs_todo(lobe_sample)
    return vec4(n, 1.0);
}

// Task 4. Filtered importance sampling: the source level of a sample of
// density pdf among count, for a source of size² texels a face.
float fis_lod(float pdf, int count, float size) {
#pragma labs_todo(fis_lod)
    return 0.0;
}

// Task 2. The lobe sampled: count Hammersley samples, each radiance(l, lod)
// weighted by n·l, those with n·l <= 0 left out; lod = fis_lod(...) where
// filter_size > 0, else 0. Roughness 0: the mirror direction, one lookup.
vec3 sample_lobe(vec3 n, vec3 v, float roughness, int lobe, int count, float filter_size) {
#pragma labs_todo(sample_lobe)
    return radiance(2.0 * dot(n, v) * n - v, 0.0);
}

// Task 3c. The prefiltered map at the roughness's level (levels levels,
// roughness 1 at the last), trilinear between two levels.
vec3 glossy_lookup(samplerCube prefiltered, vec3 r, float roughness, int levels) {
#pragma labs_todo(glossy_lookup)
    return textureLod(prefiltered, r, 0.0).rgb;
}

// Task 5. Into the object (air to ior; v towards the eye, n unit on v's side):
// the refracted direction (xyz) and its lobe's roughness (w), or past the
// critical angle the reflected direction at the same roughness.
vec4 glossy_refraction(vec3 v, vec3 n, float ior, float roughness) {
#pragma labs_todo(glossy_refraction)
    return vec4(-v, roughness);
}
