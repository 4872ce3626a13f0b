#version 460
#extension GL_GOOGLE_include_directive : require
// Clouds below clouds.scale 1, last: each pixel that the composite found no grid sample for (a
// surface inside a cloud, at an edge) marches its own ray through every volume to its depth, and
// composites it over the lit image. Dispatched indirectly: as many groups as such pixels need.
#include "shared/bindings.h"
layout(set = 0, binding = BINDING_FRAME, std140) uniform FrameBlock { FrameUniforms frame; };
layout(local_size_x = 64) in;
#include "lib/camera.glsl"
layout(constant_id = 0) const bool CLOUD_LIGHT_MAP = false;
#include "lib/clouds.glsl"
#ifdef CLOUD_NANOVDB_LIB  // (the build's second variant: clouds.layout nanovdb)
#include "lib/cloud_nanovdb.glsl"
#endif
#include "lib/cloud_fallback.glsl"

layout(set = 0, binding = BINDING_DEPTH) uniform sampler2D depthTex;
layout(set = 0, binding = BINDING_HDR, rgba16f) uniform image2D lit;
layout(set = 0, binding = BINDING_TRANSMITTANCE, r32f) uniform writeonly image2D transmittanceOut;
layout(set = 0, binding = BINDING_CLOUD_READS, rgba32f) uniform image2D readsOut;

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= fallback.count) return;
  ivec2 px = ivec2(fallback.pixels[i] & 0xffffu, fallback.pixels[i] >> 16);
  vec3 ray = pixelRay(vec2(px));
  float len = length(ray);
  float tScene = linearDepth(texelFetch(depthTex, px, 0).r) * len;
  CloudLight r = marchClouds(frame.cameraPosition.xyz, ray / len, tScene, 0.5);
  vec4 color = imageLoad(lit, px);
  imageStore(lit, px, vec4(color.rgb * r.transmittance + r.inscattered, color.a));
  imageStore(transmittanceOut, px, vec4(r.transmittance));
  imageStore(readsOut, px, imageLoad(readsOut, px) + vec4(cloudReads, cloudVoxelReads, 0, 0));
}
