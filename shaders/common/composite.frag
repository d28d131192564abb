// The window's views: the exercise (mode 0), the reference (1), or their
// difference amplified eight times (2), as Stanford CS248's D key shows it.
uniform sampler2D u_a;
uniform sampler2D u_b;
uniform int u_mode;
uniform ivec2 u_origin;
out vec4 out_color;
void main() {
    ivec2 p = ivec2(gl_FragCoord.xy) - u_origin;
    vec4 a = texelFetch(u_a, p, 0);
    vec4 b = texelFetch(u_b, p, 0);
    out_color = u_mode == 0 ? a : u_mode == 1 ? b : vec4(min(abs(a.rgb - b.rgb) * 8.0, vec3(1.0)), 1.0);
}
