// Lab planar_mirror: the GLSL task, completed.

// Task 3c. The signed distance to the plane (exact for a unit normal; its sign is
// what clipping uses).
float mirror_clip_distance(vec3 p, vec4 plane) {
    return dot(plane, vec4(p, 1.0));
}
