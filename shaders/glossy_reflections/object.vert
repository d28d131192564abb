// The glossy object: positions and normals to view space.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_model_view;
uniform mat4 u_projection;
out vec3 v_position;
out vec3 v_normal;
void main() {
    vec4 p = u_model_view * vec4(a_position, 1.0);
    v_position = p.xyz;
    // The model matrices are rotations: mat3(model view) is the normal matrix.
    v_normal = mat3(u_model_view) * a_normal;
    gl_Position = u_projection * p;
}
