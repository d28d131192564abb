// Grading probes of the GLSL tasks: one task on every texel of a table, the
// inputs in u_a, u_b and u_c; a closed-form radiance for the estimator, and a
// cube map of constant levels for the lookup.
#include "glossy_reflections/lobe.glsl"
#include "tasks.glsl"
uniform sampler2D u_a;
uniform sampler2D u_b;
uniform sampler2D u_c;
uniform samplerCube u_levels;
uniform int u_task;
out vec4 out_value;

// Smooth, with one narrow bump that only the right lobe weights right; grows with lod.
vec3 radiance(vec3 l, float lod) {
    vec3 base = vec3(1.0 + 0.5 * l.x + 0.5 * l.z * l.z, 0.6 + 0.4 * l.y + 0.3 * l.x * l.y, 1.0 + 0.8 * l.z * l.z * l.z);
    float bump = 4.0 * exp(12.0 * (dot(l, normalize(vec3(0.3, 0.8, 0.5))) - 1.0));
    return (base + vec3(bump)) * (1.0 + 0.25 * lod);
}

void main() {
    ivec2 at = ivec2(gl_FragCoord.xy);
    vec4 a = texelFetch(u_a, at, 0);
    vec4 b = texelFetch(u_b, at, 0);
    vec4 c = texelFetch(u_c, at, 0);
    if (u_task == 0) {
        out_value = vec4(hammersley(uint(a.x), uint(a.y)), 0.0, 1.0);
    } else if (u_task == 1) {
        out_value = lobe_sample(a.xy, int(a.z), a.w, b.xyz, c.xyz);
    } else if (u_task == 2) {
        out_value = vec4(sample_lobe(a.xyz, b.xyz, c.x, int(c.y), int(c.z), c.w), 1.0);
    } else if (u_task == 3) {
        out_value = vec4(glossy_lookup(u_levels, a.xyz, b.x, int(b.y)), 1.0);
    } else if (u_task == 4) {
        out_value = vec4(fis_lod(a.x, int(a.y), a.z), 0.0, 0.0, 1.0);
    } else {
        out_value = glossy_refraction(a.xyz, b.xyz, c.x, c.y);
    }
}
