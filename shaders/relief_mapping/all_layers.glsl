// Lab relief_mapping, for the benchmark only: the linear search of task 3b without
// its early exit (every layer is sampled, the first one under the surface kept),
// to measure what the exit saves. Same result as the task's search, by construction.
vec3 linear_search_all_layers(vec2 uv, vec3 v, float scale, float layers) {
    float step = 1.0 / layers;
    vec2 delta = v.xy / v.z * (scale * step);
    vec3 found = vec3(uv - float(int(layers)) * delta, float(int(layers)) * step);
    bool done = false;
    for (int i = 0; i < int(layers); ++i) {
        vec2 p = uv - float(i) * delta;
        bool under = float(i) * step >= depth_at(p);
        found = under && !done ? vec3(p, float(i) * step) : found;
        done = done || under;
    }
    return found;
}

vec2 parallax_occlusion_all_layers(vec2 uv, vec3 v, float scale, float layers) {
    vec3 below = linear_search_all_layers(uv, v, scale, layers);
    return occlusion_interpolate(below, v, scale, layers);
}
