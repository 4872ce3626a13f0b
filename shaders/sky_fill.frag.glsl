#version 460
#extension GL_GOOGLE_include_directive : require
// The lighting pass's sky: where the primary ray hit nothing (reversed Z: depth 0, which this draw's
// depth test keeps), the sky's colour along it and no reflection. The lighting draw beside it is
// tested to the other pixels: on llvmpipe a branch skips no code, and the lighting shader's early
// return cost a sky pixel as much as a lit one, where a failed early depth test skips the shader.
#include "shared/bindings.h"
layout(early_fragment_tests) in;
layout(set = 0, binding = BINDING_FRAME, std140) uniform FrameBlock { FrameUniforms frame; };
#define SKY_EITHER  // (the scene's kind of sky: SKY_CUBE)
layout(constant_id = 0) const bool SKY_CUBE = false;
#include "lib/camera.glsl"
#include "lib/sky.glsl"
layout(set = 0, binding = BINDING_HDR, rgba16f) uniform writeonly image2D hdrOut;
layout(set = 0, binding = BINDING_REFLECTION, rgba16f) uniform writeonly image2D reflectionOut;

void main() {
  ivec2 px = ivec2(gl_FragCoord.xy);  // this pass's pixel; the ray is its output pixel's
  vec3 dir = normalize(pixelRay(vec2(outputPixel(px))));
  imageStore(hdrOut, px, vec4(skyColor(dir), 1.0));
  imageStore(reflectionOut, px, vec4(0.0));
}
