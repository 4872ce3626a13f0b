#version 460
#extension GL_GOOGLE_include_directive : require
// Tonemap: exposure, Narkowicz's ACES fit, then sRGB encoding into the 8-bit output.
#include "shared/bindings.h"
layout(set = 0, binding = BINDING_FRAME, std140) uniform FrameBlock { FrameUniforms frame; };
layout(local_size_x = COMPUTE_GROUP_X, local_size_y = COMPUTE_GROUP_Y) in;
layout(set = 0, binding = BINDING_HDR, rgba16f) uniform readonly image2D hdrIn;
layout(set = 0, binding = BINDING_OUTPUT, rgba8) uniform writeonly image2D ldrOut;

vec3 aces(vec3 x) { return clamp(x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0); }
vec3 srgbEncode(vec3 c) {
  return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}

void main() {
  ivec2 px = ivec2(gl_GlobalInvocationID.xy);
  if (px.x >= int(frame.resolution.x) || px.y >= int(frame.resolution.y)) return;
  vec3 c = imageLoad(hdrIn, px).rgb * frame.ambientOcclusion.w;
  c = any(isnan(c)) ? vec3(1.0, 0.0, 1.0) : c;  // make a NaN visible rather than black
  imageStore(ldrOut, px, vec4(srgbEncode(aces(c)), 1.0));
}
