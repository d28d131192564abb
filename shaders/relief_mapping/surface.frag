// Lab relief_mapping, fragment stage of every variant: one shader, the variant
// chosen by a #define (the UI's combo box). Only the chosen variant's code is compiled.
#include "common/lighting.glsl"
#include "relief_mapping/height.glsl"
#include "tasks.glsl"
#include "relief_mapping/variants.glsl"
#ifdef ALL_LAYERS
#include "relief_mapping/all_layers.glsl"
#endif

uniform sampler2D u_albedo;
uniform sampler2D u_normal_map; // unit tangent-space normals of the height at u_scale
uniform vec3 u_eye;
uniform vec3 u_light; // unit, towards the light, world space
uniform float u_scale;
uniform float u_min_layers;
uniform float u_max_layers;
uniform int u_refinements;
uniform int u_output; // 0: the shaded colour; 1: the texture coordinates used; 2: the normal (RGBA32F)

in vec3 v_position;
in vec3 v_normal;
in vec2 v_uv;
in vec4 v_tangent;
out vec4 out_color;

void main() {
    vec3 n = normalize(v_normal);
    // Interpolated on a curved mesh, T is no longer orthogonal to N: Gram-Schmidt
    // again, so that the frame is orthonormal and v a unit vector (a no-op on the plane).
    vec3 t = normalize(v_tangent.xyz - n * dot(n, v_tangent.xyz));
    vec3 b = v_tangent.w * cross(n, t);
    vec3 to_eye = normalize(u_eye - v_position);
    // The view vector in tangent space, towards the eye: v.z = N.V > 0 on the front.
    // Near a curved mesh's silhouette the interpolated normal may turn away from the
    // eye on a triangle that faces it: the tasks' v.z > 0 is kept by a floor that the
    // flat scenes never reach (their N.V is 0.05 or more).
    vec3 v = vec3(dot(to_eye, t), dot(to_eye, b), max(dot(to_eye, n), 0.02));
    vec2 uv = v_uv;
#if defined(STEEP) || defined(OCCLUSION) || defined(RELIEF)
    float layers = layer_count(v.z, u_min_layers, u_max_layers);
#endif
#if defined(PARALLAX)
    uv = parallax(uv, v, u_scale);
#elif defined(PARALLAX_LIMITED)
    uv = parallax_limited(uv, v, u_scale);
#elif defined(STEEP) && defined(ALL_LAYERS)
    uv = linear_search_all_layers(uv, v, u_scale, layers).xy;
#elif defined(STEEP)
    uv = steep_parallax(uv, v, u_scale, layers);
#elif defined(OCCLUSION) && defined(ALL_LAYERS)
    uv = parallax_occlusion_all_layers(uv, v, u_scale, layers);
#elif defined(OCCLUSION)
    uv = parallax_occlusion(uv, v, u_scale, layers);
#elif defined(RELIEF)
    uv = relief(uv, v, u_scale, layers, u_refinements);
#endif
#if defined(BUMP)
    vec3 nt = bump_normal(uv, u_scale);
#else
    vec3 nt = normalize(texture(u_normal_map, uv).xyz);
#endif
    vec3 normal = normalize(t * nt.x + b * nt.y + n * nt.z);
    vec3 albedo = texture(u_albedo, uv).rgb;
    vec3 c = albedo * (0.25 + 0.75 * max(dot(normal, u_light), 0.0));
    if (u_output == 1) {
        out_color = vec4(uv, 1.0, 1.0);
    } else if (u_output == 2) {
        out_color = vec4(normal, 1.0);
    } else {
        out_color = vec4(linear_to_srgb(c), 1.0);
    }
}
