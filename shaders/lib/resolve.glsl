// Reflection resolve: blur the reflected radiance by roughness (a depth-aware disc gather), then add
// it as the specular ambient term, weighted by the split-sum environment BRDF, so metals tint their
// reflection by their colour (f0 = albedo) and dielectrics reflect at 4 %.
#ifndef HYBRID_RESOLVE_GLSL
#define HYBRID_RESOLVE_GLSL
#include "shared/bindings.h"
layout(set = 0, binding = BINDING_FRAME, std140) uniform FrameBlock { FrameUniforms frame; };
#include "lib/camera.glsl"

layout(local_size_x = LIGHTING_TILE, local_size_y = LIGHTING_TILE) in;  // (with tiles, a workgroup is one)
layout(constant_id = 0) const int TILES = RESOLVE_ALL;  // RESOLVE_*: the lighting's tiles this dispatch covers
layout(set = 0, binding = BINDING_RESOLVE_TILES, std430) readonly buffer ResolveTiles {
  uvec4 blurredDispatch, plainDispatch;
  uint list[];  // (blurred tiles from 0, plain ones from the tile count: shaders/lighting_tiles.comp.glsl)
} tiles;
layout(set = 0, binding = BINDING_DEPTH) uniform sampler2D depthTex;
layout(set = 0, binding = BINDING_GALBEDO) uniform sampler2D gAlbedo;
layout(set = 0, binding = BINDING_GNORMAL) uniform sampler2D gNormal;
layout(set = 0, binding = BINDING_GAUX) uniform sampler2D gAux;
#ifdef PACKED_SAMPLES
layout(set = 0, binding = BINDING_GEMISSIVE) uniform sampler2D gEmissive;
#endif
layout(set = 0, binding = BINDING_HDR, rgba16f) uniform readonly image2D hdrIn;
layout(set = 0, binding = BINDING_REFLECTION, rgba16f) uniform readonly image2D reflectionIn;
#ifdef PACKED_SAMPLES
layout(set = 0, binding = BINDING_OUTPUT, rgba32ui) uniform writeonly uimage2D hdrOut;
#include "lib/packing.glsl"
#else
layout(set = 0, binding = BINDING_OUTPUT, rgba16f) uniform writeonly image2D hdrOut;
#endif

// The pixel's colour; packed below render scale 1 with its layer, linear depth and normal.
void storeResolved(ivec2 px, vec3 color, float layer, float object, float depth, vec3 n) {
#ifdef PACKED_SAMPLES
  imageStore(hdrOut, px, packSample(color, layer, object, depth, n));
#else
  imageStore(hdrOut, px, vec4(color, 1.0));
#endif
}

// Karis's analytic fit of the split-sum environment BRDF (after Lazarov 2013).
vec2 envBRDF(float roughness, float nv) {
  const vec4 c0 = vec4(-1.0, -0.0275, -0.572, 0.022);
  const vec4 c1 = vec4(1.0, 0.0425, 1.04, -0.04);
  vec4 r = roughness * c0 + c1;
  float a004 = min(r.x * r.x, exp2(-9.28 * nv)) * r.x + r.y;
  return vec2(-1.04, 1.04) * a004 + r.zw;
}

// Straight-line code, as in the temporal pass: llvmpipe runs both sides of a branch, and after an
// early return every image read and write of the rest runs under a partial mask, lane by lane. So
// no pixel returns early: one past the grid's edge shades the edge's pixel again (and stores the
// same value there), the sky's pixels take the whole path and keep their own colour at the end, and
// a tap that does not count is read and weighted 0.
void main() {
  ivec2 size = ivec2(frame.sampledSize.xy);  // this pass's grid (the output's at render scale 1)
  ivec2 px = ivec2(gl_GlobalInvocationID.xy);
  if (TILES != RESOLVE_ALL) {  // the workgroup is the tile its list names
    ivec2 count = (textureSize(depthTex, 0) + LIGHTING_TILE - 1) / LIGHTING_TILE;
    uint t = tiles.list[(TILES == RESOLVE_PLAIN ? count.x * count.y : 0) + gl_WorkGroupID.x];
    px = ivec2(int(t) % count.x, int(t) / count.x) * LIGHTING_TILE + ivec2(gl_LocalInvocationID.xy);
  }
  px = min(px, size - 1);
  vec4 color = imageLoad(hdrIn, px);
  vec4 aux = texelFetch(gAux, px, 0);
  bool sky = aux.x == LAYER_SKY;
  vec4 albedoMetallic = texelFetch(gAlbedo, px, 0);
  vec4 normalRoughness = texelFetch(gNormal, px, 0);
  float roughness = normalRoughness.w;
  float depth = linearDepth(texelFetch(depthTex, px, 0).r);

  // Gather over a disc whose radius grows with roughness; skip samples on other surfaces. Each
  // sample is weighted by 1 / (1 + its luminance) when the disc is wider than a pixel (Karis 2014):
  // one ray that met a highlight (the sun on a mirror, an HDR spike) is one sample of the lobe, and
  // an even mean would copy it to every pixel whose disc has a tap on it, a pattern of bright dots.
  // Only a reflection that was marched is blurred: the blur spreads the one ray a pixel marched over
  // its lobe. A surface rougher than reflection.max_roughness marched none and took the sky along its
  // mirror direction, which is as smooth as the sky (with reflections off, every surface's is
  // blurred, as before). So a tile with no marched pixel is drawn with no taps (RESOLVE_PLAIN): the
  // same image; on the course, 904 of 920 tiles, and this pass 4.7 -> 3.0 ms under load.
  bool marched = dot(normalRoughness.xyz, normalRoughness.xyz) > 0.0 &&
                 ((int(frame.options.z) & LIGHTING_RAYS_REFLECTION) == 0 || roughness <= frame.options.y);
  float radius = roughness * frame.shadow.w / frame.sampling.x;  // (the blur is in output pixels)
  bool blurs = marched && radius >= 0.5;
  vec3 own = imageLoad(reflectionIn, px).rgb;
  const vec3 LUMA = vec3(0.2126, 0.7152, 0.0722);
  float wOwn = blurs ? 1.0 / (1.0 + dot(own, LUMA)) : 1.0;
  vec3 sum = own * wOwn;
  float weight = wOwn;
#ifdef PACKED_SAMPLES
  const int disc = 8;  // (the sampled grid's pixels are twice as far apart: the disc has a quarter of them)
#else
  const int disc = 16;
#endif
  const int taps = TILES == RESOLVE_PLAIN ? 0 : disc;
  for (int i = 0; i < taps; ++i) {
    float a = float(i) * 2.39996323;  // golden angle
    float rr = radius * sqrt((float(i) + 0.5) / float(disc));
    ivec2 q = clamp(px + ivec2(round(rr * vec2(cos(a), sin(a)))), ivec2(0), size - 1);
    float dq = linearDepth(texelFetch(depthTex, q, 0).r);
    bool counts = blurs && texelFetch(gAux, q, 0).x != LAYER_SKY && !(abs(dq - depth) > 0.05 * depth);
    vec3 c = imageLoad(reflectionIn, q).rgb;
    float w = 1.0 / (1.0 + dot(c, LUMA));
    sum += counts ? c * w : vec3(0.0);
    weight += counts ? w : 0.0;
  }
  vec3 reflected = sum / weight;

  vec3 dir = normalize(pixelRay(vec2(outputPixel(px))));
  vec3 n = dot(normalRoughness.xyz, normalRoughness.xyz) > 0.0 ? normalize(normalRoughness.xyz) : -dir;  // (unlit: none)
  float nv = clamp(dot(n, -dir), 0.0, 1.0);
  vec3 f0 = mix(vec3(0.04), albedoMetallic.rgb, albedoMetallic.a);
  vec2 ab = envBRDF(roughness, nv);
  vec3 lit = color.rgb + reflected * (f0 * ab.x + ab.y);
  float layer = aux.x;
#ifdef PACKED_SAMPLES
  // A mesh sample goes out less its emission and divided by its albedo (lib/packing.glsl): the
  // temporal pass puts back those of the output pixel it lands on, which the mesh G-buffer has at
  // full resolution.
  vec3 emissive = texelFetch(gEmissive, px, 0).rgb;
  lit = layer == LAYER_MESH ? max(lit - emissive, vec3(0.0)) / max(albedoMetallic.rgb, vec3(MIN_ALBEDO)) : lit;
#endif
  storeResolved(px, sky ? color.rgb : lit, layer, sky ? -1.0 : aux.w, sky ? 1.0 / 0.0 : depth, sky ? vec3(0.0) : n);
}
#endif
