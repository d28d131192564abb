// Lab refraction: the GLSL tasks. Replace each body, and delete its
// `#pragma labs_todo` line when you are done: the grader reports a task still
// marked as not implemented. The provided refraction/back.glsl is included
// before this file: back_at(q), outside(q) and back_normal(q) are yours to use.
// See docs/labs/refraction.md for each task's conventions.

// Task 1b. Bec's refracted vector (slide "Réfraction"): v unit, from the point
// towards the eye; n unit, on v's side; i = n1 / n2. The zero vector where
// there is no refracted ray, as GLSL's refract returns; exactly -v where i = 1.
vec3 bec_refract(vec3 v, vec3 n, float i) {
#pragma labs_todo(bec_refract)
    return -v;
}

// Task 2. The direction the light goes on in: the refracted vector, or where
// there is none (total internal reflection) the reflected one. Never zero.
vec3 transmitted(vec3 v, vec3 n, float i) {
#pragma labs_todo(transmitted)
    return -v;
}

// Task 3c. Schlick's reflectance F entering the object (n1 <= n2; cos_theta
// = v·n on the air's side) and the mix of the two lookups by it.
vec3 fresnel_mix(vec3 reflected, vec3 refracted, float cos_theta, float n1, float n2) {
#pragma labs_todo(fresnel_mix)
    return refracted;
}

// Task 4. One interface: the view-space direction of the ray refracted into
// the object at view-space point p, of interpolated normal n (not unit, and
// perhaps not on the eye's side), for the object's index ior (air is 1).
vec3 one_interface(vec3 p, vec3 n, float ior) {
#pragma labs_todo(one_interface)
    return normalize(p);
}

// Task 5b. March p + s t, s in (0, len], in `steps` linear steps until a point
// is outside(); then `refinements` bisections. Return (a, b): the last s
// inside and the first outside; (-1, -1) where no step leaves the object.
vec2 march(vec3 p, vec3 t, float len, int steps, int refinements) {
#pragma labs_todo(march)
    return vec2(-1.0);
}

// Task 5c. Out through the back face of outward normal nb (not unit): the
// exit direction in xyz and, in w, 1.0 when refracted out, 2.0 when reflected
// inside (total internal reflection; return the reflected direction).
vec4 exit_direction(vec3 t, vec3 nb, float ior) {
#pragma labs_todo(exit_direction)
    return vec4(t, 1.0);
}
