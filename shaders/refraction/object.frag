// The glass object's front faces: the exit direction by the variant the
// scene's #define names, the environment along it and along the reflected
// vector, mixed by Fresnel (task 3c). DIRECTION_OUTPUT writes the world-space
// exit direction and the method's code instead, for the grader; PLACEHOLDER
// draws common/placeholder.glsl's object while task 4 is not done.
#include "refraction/back.glsl"
#include "tasks.glsl"
#include "environment_mapping/maps.glsl"
#include "common/placeholder.glsl"
in vec3 v_position;
in vec3 v_normal;
uniform mat3 u_view_to_world;
uniform float u_ior;
uniform float u_length;
uniform int u_steps;
uniform int u_refinements;
out vec4 out_color;

// The second interface at the point the march or the guess found (code 3:
// none found, the first refraction looked up as it is).
vec4 leave_at(vec3 t1, vec3 q) {
    vec4 b = back_at(q);
    if (b.a == 0.0 || dot(b.xyz, b.xyz) == 0.0) {
        return vec4(t1, 3.0);
    }
    return exit_direction(t1, b.xyz, u_ior);
}

vec4 exit_of(vec3 p, vec3 n) {
    vec3 t1 = one_interface(p, n, u_ior);
#if defined(ONE_INTERFACE)
    return vec4(t1, 1.0);
#elif defined(TWO_INTERFACES)
    vec2 ab = march(p, t1, u_length, u_steps, u_refinements);
    if (ab.x < 0.0) {
        return vec4(t1, 3.0);
    }
    return leave_at(t1, p + t1 * (0.5 * (ab.x + ab.y)));
#else
    // Wyman 2005: the distance through the object along the eye's ray (d_V),
    // from the back face behind this fragment, taken along t1.
    float back = back_at(p).a;
    if (back == 0.0) {
        return vec4(t1, 3.0);
    }
    float d = length(p) * (back / -p.z - 1.0);
    return leave_at(t1, p + t1 * max(d, 0.0));
#endif
}

void main() {
    vec4 e = exit_of(v_position, v_normal);
    vec3 exit_world = u_view_to_world * e.xyz;
#ifdef DIRECTION_OUTPUT
    out_color = vec4(exit_world, e.w);
#elif defined(PLACEHOLDER)
    out_color = shade_output(placeholder(v_position, v_normal, u_exposure), 1.0);
#else
    vec3 v = -normalize(v_position);
    vec3 n = normalize(v_normal);
    n = dot(n, v) < 0.0 ? -n : n;
    vec3 r = u_view_to_world * reflect(-v, n);
    vec3 c = fresnel_mix(environment(r), environment(exit_world), dot(v, n), 1.0, u_ior);
    out_color = shade_output(c, 1.0);
#endif
}
