// One level of one face of the prefiltered map (task 3b's draw): the lobe of
// the level's roughness about the texel's direction, with n = v = r (the
// prefilter's assumption: the lobe's shape does not depend on the viewpoint).
#include "glossy_reflections/lobe.glsl"
#include "tasks.glsl"
#include "glossy_reflections/faces.glsl"
uniform samplerCube u_source;
uniform int u_face;
uniform float u_size;
uniform float u_roughness;
uniform int u_lobe;
uniform int u_count;
uniform float u_filter_size;
out vec4 out_color;

vec3 radiance(vec3 l, float lod) {
    return textureLod(u_source, l, lod).rgb;
}

void main() {
    vec3 r = normalize(cube_direction(u_face, gl_FragCoord.xy / u_size));
    out_color = vec4(sample_lobe(r, r, u_roughness, u_lobe, u_count, u_filter_size), 1.0);
}
