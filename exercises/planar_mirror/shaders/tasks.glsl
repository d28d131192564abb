// Lab planar_mirror: the GLSL task. Replace the body, and delete the
// `#pragma labs_todo` line when you are done.

// Task 3c. The signed distance of the world-space point `p` (before reflection)
// to the clip plane `plane` = (a, b, c, d): positive on the kept side, negative
// where the primitive must be clipped. The provided code writes it to
// gl_ClipDistance[0] (slide "Plans de clipping"); it only clips while
// GL_CLIP_DISTANCE0 is enabled.
float mirror_clip_distance(vec3 p, vec4 plane) {
#pragma labs_todo(mirror_clip_distance)
    return 1.0;
}
