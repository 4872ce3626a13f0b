// Packed per-pixel records of the temporal pass: a sample (colour, layer, depth, normal), one
// RGBA32UI texel, and the history's geometry, one RG32UI texel, so that a pixel costs one fetch. (Unsigned: halves
// in a float's bits can make a denormal, which llvmpipe flushes to zero.)
#ifndef HYBRID_PACKING_GLSL
#define HYBRID_PACKING_GLSL

// Octahedral normal encoding (Meyer et al. 2010): a unit vector as a point of [-1, 1]^2, and back.
vec2 octEncode(vec3 n) {
  n /= abs(n.x) + abs(n.y) + abs(n.z) + 1e-20;
  return n.z >= 0.0 ? n.xy : (1.0 - abs(n.yx)) * vec2(n.x >= 0.0 ? 1.0 : -1.0, n.y >= 0.0 ? 1.0 : -1.0);
}
vec3 octDecode(vec2 e) {
  vec3 n = vec3(e, 1.0 - abs(e.x) - abs(e.y));
  if (n.z < 0.0) n.xy = (1.0 - abs(n.yx)) * vec2(n.x >= 0.0 ? 1.0 : -1.0, n.y >= 0.0 ? 1.0 : -1.0);
  return normalize(n);
}
// A sample's normal: the octahedral point as two halves.
uint packNormal(vec3 n) { return packHalf2x16(octEncode(n)); }
vec3 unpackNormal(uint bits) { return octDecode(unpackHalf2x16(bits)); }

// A sample: x colour rg (halves), y colour b and layer (halves; the layer's half also holds the
// sample's object, a top-level SDF node or mesh instance: layer + 4 (object + 1), exact in a half up
// to object 510, none past it),
// z linear view depth (+inf: sky), w normal.
// A mesh sample's colour is less its emission and divided by its albedo (at least MIN_ALBEDO):
// textures are detail the full-resolution mesh G-buffer has, and lighting is smooth.
#define MIN_ALBEDO (1.0 / 64.0)
const float MAX_SAMPLE_OBJECT = 510.0;
uvec4 packSample(vec3 color, float layer, float object, float depth, vec3 n) {
  float tagged = layer + 4.0 * (object >= 0.0 && object <= MAX_SAMPLE_OBJECT ? object + 1.0 : 0.0);
  return uvec4(packHalf2x16(color.rg), packHalf2x16(vec2(color.b, tagged)), floatBitsToUint(depth),
               layer == LAYER_SKY ? 0u : packNormal(n));
}
// The layer and the top-level node (-1: none) of a sample's tagged layer.
vec2 sampleLayerObject(float tagged) {
  float object = floor(tagged * 0.25);
  return vec2(tagged - 4.0 * object, object - 1.0);
}
// The history's geometry: x linear view depth (+inf: sky); y the normal (octahedral, 12 bits a
// component: bits 0-23), the layer (bits 24-25) and the tag of the epoch in which the pixel was
// shaded (bits 26-31; 0: reconstructed), so exact pixels are kept as they are while nothing moves.
// (Six bits tell epochs apart: a stored tag is 0 or the epoch's it was written in, and the frame
// after an epoch ends rewrites every pixel. Half the bytes of four words: on llvmpipe the temporal
// pass's stores and fetches of it were a fifth of its time.)
uint epochTag(uint epoch) { return epoch == 0u ? 0u : (epoch - 1u) % 63u + 1u; }
uvec2 packGeometry(float depth, float layer, vec3 n, uint epoch) {
  uvec2 u = uvec2(round(clamp(octEncode(n) * 0.5 + 0.5, 0.0, 1.0) * 4095.0));
  uint normal = layer == LAYER_SKY ? 0u : u.x | (u.y << 12);
  return uvec2(floatBitsToUint(depth), normal | (uint(layer) << 24) | (epochTag(epoch) << 26));
}
float geometryDepth(uvec2 g) { return uintBitsToFloat(g.x); }
float geometryLayer(uvec2 g) { return float((g.y >> 24) & 3u); }
uint geometryEpochTag(uvec2 g) { return g.y >> 26; }
vec3 geometryNormal(uvec2 g) { return octDecode(vec2(uvec2(g.y & 4095u, (g.y >> 12) & 4095u)) / 4095.0 * 2.0 - 1.0); }
#endif
