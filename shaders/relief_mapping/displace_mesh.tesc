// Lab relief_mapping, displacement of a curved mesh: every triangle cut u_level
// times along each edge, and none where it cannot be seen: a triangle whose shell
// (its corners, and the same moved u_scale inwards along their normals) lies
// outside one plane of the view frustum gets level 0, which discards it.
layout(vertices = 3) out;
in vec3 c_position[];
in vec3 c_normal[];
in vec2 c_uv[];
in vec4 c_tangent[];
out vec3 e_position[];
out vec3 e_normal[];
out vec2 e_uv[];
out vec4 e_tangent[];
uniform float u_level;
uniform float u_scale;
uniform mat4 u_view_projection;

bool outside_frustum() {
    bvec3 all_below = bvec3(true);
    bvec3 all_above = bvec3(true);
    for (int i = 0; i < 6; ++i) {
        vec3 p = c_position[i % 3] - ((i < 3) ? 0.0 : u_scale) * normalize(c_normal[i % 3]);
        vec4 c = u_view_projection * vec4(p, 1.0);
        all_below = bvec3(ivec3(all_below) & ivec3(lessThan(c.xyz, vec3(-c.w))));
        all_above = bvec3(ivec3(all_above) & ivec3(greaterThan(c.xyz, vec3(c.w))));
    }
    return any(all_below) || any(all_above);
}

void main() {
    e_position[gl_InvocationID] = c_position[gl_InvocationID];
    e_normal[gl_InvocationID] = c_normal[gl_InvocationID];
    e_uv[gl_InvocationID] = c_uv[gl_InvocationID];
    e_tangent[gl_InvocationID] = c_tangent[gl_InvocationID];
    if (gl_InvocationID == 0) {
#ifdef NO_PATCH_CULLING
        float level = u_level; // the benchmark's baseline
#else
        float level = outside_frustum() ? 0.0 : u_level;
#endif
        gl_TessLevelOuter[0] = level;
        gl_TessLevelOuter[1] = level;
        gl_TessLevelOuter[2] = level;
        gl_TessLevelInner[0] = level;
    }
}
