#version 460
#extension GL_GOOGLE_include_directive : require
// Mesh G-buffer pass, vertex stage.
#include "shared/bindings.h"
layout(set = 0, binding = MESH_BINDING_FRAME, std140) uniform FrameBlock { FrameUniforms frame; };
#include "mesh_common.glsl"
layout(location = 1) in vec3 inNormal;
layout(location = 2) in vec4 inTangent;
layout(location = 3) in vec2 inUV0;
layout(location = 4) in vec2 inUV1;
layout(location = 5) in vec4 inColor;
layout(location = 0) out vec3 outNormal;
layout(location = 1) out vec4 outTangent;
layout(location = 2) out vec2 outUV0;
layout(location = 3) out vec2 outUV1;
layout(location = 4) out vec4 outColor;
layout(location = 5) out vec3 outRelPosition;  // camera-relative world position (the forward pass)
layout(location = 6) flat out float outObject;   // the instance's object (per-object motion)

void main() {
  gl_Position = meshClipPosition();
  outNormal = mat3(draw.normalMatrix) * inNormal;
  outTangent = vec4(mat3(draw.world) * inTangent.xyz, inTangent.w);
  outUV0 = inUV0;
  outUV1 = inUV1;
  outColor = inColor;
  outRelPosition = (draw.world * vec4(inPosition, 1.0)).xyz;
  outObject = draw.normalMatrix[3][3];
}
