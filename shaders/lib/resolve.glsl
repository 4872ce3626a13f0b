// Reflection resolve: blur the reflected radiance by roughness (a depth-aware disc gather), then add
// it as the specular ambient term, weighted by the split-sum environment BRDF, so metals tint their
// reflection by their colour (f0 = albedo) and dielectrics reflect at 4 %.
#ifndef HYBRID_RESOLVE_GLSL
#define HYBRID_RESOLVE_GLSL
#include "shared/bindings.h"
layout(set = 0, binding = BINDING_FRAME, std140) uniform FrameBlock { FrameUniforms frame; };
#include "lib/camera.glsl"

layout(local_size_x = COMPUTE_GROUP_X, local_size_y = COMPUTE_GROUP_Y) in;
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

void main() {
  ivec2 px = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = ivec2(frame.sampledSize.xy);  // this pass's grid (the output's at render scale 1)
  if (px.x >= size.x || px.y >= size.y) return;
  vec4 color = imageLoad(hdrIn, px);
  if (texelFetch(gAux, px, 0).x == LAYER_SKY) {
    storeResolved(px, color.rgb, LAYER_SKY, -1.0, 1.0 / 0.0, vec3(0.0));
    return;
  }
  vec4 albedoMetallic = texelFetch(gAlbedo, px, 0);
  vec4 normalRoughness = texelFetch(gNormal, px, 0);
  float roughness = normalRoughness.w;
  float depth = linearDepth(texelFetch(depthTex, px, 0).r);

  // Gather over a disc whose radius grows with roughness; skip samples on other surfaces. Each
  // sample is weighted by 1 / (1 + its luminance) when the disc is wider than a pixel (Karis 2014):
  // one ray that met a highlight (the sun on a mirror, an HDR spike) is one sample of the lobe, and
  // an even mean would copy it to every pixel whose disc has a tap on it, a pattern of bright dots.
  float radius = roughness * frame.shadow.w / frame.sampling.x;  // (the blur is in output pixels)
  vec3 own = imageLoad(reflectionIn, px).rgb;
  const vec3 LUMA = vec3(0.2126, 0.7152, 0.0722);
  float wOwn = radius >= 0.5 ? 1.0 / (1.0 + dot(own, LUMA)) : 1.0;
  vec3 sum = own * wOwn;
  float weight = wOwn;
  if (radius >= 0.5) {
#ifdef PACKED_SAMPLES
    const int taps = 8;  // (the sampled grid's pixels are twice as far apart: the disc has a quarter of them)
#else
    const int taps = 16;
#endif
    for (int i = 0; i < taps; ++i) {
      float a = float(i) * 2.39996323;  // golden angle
      float rr = radius * sqrt((float(i) + 0.5) / float(taps));
      ivec2 q = clamp(px + ivec2(round(rr * vec2(cos(a), sin(a)))), ivec2(0), size - 1);
      if (texelFetch(gAux, q, 0).x == LAYER_SKY) continue;
      float dq = linearDepth(texelFetch(depthTex, q, 0).r);
      if (abs(dq - depth) > 0.05 * depth) continue;
      vec3 c = imageLoad(reflectionIn, q).rgb;
      float w = 1.0 / (1.0 + dot(c, LUMA));
      sum += c * w;
      weight += w;
    }
  }
  vec3 reflected = sum / weight;

  vec3 dir = normalize(pixelRay(vec2(outputPixel(px))));
  vec3 n = dot(normalRoughness.xyz, normalRoughness.xyz) > 0.0 ? normalize(normalRoughness.xyz) : -dir;  // (unlit: none)
  float nv = clamp(dot(n, -dir), 0.0, 1.0);
  vec3 f0 = mix(vec3(0.04), albedoMetallic.rgb, albedoMetallic.a);
  vec2 ab = envBRDF(roughness, nv);
  color.rgb += reflected * (f0 * ab.x + ab.y);
  vec4 aux = texelFetch(gAux, px, 0);
  float layer = aux.x;
#ifdef PACKED_SAMPLES
  // A mesh sample goes out less its emission and divided by its albedo (lib/packing.glsl): the
  // temporal pass puts back those of the output pixel it lands on, which the mesh G-buffer has at
  // full resolution.
  if (layer == LAYER_MESH)
    color.rgb = max(color.rgb - texelFetch(gEmissive, px, 0).rgb, vec3(0.0)) / max(albedoMetallic.rgb, vec3(MIN_ALBEDO));
#endif
  storeResolved(px, color.rgb, layer, aux.w, depth, n);
}
#endif
