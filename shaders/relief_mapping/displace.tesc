// Lab relief_mapping, displacement: every patch cut u_level times each way, and
// none where it cannot be seen. A patch whose box (its square, from the polygon down
// to the depth u_scale) lies outside one plane of the view frustum gets level 0,
// which discards it: the polygon is larger than any view of it.
layout(vertices = 4) out;
in vec3 c_position[];
out vec3 e_position[];
uniform float u_level;
uniform float u_scale;
uniform mat4 u_view_projection;

bool outside_frustum() {
    // Per clip plane (x, y, z against ±w), whether all 8 corners are beyond it.
    bvec3 all_below = bvec3(true);
    bvec3 all_above = bvec3(true);
    for (int i = 0; i < 8; ++i) {
        vec3 p = c_position[i & 3] - vec3(0.0, 0.0, (i < 4) ? 0.0 : u_scale);
        vec4 c = u_view_projection * vec4(p, 1.0);
        all_below = bvec3(ivec3(all_below) & ivec3(lessThan(c.xyz, vec3(-c.w))));
        all_above = bvec3(ivec3(all_above) & ivec3(greaterThan(c.xyz, vec3(c.w))));
    }
    return any(all_below) || any(all_above);
}

void main() {
    e_position[gl_InvocationID] = c_position[gl_InvocationID];
    if (gl_InvocationID == 0) {
#ifdef NO_PATCH_CULLING
        float level = u_level; // the benchmark's baseline
#else
        float level = outside_frustum() ? 0.0 : u_level;
#endif
        gl_TessLevelOuter[0] = level;
        gl_TessLevelOuter[1] = level;
        gl_TessLevelOuter[2] = level;
        gl_TessLevelOuter[3] = level;
        gl_TessLevelInner[0] = level;
        gl_TessLevelInner[1] = level;
    }
}
