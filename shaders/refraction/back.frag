// Pass 1 of Oliveira & Brauwers 2007: the back faces' view-space normal, as
// interpolated (not unit), and distance -z; the clear colour's 0 means none.
in vec3 v_position;
in vec3 v_normal;
out vec4 out_color;
void main() {
    out_color = vec4(v_normal, -v_position.z);
}
