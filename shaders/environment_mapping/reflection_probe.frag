// Grading probe of task 1b: world_reflection on every texel of a table.
#include "tasks.glsl"
uniform sampler2D u_p;
uniform sampler2D u_n;
uniform mat3 u_view_to_world;
out vec4 out_value;
void main() {
    ivec2 at = ivec2(gl_FragCoord.xy);
    vec3 p = texelFetch(u_p, at, 0).xyz;
    vec3 n = texelFetch(u_n, at, 0).xyz;
    out_value = vec4(world_reflection(p, n, u_view_to_world), 1.0);
}
