// The glossy object, by the method the scene's #define names: the prefiltered
// map looked up at the roughness (task 3c), the lobe sampled per pixel (task
// 2), or the refracted direction looked up at its roughness (task 5; while
// task 5 is not done, common/placeholder.glsl's object).
#include "glossy_reflections/lobe.glsl"
#include "tasks.glsl"
#include "environment_mapping/maps.glsl"
#include "common/placeholder.glsl"
in vec3 v_position;
in vec3 v_normal;
uniform mat3 u_view_to_world;
uniform samplerCube u_source;
uniform samplerCube u_prefiltered;
uniform int u_levels;
uniform float u_roughness;
uniform int u_lobe;
uniform int u_count;
uniform float u_filter_size;
uniform float u_ior;
out vec4 out_color;

vec3 radiance(vec3 l, float lod) {
    return textureLod(u_source, l, lod).rgb;
}

void main() {
    vec3 v = -normalize(v_position);
    vec3 n = normalize(v_normal);
    n = dot(n, v) < 0.0 ? -n : n;
    vec3 nw = u_view_to_world * n;
    vec3 vw = u_view_to_world * v;
#if defined(SAMPLED)
    vec3 c = sample_lobe(nw, vw, u_roughness, u_lobe, u_count, u_filter_size);
#elif defined(REFRACTED) && defined(PLACEHOLDER)
    vec3 c = placeholder(v_position, v_normal, u_exposure);
#elif defined(REFRACTED)
    vec4 t = glossy_refraction(v, n, u_ior, u_roughness);
    vec3 c = glossy_lookup(u_prefiltered, u_view_to_world * t.xyz, t.w, u_levels);
#else
    vec3 c = glossy_lookup(u_prefiltered, reflect(-vw, nw), u_roughness, u_levels);
#endif
    out_color = shade_output(c, 1.0);
}
