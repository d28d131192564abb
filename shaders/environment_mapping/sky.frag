// The background: the environment along the eye's ray through the pixel.
#include "tasks.glsl"
#include "environment_mapping/maps.glsl"
in vec2 v_ndc;
// inverse(P · R), R the view's rotation: clip space back to a world direction.
uniform mat4 u_sky_inverse;
out vec4 out_color;
void main() {
    vec4 d = u_sky_inverse * vec4(v_ndc, 1.0, 1.0);
    out_color = shade_output(environment(d.xyz / d.w), 0.0);
}
