// The back faces' buffer, as the GLSL tasks read it: the scaffold's.
uniform sampler2D u_back;
uniform mat4 u_projection;
// The back pass's rectangle on screen (x0, y0, x1, y1) in [0, 1]: outside it
// the buffer holds nothing of this frame.
uniform vec4 u_rect;

// Where view-space point q projects, in [0, 1]² on screen.
vec2 screen_of(vec3 q) {
    vec4 c = u_projection * vec4(q, 1.0);
    return c.xy / c.w * 0.5 + 0.5;
}

// The back face at q's pixel: its normal (not unit) and distance -z; all zero
// where there is none (no back face there, q off the screen or behind the eye).
vec4 back_at(vec3 q) {
    vec2 uv = screen_of(q);
    if (q.z >= 0.0 || uv.x < u_rect.x || uv.y < u_rect.y || uv.x > u_rect.z || uv.y > u_rect.w) {
        return vec4(0.0);
    }
    ivec2 size = textureSize(u_back, 0);
    ivec2 at = clamp(ivec2(uv * vec2(size)), ivec2(0), size - 1);
    return texelFetch(u_back, at, 0);
}

// Whether q has left the object: behind the back face at its pixel, or where
// there is no back face.
bool outside(vec3 q) {
    vec4 b = back_at(q);
    return b.a == 0.0 || -q.z >= b.a;
}

// The back face's outward normal at q's pixel, as stored (not unit).
vec3 back_normal(vec3 q) {
    return back_at(q).xyz;
}
