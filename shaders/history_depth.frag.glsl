#version 460
#extension GL_GOOGLE_include_directive : require
// Below render scale 1, before blended meshes: the output's depth buffer from the temporal pass's
// geometry, so that SDF surfaces in front of a blended mesh hide it (the buffer held the meshes
// only: the SDF pass drew the sampled grid's).
#include "shared/bindings.h"
layout(set = 0, binding = BINDING_FRAME, std140) uniform FrameBlock { FrameUniforms frame; };
layout(set = 0, binding = BINDING_HISTORY_GEOMETRY) uniform usampler2D geometry;  // lib/packing.glsl

void main() {
  uvec4 g = texelFetch(geometry, ivec2(gl_FragCoord.xy), 0);
  float z = uintBitsToFloat(g.x);
  float n = frame.cameraUp.w, f = frame.cameraForward.w;
  // Reversed Z of view depth z: the inverse of linearDepth (lib/camera.glsl); the sky is the far plane.
  gl_FragDepth = float(g.y) == LAYER_SKY || !(z < 1e30) ? 0.0 : clamp((n * f / z - n) / (f - n), 0.0, 1.0);
}
