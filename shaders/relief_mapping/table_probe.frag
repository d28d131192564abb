// Grading probe of the GLSL tasks: one task (u_task) on every texel of the input
// tables. u_a: (u, v, scale, layers); u_b: (v.xyz, refinements or N.V), or the
// normal for displace; u_c: the point displace moves.
#include "relief_mapping/height.glsl"
#include "tasks.glsl"
#include "relief_mapping/variants.glsl"
uniform sampler2D u_a;
uniform sampler2D u_b;
uniform sampler2D u_c;
uniform int u_task;
out vec4 out_value;
void main() {
    ivec2 at = ivec2(gl_FragCoord.xy);
    vec4 a = texelFetch(u_a, at, 0);
    vec4 b = texelFetch(u_b, at, 0);
    vec2 uv = a.xy;
    float scale = a.z;
    float layers = a.w;
    vec3 v = b.xyz;
    vec3 r = vec3(0.0);
    if (u_task == 0) r = bump_normal(uv, scale);
    else if (u_task == 1) r = vec3(parallax(uv, v, scale), 0.0);
    else if (u_task == 2) r = vec3(parallax_limited(uv, v, scale), 0.0);
    else if (u_task == 3) r = vec3(layer_count(b.w, uv.x, uv.y), 0.0, 0.0);
    else if (u_task == 4) r = linear_search(uv, v, scale, layers);
    else if (u_task == 5) r = vec3(parallax_occlusion(uv, v, scale, layers), 0.0);
    else if (u_task == 6) r = vec3(relief(uv, v, scale, layers, int(b.w)), 0.0);
    else if (u_task == 7) r = displace(texelFetch(u_c, at, 0).xyz, v, uv, scale);
    out_value = vec4(r, 1.0);
}
