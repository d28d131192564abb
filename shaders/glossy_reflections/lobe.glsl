// The scaffold's part of the lobes: the frame about a direction, the
// roughness's α and Phong exponent, and the prototypes of the GLSL tasks (so
// that tasks.glsl may define them in any order) and of `radiance`, which the
// shader that includes this file defines: the environment along `l` at `lod`.

// An orthonormal frame about unit z, right-handed: columns x, y, z
// (Duff et al. 2017, "Building an Orthonormal Basis, Revisited").
mat3 lobe_frame(vec3 z) {
    float s = z.z >= 0.0 ? 1.0 : -1.0;
    float a = -1.0 / (s + z.z);
    float b = z.x * z.y * a;
    return mat3(vec3(1.0 + s * z.x * z.x * a, s * b, -s * z.x), vec3(b, s + z.y * z.y * a, -z.y), z);
}

// GGX's α of a roughness (Burley 2012): α = ρ².
float ggx_alpha(float roughness) {
    return roughness * roughness;
}

// Phong's exponent of a roughness: Walter et al. 2007's 2/α² - 2 of the half
// vector, over 4 for the reflected vector.
float phong_exponent(float roughness) {
    float a = max(ggx_alpha(roughness), 1e-4);
    return max((2.0 / (a * a) - 2.0) / 4.0, 0.0);
}

// Lobe codes.
const int PHONG = 0;
const int GGX = 1;

vec3 radiance(vec3 l, float lod);
vec2 hammersley(uint i, uint n);
vec4 lobe_sample(vec2 u, int lobe, float roughness, vec3 n, vec3 v);
vec3 sample_lobe(vec3 n, vec3 v, float roughness, int lobe, int count, float filter_size);
vec3 glossy_lookup(samplerCube prefiltered, vec3 r, float roughness, int levels);
float fis_lod(float pdf, int count, float size);
vec4 glossy_refraction(vec3 v, vec3 n, float ior, float roughness);
