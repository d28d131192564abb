// The table probe of task 3c: one clip distance a texel.
#include "tasks.glsl"
uniform sampler2D u_points;
uniform sampler2D u_planes;
out vec4 out_color;
void main() {
    ivec2 t = ivec2(gl_FragCoord.xy);
    float d = mirror_clip_distance(texelFetch(u_points, t, 0).xyz, texelFetch(u_planes, t, 0));
    out_color = vec4(d, 0.0, 0.0, 1.0);
}
