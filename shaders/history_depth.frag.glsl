#version 460
#extension GL_GOOGLE_include_directive : require
// Below render scale 1, before blended meshes: the output's depth buffer from the temporal pass's
// geometry, so that SDF surfaces in front of a blended mesh hide it (the buffer held the meshes
// only: the SDF pass drew the sampled grid's).
#include "shared/bindings.h"
layout(set = 0, binding = BINDING_FRAME, std140) uniform FrameBlock { FrameUniforms frame; };
layout(set = 0, binding = BINDING_HISTORY_GEOMETRY) uniform usampler2D geometry;  // lib/packing.glsl
#include "lib/camera.glsl"
#include "lib/packing.glsl"

void main() {
  uvec2 g = texelFetch(geometry, ivec2(gl_FragCoord.xy), 0).xy;
  gl_FragDepth = geometryLayer(g) == LAYER_SKY ? 0.0 : reversedDepth(geometryDepth(g));  // (the sky: the far plane)
}
