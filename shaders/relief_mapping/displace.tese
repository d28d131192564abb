// Lab relief_mapping, displacement: each generated vertex on the flat patch,
// moved along the normal by the student's `displace` (task 5).
layout(quads, equal_spacing, ccw) in;
#include "relief_mapping/height.glsl"
#include "tasks.glsl"
in vec3 e_position[];
uniform mat4 u_view_projection;
uniform float u_scale;
out vec3 v_position;
out vec3 v_normal;
out vec2 v_uv;
out vec4 v_tangent;

void main() {
    vec2 c = gl_TessCoord.xy;
    // Corners in order (x0, y0), (x1, y0), (x1, y1), (x0, y1).
    vec3 p = mix(mix(e_position[0], e_position[1], c.x), mix(e_position[3], e_position[2], c.x), c.y);
    // The polygon's texture coordinates are its x and y (see scene.rs).
    v_uv = p.xy;
    v_normal = vec3(0.0, 0.0, 1.0);
    v_tangent = vec4(1.0, 0.0, 0.0, 1.0);
    v_position = displace(p, v_normal, v_uv, u_scale);
    gl_Position = u_view_projection * vec4(v_position, 1.0);
}
