// Lab planar_mirror, fragment stage: diffuse light in world space. It does not
// depend on the viewer, so an object's reflection shows the object as it is lit.
#include "common/lighting.glsl"
#include "common/placeholder.glsl"
in vec3 v_normal;

uniform vec3 u_light;  // world space, unit, towards the light
uniform vec3 u_albedo; // lit: linear albedo; flat: the output colour as stored
uniform int u_flat;    // 1: u_albedo unlit with alpha u_alpha (mirror, probes);
                       // 2: the placeholder of a mirror whose tasks are not done
uniform float u_alpha;

out vec4 out_color;

void main() {
    if (u_flat == 1) {
        out_color = vec4(u_albedo, u_alpha);
        return;
    }
    if (u_flat == 2) {
        // Facing the eye, as far as the stripes care: only the stripes show.
        vec3 facing = vec3(0.0, 0.0, 1.0);
        out_color = vec4(linear_to_srgb(placeholder(facing, facing, 1.0)), 1.0);
        return;
    }
    float d = max(dot(normalize(v_normal), u_light), 0.0);
    out_color = vec4(linear_to_srgb(u_albedo * (0.12 + 0.88 * d)), 1.0);
}
