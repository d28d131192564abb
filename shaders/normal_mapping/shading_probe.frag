// Grading probe of task 6: shading_normal on a 64x64 table of inputs (one per texel).
#include "tasks.glsl"
uniform sampler2D u_n;
uniform sampler2D u_t;
uniform sampler2D u_texel;
uniform mat3 u_normal_matrix;
out vec4 out_value;
void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    vec3 n = texelFetch(u_n, p, 0).xyz;
    vec4 t = texelFetch(u_t, p, 0);
    vec3 texel = texelFetch(u_texel, p, 0).rgb;
    out_value = vec4(shading_normal(n, t, texel, u_normal_matrix), 1.0);
}
