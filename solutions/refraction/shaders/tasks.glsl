// Lab refraction: the GLSL tasks (reference solution). The scaffold's
// refraction/back.glsl is included before this file: back_at, outside, back_normal.

// Task 1b. Bec 1997, the slide's formula; the zero vector past the critical
// angle, as GLSL's refract returns.
vec3 bec_refract(vec3 v, vec3 n, float i) {
    // No bend; in f32, 1 + (w - 1)(w + 1) cancels at grazing incidence.
    if (i == 1.0) {
        return -v;
    }
    float w = i * dot(v, n);
    float radicand = 1.0 + (w - i) * (w + i);
    if (radicand < 0.0) {
        return vec3(0.0);
    }
    return (w - sqrt(radicand)) * n - i * v;
}

// Task 2. No refracted ray: the light is reflected, all of it.
vec3 transmitted(vec3 v, vec3 n, float i) {
    vec3 t = bec_refract(v, n, i);
    if (t == vec3(0.0)) {
        return reflect(-v, n);
    }
    return t;
}

// Task 3c. Schlick entering the object (n1 <= n2): the cosine on the air's side.
vec3 fresnel_mix(vec3 reflected, vec3 refracted, float cos_theta, float n1, float n2) {
    float f0 = (n1 - n2) / (n1 + n2);
    f0 *= f0;
    float f = f0 + (1.0 - f0) * pow(1.0 - clamp(cos_theta, 0.0, 1.0), 5.0);
    return mix(refracted, reflected, f);
}

// Task 4. v towards the eye (at view space's origin), n unit on v's side,
// from air into the object: i = 1 / ior.
vec3 one_interface(vec3 p, vec3 n, float ior) {
    vec3 v = -normalize(p);
    n = normalize(n);
    if (dot(n, v) < 0.0) {
        n = -n;
    }
    return transmitted(v, n, 1.0 / ior);
}

// Task 5b. Linear steps of len / steps until a point is outside, then
// bisections of the last step; (-1, -1) where no step leaves the object.
vec2 march(vec3 p, vec3 t, float len, int steps, int refinements) {
    float step = len / float(steps);
    float a = 0.0;
    for (int k = 1; k <= steps; ++k) {
        float b = float(k) * step;
        if (outside(p + t * b)) {
            for (int r = 0; r < refinements; ++r) {
                float m = 0.5 * (a + b);
                if (outside(p + t * m)) {
                    b = m;
                } else {
                    a = m;
                }
            }
            return vec2(a, b);
        }
        a = b;
    }
    return vec2(-1.0);
}

// Task 5c. Leaving the object: v = -t, the normal on v's side is the back
// face's flipped inwards, i = ior / 1. Past the critical angle the ray is
// reflected inside (code 2).
vec4 exit_direction(vec3 t, vec3 nb, float ior) {
    vec3 n = -normalize(nb);
    if (dot(n, -t) < 0.0) {
        n = -n;
    }
    vec3 t2 = bec_refract(-t, n, ior);
    if (t2 == vec3(0.0)) {
        return vec4(reflect(t, n), 2.0);
    }
    return vec4(t2, 1.0);
}
