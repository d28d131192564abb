// The benchmark's study of filtered importance sampling (labs bench
// glossy_reflections, fis_study.rs): task 2's estimator with the GGX lobe of
// the solution's tasks, its source level chosen with a bias and a texel solid
// angle of the study's choice, so that each of FIS's approximations is
// measured on its own. Never a student's shader.
#include "glossy_reflections/lobe.glsl"
#include "tasks.glsl"
#include "glossy_reflections/faces.glsl"
uniform samplerCube u_source;
uniform int u_face;
uniform float u_size;
uniform float u_roughness;
uniform int u_count;
uniform float u_filter_size;
// Added to ½ log₂(Ω_s / Ω_p): the paper's 1, or another.
uniform float u_bias;
// 1: Ω_p is the solid angle of the source texel the sample falls in; 0: the
// mean of a face's texels, 4π / (6 size²).
uniform int u_per_texel;
out vec4 out_color;

vec3 radiance(vec3 l, float lod) {
    return textureLod(u_source, l, lod).rgb;
}

// The solid angle of a level-0 texel at l: (2/size)² / (1 + u² + v²)^(3/2),
// (u, v) l's coordinates on its face of the cube [-1, 1]³.
float texel_solid_angle(vec3 l) {
    vec3 a = abs(l);
    float m = max(a.x, max(a.y, a.z));
    float r2 = dot(a, a) / (m * m) - 1.0;
    float side = 2.0 / u_filter_size;
    return side * side * pow(1.0 + r2, -1.5);
}

void main() {
    vec3 r = normalize(cube_direction(u_face, gl_FragCoord.xy / u_size));
    if (u_roughness == 0.0) {
        out_color = vec4(radiance(r, 0.0), 1.0);
        return;
    }
    vec3 sum = vec3(0.0);
    float total = 0.0;
    for (int k = 0; k < u_count; ++k) {
        vec4 s = lobe_sample(hammersley(uint(k), uint(u_count)), GGX, u_roughness, r, r);
        float c = dot(r, s.xyz);
        if (c <= 0.0) {
            continue;
        }
        float omega_s = 1.0 / (float(u_count) * s.w);
        float omega_p = u_per_texel == 1 ? texel_solid_angle(s.xyz)
                                         : 4.0 * 3.14159265 / (6.0 * u_filter_size * u_filter_size);
        float lod = max(0.5 * log2(omega_s / omega_p) + u_bias, 0.0);
        sum += radiance(s.xyz, lod) * c;
        total += c;
    }
    out_color = vec4(total > 0.0 ? sum / total : vec3(0.0), 1.0);
}
