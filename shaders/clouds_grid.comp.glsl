#version 460
#extension GL_GOOGLE_include_directive : require
// Clouds below clouds.scale 1 (the interactive configuration), first half: one ray per k x k block
// of output pixels, through the block's centre, marched through every volume to the block's
// farthest surface (the sky, where the block shows any), into the clouds' grid;
// clouds_composite.comp.glsl upsamples it. With temporal reuse each frame's steps are offset anew
// (a golden-ratio sequence) and the grid is blended with the last frame's (a quarter of the new),
// so a view that only turns accumulates several step offsets: finer steps than it marches.
#include "shared/bindings.h"
layout(set = 0, binding = BINDING_FRAME, std140) uniform FrameBlock { FrameUniforms frame; };
layout(local_size_x = COMPUTE_GROUP_X, local_size_y = COMPUTE_GROUP_Y) in;
#include "lib/camera.glsl"
layout(constant_id = 0) const bool CLOUD_LIGHT_MAP = false;  // (the interactive configuration: its light maps)
#include "lib/clouds.glsl"
#ifdef CLOUD_NANOVDB_LIB  // (the build's second variant: clouds.layout nanovdb)
#include "lib/cloud_nanovdb.glsl"
#endif
#include "lib/cloud_dispatch.glsl"

layout(set = 0, binding = BINDING_DEPTH) uniform sampler2D depthTex;
layout(set = 0, binding = BINDING_CLOUD_GRID, rgba16f) uniform writeonly image2D gridLight;
layout(set = 0, binding = BINDING_CLOUD_GRID_DEPTH, r32f) uniform writeonly image2D gridDepth;
layout(set = 0, binding = BINDING_CLOUD_READS, rgba32f) uniform writeonly image2D readsOut;
layout(set = 0, binding = BINDING_CLOUD_GRID_HISTORY) uniform sampler2D historyLight;       // (linear)
layout(set = 0, binding = BINDING_CLOUD_GRID_DEPTH_HISTORY) uniform sampler2D historyDepth;  // (nearest)

void main() {
  if (any(greaterThanEqual(ivec2(gl_GlobalInvocationID.xy), dispatch.rect.zw))) return;
  ivec2 g = dispatch.rect.xy + ivec2(gl_GlobalInvocationID.xy);
  int k = dispatch.which.y;
  ivec2 size = ivec2(frame.resolution.xy);
  float least = 1.0;  // reversed Z: the farthest surface has the least depth value
  for (int j = 0; j < k; ++j)
    for (int i = 0; i < k; ++i) least = min(least, texelFetch(depthTex, min(g * k + ivec2(i, j), size - 1), 0).r);
  vec3 ray = pixelRay(vec2(g * k) + 0.5 * float(k - 1));
  float len = length(ray), depth = linearDepth(least);
  bool reuse = dispatch.which.w != 0;
  float offset = reuse ? fract(0.5 + 0.618034 * float(dispatch.which.z)) : 0.5;
  CloudLight r = marchClouds(frame.cameraPosition.xyz, ray / len, depth * len, offset);
  vec4 light = vec4(r.inscattered, r.transmittance);
  // The last frame's grid where this ray's direction was (the camera only turned), if it saw the
  // same depth there.
  vec4 clip = frame.prevViewProjRel * vec4(ray, 0.0);
  vec2 prev = ((clip.xy / clip.w * 0.5 + 0.5) * frame.resolution.xy - 0.5 - 0.5 * float(k - 1)) / float(k);
  ivec2 p = ivec2(round(prev));
  bool inside = clip.w > 0.0 && all(greaterThanEqual(p, dispatch.previous.xy)) && all(lessThan(p, dispatch.previous.xy + dispatch.previous.zw));
  vec2 texel = 1.0 / vec2(textureSize(historyLight, 0));
  float before = texelFetch(historyDepth, clamp(p, ivec2(0), size - 1), 0).r;
  bool seen = reuse && inside && abs(before - depth) <= 0.02 * depth;
  vec4 history = textureLod(historyLight, (clamp(prev, vec2(dispatch.previous.xy), vec2(dispatch.previous.xy + dispatch.previous.zw - 1)) + 0.5) * texel, 0.0);
  light = seen ? mix(history, light, 0.25) : light;
  imageStore(gridLight, g, light);
  imageStore(gridDepth, g, vec4(depth));  // a view depth: comparable from any pixel's ray
  ivec2 counted = min(g * k, size - 1);
  imageStore(readsOut, counted, vec4(cloudReads, cloudVoxelReads, 0, 0));
}
