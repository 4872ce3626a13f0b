#version 460
#extension GL_GOOGLE_include_directive : require
// Clouds at full resolution (DESIGN.md frame step 7; the reference configuration): every output
// pixel's ray marched through the volumes' boxes from the camera to the scene's depth, so clouds
// behind a surface are hidden and a surface inside a cloud is fogged by the part in front of it
// only (lib/clouds.glsl). Composited over the lit image in place; the transmittance into its AOV.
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
layout(set = 0, binding = BINDING_HDR, rgba16f) uniform image2D lit;
layout(set = 0, binding = BINDING_TRANSMITTANCE, r32f) uniform image2D transmittanceOut;
layout(set = 0, binding = BINDING_CLOUD_READS, rgba32f) uniform image2D readsOut;

void main() {
  if (any(greaterThanEqual(ivec2(gl_GlobalInvocationID.xy), dispatch.rect.zw))) return;
  ivec2 px = dispatch.rect.xy + ivec2(gl_GlobalInvocationID.xy);
  vec3 ray = pixelRay(vec2(px));
  float len = length(ray);
  float tScene = linearDepth(texelFetch(depthTex, px, 0).r) * len;  // the sky: the far plane
  CloudLight r = marchClouds(frame.cameraPosition.xyz, ray / len, tScene, 0.5);
  vec4 color = imageLoad(lit, px);
  imageStore(lit, px, vec4(color.rgb * r.transmittance + r.inscattered, color.a));
  imageStore(transmittanceOut, px, vec4(r.transmittance));
  imageStore(readsOut, px, vec4(cloudReads, cloudVoxelReads, 0, 0));
}
