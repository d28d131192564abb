// The environment along a world-space direction, by the parameterisation the
// scene's #define names, and the pixel written out. The 2D maps' lookups are the
// scaffold's; the sphere map's (s, t) is task 2b, from tasks.glsl.
uniform mat3 u_world_to_view;
uniform float u_exposure;

#if defined(CUBE_MAP)
uniform samplerCube u_cube;
vec3 environment(vec3 r) {
    return texture(u_cube, r).rgb;
}
#else
uniform sampler2D u_map;
#if defined(SPHERE_MAP)
// GL_SPHERE_MAP works in the current view's space: the map is right only for
// the view it was made for.
vec3 environment(vec3 r) {
    return texture(u_map, sphere_map_st(normalize(u_world_to_view * r))).rgb;
}
#elif defined(DUAL_PARABOLOID)
// Both maps in one texture: the front (rz >= 0) on the left half, the back on the right.
vec3 environment(vec3 r) {
    r = normalize(r);
    float back = r.z < 0.0 ? 1.0 : 0.0;
    vec2 st = (r.xy / (1.0 + abs(r.z)) + 1.0) * 0.5;
    return texture(u_map, vec2((st.x + back) * 0.5, st.y)).rgb;
}
#elif defined(LAT_LONG)
vec3 environment(vec3 r) {
    r = normalize(r);
    vec2 st = vec2(0.5 + atan(r.x, -r.z) / 6.28318531, acos(clamp(r.y, -1.0, 1.0)) / 3.14159265);
    // Across the seam s jumps by 1: the derivatives are taken modulo 1, so
    // that the seam does not pick the smallest mip level.
    vec2 dx = dFdx(st);
    vec2 dy = dFdy(st);
    dx.x -= floor(dx.x + 0.5);
    dy.x -= floor(dy.x + 0.5);
    return textureGrad(u_map, st, dx, dy).rgb;
}
#endif
#endif

// Linear radiance times the exposure; sRGB-encoded only for the window, whose
// framebuffer is 8-bit and not sRGB (pictures are encoded on the CPU).
vec4 shade_output(vec3 c, float coverage) {
    c *= u_exposure;
#ifdef DISPLAY_OUTPUT
    c = clamp(c, 0.0, 1.0);
    c = mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(0.0031308, c));
    return vec4(c, 1.0);
#else
    return vec4(c, coverage);
#endif
}
