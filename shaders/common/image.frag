// A picture fitted into the viewport and letterboxed: the windows' 2D views
// (normal maps). Rows bottom-up, as uploaded.
uniform sampler2D u_image;
uniform vec2 u_viewport;
uniform vec2 u_image_size;
out vec4 out_color;
void main() {
    vec2 s = min(u_viewport.x / u_image_size.x, u_viewport.y / u_image_size.y) * u_image_size;
    vec2 p = (gl_FragCoord.xy - 0.5 * (u_viewport - s)) / s;
    if (any(lessThan(p, vec2(0.0))) || any(greaterThan(p, vec2(1.0)))) {
        out_color = vec4(0.1, 0.1, 0.12, 1.0);
        return;
    }
    out_color = texture(u_image, p);
}
