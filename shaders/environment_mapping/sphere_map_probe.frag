// Grading probe of task 2b: sphere_map_st on every texel of a table.
#include "tasks.glsl"
uniform sampler2D u_r;
out vec4 out_value;
void main() {
    vec3 r = texelFetch(u_r, ivec2(gl_FragCoord.xy), 0).xyz;
    out_value = vec4(sphere_map_st(r), 0.0, 1.0);
}
