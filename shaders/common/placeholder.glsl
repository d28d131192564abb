// What the scaffold draws in place of an object that a task still marked
// `#pragma labs_todo` would leave invisible (a refraction that bends nothing
// shows exactly the background behind it): grey, lit from the eye so that its
// shape reads, striped so that it is never taken for a result. Linear, before
// the exposure, which it undoes: the same grey in every scene.
vec3 placeholder(vec3 p, vec3 n, float exposure) {
    float lit = abs(dot(normalize(n), normalize(p)));
    float stripe = mod(floor((gl_FragCoord.x + gl_FragCoord.y) / 6.0), 2.0);
    return vec3(mix(0.10, 0.22, stripe) * (0.3 + 0.7 * lit)) / max(exposure, 1e-3);
}
