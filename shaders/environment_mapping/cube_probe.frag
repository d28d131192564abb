// Grading probe of task 3: what the GPU's own cube lookup returns along each
// direction of a table, from a cube whose texels hold (face, i, j).
uniform sampler2D u_r;
uniform samplerCube u_cube;
out vec4 out_value;
void main() {
    vec3 r = texelFetch(u_r, ivec2(gl_FragCoord.xy), 0).xyz;
    out_value = vec4(texture(u_cube, r).rgb, 1.0);
}
