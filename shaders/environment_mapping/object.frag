// The mirror object: the environment along the reflected vector (task 1b), per
// fragment from the interpolated position and normal, or as interpolated.
#include "tasks.glsl"
#include "environment_mapping/maps.glsl"
#include "common/placeholder.glsl"
in vec3 v_position;
in vec3 v_normal;
in vec3 v_reflected;
uniform mat3 u_view_to_world;
out vec4 out_color;
void main() {
#ifdef PLACEHOLDER
    // A task still marked: common/placeholder.glsl's object (see render.rs).
    out_color = shade_output(placeholder(v_position, v_normal, u_exposure), 1.0);
    return;
#endif
#ifdef PER_VERTEX
    vec3 r = v_reflected;
#else
    vec3 r = world_reflection(v_position, v_normal, u_view_to_world);
#endif
    out_color = shade_output(environment(r), 1.0);
}
