// Lab relief_mapping, displacement: every patch cut u_level times each way.
layout(vertices = 4) out;
in vec3 c_position[];
out vec3 e_position[];
uniform float u_level;
void main() {
    e_position[gl_InvocationID] = c_position[gl_InvocationID];
    if (gl_InvocationID == 0) {
        gl_TessLevelOuter[0] = u_level;
        gl_TessLevelOuter[1] = u_level;
        gl_TessLevelOuter[2] = u_level;
        gl_TessLevelOuter[3] = u_level;
        gl_TessLevelInner[0] = u_level;
        gl_TessLevelInner[1] = u_level;
    }
}
