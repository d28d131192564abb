// Lab normal_mapping, vertex stage. Slide "Utilisation du repère tangent", step 1:
// N, T' and m go to the rasteriser, in object space.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
#ifdef HAS_TANGENT
layout(location = 3) in vec4 a_tangent; // xyz = T', w = m
out vec4 v_tangent;
#endif

uniform mat4 u_model;
uniform mat4 u_view;
uniform mat4 u_projection;
uniform vec2 u_uv_scale;

out vec3 v_normal;
out vec2 v_uv;
out vec3 v_position_view;

void main() {
    vec4 p = u_view * u_model * vec4(a_position, 1.0);
    v_position_view = p.xyz;
    v_normal = a_normal;
    v_uv = a_uv * u_uv_scale;
#ifdef HAS_TANGENT
    v_tangent = a_tangent;
#endif
    gl_Position = u_projection * p;
}
