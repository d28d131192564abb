// Lab normal_mapping, fragment stage. The tasks (decode_normal, shading_normal) are
// the student's, in their own tasks.glsl; without a normal map none of it is compiled.
#include "common/lighting.glsl"
#if defined(TANGENT_SPACE_MAP) || defined(OBJECT_SPACE_MAP)
#include "tasks.glsl"
uniform sampler2D u_normal_map;
#endif

in vec3 v_normal;
in vec2 v_uv;
in vec3 v_position_view;
#ifdef HAS_TANGENT
in vec4 v_tangent;
#endif

uniform mat3 u_normal_matrix; // object -> view, for normals
uniform vec3 u_light_view;    // unit, towards the light
uniform vec3 u_albedo;

out vec4 out_color;

void main() {
#if defined(TANGENT_SPACE_MAP)
    vec3 n = shading_normal(v_normal, v_tangent, texture(u_normal_map, v_uv).rgb, u_normal_matrix);
#elif defined(OBJECT_SPACE_MAP)
    vec3 n = normalize(u_normal_matrix * decode_normal(texture(u_normal_map, v_uv).rgb));
#else
    vec3 n = normalize(u_normal_matrix * normalize(v_normal));
#endif
    vec3 c = blinn_phong(n, normalize(-v_position_view), u_light_view, u_albedo);
    out_color = vec4(linear_to_srgb(c), 1.0);
}
