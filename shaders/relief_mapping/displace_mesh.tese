// Lab relief_mapping, displacement of a curved mesh: each generated vertex on the
// triangle, its attributes interpolated as the rasterizer interpolates the
// undisplaced mesh's, moved along the interpolated unit normal by the student's
// `displace` (task 5).
layout(triangles, equal_spacing, ccw) in;
#include "relief_mapping/height.glsl"
#include "tasks.glsl"
in vec3 e_position[];
in vec3 e_normal[];
in vec2 e_uv[];
in vec4 e_tangent[];
uniform mat4 u_view_projection;
uniform float u_scale;
out vec3 v_position;
out vec3 v_normal;
out vec2 v_uv;
out vec4 v_tangent;

void main() {
    vec3 w = gl_TessCoord;
    vec3 p = w.x * e_position[0] + w.y * e_position[1] + w.z * e_position[2];
    v_normal = normalize(w.x * e_normal[0] + w.y * e_normal[1] + w.z * e_normal[2]);
    v_uv = w.x * e_uv[0] + w.y * e_uv[1] + w.z * e_uv[2];
    v_tangent = vec4(w.x * e_tangent[0].xyz + w.y * e_tangent[1].xyz + w.z * e_tangent[2].xyz,
                     e_tangent[0].w);
    v_position = displace(p, v_normal, v_uv, u_scale);
    gl_Position = u_view_projection * vec4(v_position, 1.0);
}
