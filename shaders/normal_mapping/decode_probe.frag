// Grading probe of task 5b: decode_normal on every texel of a code table.
#include "tasks.glsl"
uniform sampler2D u_codes;
out vec4 out_value;
void main() {
    out_value = vec4(decode_normal(texelFetch(u_codes, ivec2(gl_FragCoord.xy), 0).rgb), 1.0);
}
