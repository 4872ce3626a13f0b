#version 460
#extension GL_GOOGLE_include_directive : require
// Depth prepass: positions only, reversed Z.
#include "shared/bindings.h"
layout(set = 0, binding = MESH_BINDING_FRAME, std140) uniform FrameBlock { FrameUniforms frame; };
#include "mesh_common.glsl"
layout(location = 3) in vec2 inUV0;
layout(location = 4) in vec2 inUV1;
layout(location = 0) out vec2 outUV0;
layout(location = 1) out vec2 outUV1;

void main() {
  gl_Position = meshClipPosition();
  outUV0 = inUV0;
  outUV1 = inUV1;
}
