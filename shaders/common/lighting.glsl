// Shared lighting of the labs: Blinn-Phong in view space, and the sRGB encoding of
// the output (the framebuffers are plain RGBA8, so the shader encodes).

vec3 blinn_phong(vec3 n, vec3 to_eye, vec3 to_light, vec3 albedo) {
    float diffuse = max(dot(n, to_light), 0.0);
    vec3 h = normalize(to_eye + to_light);
    float specular = diffuse > 0.0 ? pow(max(dot(n, h), 0.0), 48.0) : 0.0;
    return albedo * (0.08 + 0.92 * diffuse) + vec3(0.25 * specular);
}

vec3 linear_to_srgb(vec3 c) {
    c = clamp(c, 0.0, 1.0);
    return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(0.0031308, c));
}
