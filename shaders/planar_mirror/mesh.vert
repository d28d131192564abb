// Lab planar_mirror, vertex stage. The meshes are in world space; the reflected
// pass differs only by its view matrix (M concatenated with the view) and by the
// clip plane, whose distance is the student's task 3c (slide "Plans de clipping").
#include "tasks.glsl"
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;

uniform mat4 u_view;
uniform mat4 u_projection;
uniform vec4 u_clip_plane; // world space; (0, 0, 0, 1) outside the reflected pass

out vec3 v_normal;

void main() {
    v_normal = a_normal;
    gl_ClipDistance[0] = mirror_clip_distance(a_position, u_clip_plane);
    gl_Position = u_projection * u_view * vec4(a_position, 1.0);
}
