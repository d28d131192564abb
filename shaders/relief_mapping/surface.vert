// Lab relief_mapping: the flat polygon every variant but displacement draws.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in vec4 a_tangent; // xyz = T, w = handedness

uniform mat4 u_view_projection; // the model is the identity: world = object space

out vec3 v_position;
out vec3 v_normal;
out vec2 v_uv;
out vec4 v_tangent;

void main() {
    v_position = a_position;
    v_normal = a_normal;
    v_uv = a_uv;
    v_tangent = a_tangent;
    gl_Position = u_view_projection * vec4(a_position, 1.0);
}
