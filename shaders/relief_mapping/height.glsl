// Lab relief_mapping: the height map, as the tasks read it. Heights are in [0, 1]
// with 1 on the polygon's plane (the tops) and 0 at depth `scale` under it; the
// searches walk in depth, `depth = 1 - height`. textureLod: the searches sample
// inside loops, where implicit derivatives are undefined (and there are no mipmaps).
uniform sampler2D u_heights;

float height_at(vec2 uv) { return textureLod(u_heights, uv, 0.0).r; }
float depth_at(vec2 uv) { return 1.0 - textureLod(u_heights, uv, 0.0).r; }
// One texel, in texture coordinates.
vec2 texel_size() { return 1.0 / vec2(textureSize(u_heights, 0)); }
