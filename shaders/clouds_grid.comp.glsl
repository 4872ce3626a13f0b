#version 460
#extension GL_GOOGLE_include_directive : require
// Clouds below render scale 1 (the interactive configuration), first half: one ray per k x k block
// of output pixels, through the block's centre, marched to the block's farthest surface (the sky,
// where the block shows any), into the clouds' grid; clouds_composite.comp.glsl upsamples it.
#include "shared/bindings.h"
layout(set = 0, binding = BINDING_FRAME, std140) uniform FrameBlock { FrameUniforms frame; };
layout(local_size_x = COMPUTE_GROUP_X, local_size_y = COMPUTE_GROUP_Y) in;
#include "lib/camera.glsl"
layout(constant_id = 0) const bool CLOUD_LIGHT_MAP = false;  // (the interactive configuration: its light maps)
#include "lib/clouds.glsl"
#include "lib/cloud_dispatch.glsl"

layout(set = 0, binding = BINDING_DEPTH) uniform sampler2D depthTex;
layout(set = 0, binding = BINDING_CLOUD_GRID, rgba16f) uniform writeonly image2D gridLight;
layout(set = 0, binding = BINDING_CLOUD_GRID_DEPTH, r32f) uniform writeonly image2D gridDepth;
layout(set = 0, binding = BINDING_CLOUD_READS, r32f) uniform image2D readsOut;

void main() {
  if (any(greaterThanEqual(ivec2(gl_GlobalInvocationID.xy), dispatch.rect.zw))) return;
  ivec2 g = dispatch.rect.xy + ivec2(gl_GlobalInvocationID.xy);
  int k = dispatch.which.y;
  ivec2 size = ivec2(frame.resolution.xy);
  float farthest = 0.0;  // reversed Z: the farthest surface has the least depth value
  float least = 1.0;
  for (int j = 0; j < k; ++j)
    for (int i = 0; i < k; ++i) least = min(least, texelFetch(depthTex, min(g * k + ivec2(i, j), size - 1), 0).r);
  vec3 ray = pixelRay(vec2(g * k) + 0.5 * float(k - 1));
  float len = length(ray);
  float tScene = linearDepth(least) * len;
  CloudLight r = marchCloud(cloud(dispatch.which.x), frame.cameraPosition.xyz, ray / len, tScene, 0.5);
  imageStore(gridLight, g, vec4(r.inscattered, r.transmittance));
  imageStore(gridDepth, g, vec4(tScene / len));  // as a view depth: comparable from any pixel's ray
  ivec2 counted = min(g * k, size - 1);
  imageStore(readsOut, counted, vec4(imageLoad(readsOut, counted).r + float(cloudReads)));
}
