#version 460
#extension GL_GOOGLE_include_directive : require
// The clouds' sky map (the interactive configuration, clouds.sky_map): every cloud seen from the
// camera in each direction of a map over the clouds' bounds (lib/clouds.glsl), over the sky (rgb: the light they scatter toward
// the camera, a: their transmittance). Reflection rays that leave the scene read it, one lookup,
// instead of marching every cloud: the clouds are far from the surfaces that reflect them, so seen
// from the camera they stand where the surfaces see them (the parallax: the surface's distance from
// the camera over the cloud's). Drawn each frame before the lighting pass.
#include "shared/bindings.h"
layout(set = 0, binding = BINDING_FRAME, std140) uniform FrameBlock { FrameUniforms frame; };
layout(local_size_x = COMPUTE_GROUP_X, local_size_y = COMPUTE_GROUP_Y) in;
layout(constant_id = 0) const bool CLOUD_LIGHT_MAP = false;
#include "lib/clouds.glsl"
#ifdef CLOUD_NANOVDB_LIB  // (the build's second variant: clouds.layout nanovdb)
#include "lib/cloud_nanovdb.glsl"
#endif

layout(set = 0, binding = BINDING_CLOUD_SKY, rgba16f) uniform writeonly image2D skyOut;

void main() {
  ivec2 px = ivec2(gl_GlobalInvocationID.xy);
  const ivec2 size = ivec2(CLOUD_SKY_WIDTH, CLOUD_SKY_HEIGHT);
  if (any(greaterThanEqual(px, size))) return;
  vec3 dir = cloudSkyDirection((vec2(px) + 0.5) / vec2(size)), eye = frame.cloudSkyEye.xyz;  // (this frame's camera)
  CloudLight r = marchClouds(eye, dir, frame.march.z, 0.5);
  imageStore(skyOut, px, vec4(r.inscattered, r.transmittance));
}
