// Written to colour attachment 0 by `layout(location = 0)` (GL 3.3), which
// does what the slide's glBindFragDataLocation(prg, 0, "out_color") does
// before the program is linked, without a call that is easy to forget.
in vec3 v_normal;
uniform vec3 u_colour;
layout(location = 0) out vec4 out_color;
void main() {
    float light = 0.35 + 0.65 * max(dot(normalize(v_normal), normalize(vec3(0.3, 1.0, 0.5))), 0.0);
    out_color = vec4(u_colour * light, 1.0);
}
