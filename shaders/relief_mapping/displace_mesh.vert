// Lab relief_mapping, displacement of a curved mesh: its vertices, passed on to
// the tessellation stages, one patch a triangle.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in vec4 a_tangent;
out vec3 c_position;
out vec3 c_normal;
out vec2 c_uv;
out vec4 c_tangent;
void main() {
    c_position = a_position;
    c_normal = a_normal;
    c_uv = a_uv;
    c_tangent = a_tangent;
}
