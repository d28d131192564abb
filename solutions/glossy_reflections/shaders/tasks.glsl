// Lab glossy_reflections: the GLSL tasks (reference solution). The scaffold's
// glossy_reflections/lobe.glsl is included before this file: lobe_frame,
// ggx_alpha, phong_exponent, PHONG and GGX, and radiance(l, lod).

// Task 1d. The k-th of n Hammersley points: (k/n, the radical inverse of k).
vec2 hammersley(uint i, uint n) {
    return vec2(float(i) / float(n), float(bitfieldReverse(i)) * 2.3283064365386963e-10);
}

// Task 1e. A direction of the lobe in world space, and its density: Phong's
// about the reflected direction, GGX's half vector about the normal.
vec4 lobe_sample(vec2 u, int lobe, float roughness, vec3 n, vec3 v) {
    float phi = 6.28318531 * u.y;
    if (lobe == PHONG) {
        vec3 r = 2.0 * dot(n, v) * n - v;
        float s = phong_exponent(roughness);
        float c = pow(1.0 - u.x, 1.0 / (s + 1.0));
        float sn = sqrt(max(1.0 - c * c, 0.0));
        float pdf = (s + 1.0) / 6.28318531 * pow(c, s);
        return vec4(lobe_frame(r) * vec3(sn * cos(phi), sn * sin(phi), c), pdf);
    }
    float a2 = ggx_alpha(roughness) * ggx_alpha(roughness);
    float c = sqrt(max((1.0 - u.x) / (1.0 + (a2 - 1.0) * u.x), 0.0));
    float sn = sqrt(max(1.0 - c * c, 0.0));
    vec3 h = lobe_frame(n) * vec3(sn * cos(phi), sn * sin(phi), c);
    float vh = dot(v, h);
    float t = c * c * (a2 - 1.0) + 1.0;
    float d = a2 / (3.14159265 * t * t);
    return vec4(2.0 * vh * h - v, d * c / (4.0 * abs(vh)));
}

// Task 4. Filtered importance sampling (Colbert & Krivanek 2007): the source
// level whose texel solid angle matches the sample's, with the bias of -1
// that the benchmark measures (GL's filtered reads are wider than a texel).
float fis_lod(float pdf, int count, float size) {
    float omega_s = 1.0 / (float(count) * pdf);
    float omega_p = 4.0 * 3.14159265 / (6.0 * size * size);
    return max(0.5 * log2(omega_s / omega_p) - 1.0, 0.0);
}

// Task 2. The lobe's samples, each weighted by n·l; none below the surface.
// Roughness 0 is the mirror: one lookup, no lobe.
vec3 sample_lobe(vec3 n, vec3 v, float roughness, int lobe, int count, float filter_size) {
    if (roughness == 0.0) {
        return radiance(2.0 * dot(n, v) * n - v, 0.0);
    }
    vec3 sum = vec3(0.0);
    float total = 0.0;
    for (int k = 0; k < count; ++k) {
        vec4 s = lobe_sample(hammersley(uint(k), uint(count)), lobe, roughness, n, v);
        float c = dot(n, s.xyz);
        if (c <= 0.0) {
            continue;
        }
        float lod = filter_size > 0.0 ? fis_lod(s.w, count, filter_size) : 0.0;
        sum += radiance(s.xyz, lod) * c;
        total += c;
    }
    return total > 0.0 ? sum / total : vec3(0.0);
}

// Task 3c. The roughness's level, between two levels trilinearly.
vec3 glossy_lookup(samplerCube prefiltered, vec3 r, float roughness, int levels) {
    return textureLod(prefiltered, r, roughness * float(levels - 1)).rgb;
}

// Task 5. Into the object (air to ior): the refracted direction and its
// lobe's roughness, narrower than the reflected lobe's by sqrt(|1 - 1/ior| / 2);
// past the critical angle, the reflected direction at the same roughness.
vec4 glossy_refraction(vec3 v, vec3 n, float ior, float roughness) {
    vec3 t = refract(-v, n, 1.0 / ior);
    if (t == vec3(0.0)) {
        return vec4(reflect(-v, n), roughness);
    }
    return vec4(t, roughness * sqrt(abs(1.0 - 1.0 / ior) / 2.0));
}
