// Grading probes of the GLSL tasks: one task on every texel of a table, the
// inputs in u_a, u_b and u_c; the back faces' buffer where the task reads it.
#include "refraction/back.glsl"
#include "tasks.glsl"
uniform sampler2D u_a;
uniform sampler2D u_b;
uniform sampler2D u_c;
uniform int u_task;
out vec4 out_value;
void main() {
    ivec2 at = ivec2(gl_FragCoord.xy);
    vec4 a = texelFetch(u_a, at, 0);
    vec4 b = texelFetch(u_b, at, 0);
    vec4 c = texelFetch(u_c, at, 0);
    if (u_task == 0) {
        out_value = vec4(bec_refract(a.xyz, b.xyz, c.x), 1.0);
    } else if (u_task == 1) {
        // GLSL's own, with the incident vector towards the surface.
        out_value = vec4(refract(-a.xyz, b.xyz, c.x), 1.0);
    } else if (u_task == 2) {
        out_value = vec4(transmitted(a.xyz, b.xyz, c.x), 1.0);
    } else if (u_task == 3) {
        out_value = vec4(fresnel_mix(a.xyz, b.xyz, c.x, c.y, c.z), 1.0);
    } else if (u_task == 4) {
        out_value = vec4(one_interface(a.xyz, b.xyz, c.x), 1.0);
    } else if (u_task == 5) {
        out_value = vec4(march(a.xyz, b.xyz, c.x, int(c.y), int(c.z)), 0.0, 1.0);
    } else {
        out_value = exit_direction(a.xyz, b.xyz, c.x);
    }
}
