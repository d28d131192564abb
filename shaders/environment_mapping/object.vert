// The mirror object: positions and normals to view space; per vertex, the
// reflected vector too (task 1b), which the rasteriser interpolates.
#include "tasks.glsl"
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_model_view;
uniform mat4 u_projection;
uniform mat3 u_view_to_world;
out vec3 v_position;
out vec3 v_normal;
out vec3 v_reflected;
void main() {
    vec4 p = u_model_view * vec4(a_position, 1.0);
    v_position = p.xyz;
    // The model matrices are rotations: mat3(model view) is the normal matrix.
    v_normal = mat3(u_model_view) * a_normal;
#ifdef PER_VERTEX
    v_reflected = world_reflection(v_position, v_normal, u_view_to_world);
#else
    v_reflected = vec3(0.0);
#endif
    gl_Position = u_projection * p;
}
