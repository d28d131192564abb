// A cube map's faces as directions: what the prefilter's passes draw.

// The direction through (s, t) of a face: GL's table read backwards.
vec3 cube_direction(int face, vec2 st) {
    vec2 c = 2.0 * st - 1.0;
    if (face == 0) return vec3(1.0, -c.y, -c.x);
    if (face == 1) return vec3(-1.0, -c.y, c.x);
    if (face == 2) return vec3(c.x, 1.0, c.y);
    if (face == 3) return vec3(c.x, -1.0, -c.y);
    if (face == 4) return vec3(c.x, -c.y, 1.0);
    return vec3(-c.x, -c.y, -1.0);
}
