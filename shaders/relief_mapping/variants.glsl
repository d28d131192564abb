// Lab relief_mapping: the searching variants, each the linear search (task 3b)
// followed by one refinement: none (steep parallax), the interpolation between the
// last two layers (task 3c, parallax occlusion) or the binary search (task 4, relief).
vec2 steep_parallax(vec2 uv, vec3 v, float scale, float layers) {
    return linear_search(uv, v, scale, layers).xy;
}

vec2 parallax_occlusion(vec2 uv, vec3 v, float scale, float layers) {
    return occlusion_interpolate(linear_search(uv, v, scale, layers), v, scale, layers);
}

vec2 relief(vec2 uv, vec3 v, float scale, float layers, int refinements) {
    return binary_refine(linear_search(uv, v, scale, layers), v, scale, layers, refinements);
}
