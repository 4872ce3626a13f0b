#version 460
#extension GL_GOOGLE_include_directive : require
// Depth prepass fragments: only alpha-masked materials need one (the cutoff decides coverage).
#include "shared/bindings.h"
layout(set = 0, binding = MESH_BINDING_MATERIAL, std140) uniform MaterialBlock { GpuMaterial material; };
layout(set = 0, binding = MESH_BINDING_BASE_COLOR) uniform sampler2D baseColorTex;
layout(location = 0) in vec2 inUV0;
layout(location = 1) in vec2 inUV1;

void main() {
  if (int(material.options.y) != ALPHA_MASK) return;  // (blended surfaces are not drawn here)
  vec2 uv = material.texCoords.x > 0.5 ? inUV1 : inUV0;
  vec2 t = vec2(dot(material.uvTransform[0].xyz, vec3(uv, 1.0)), dot(material.uvTransform[1].xyz, vec3(uv, 1.0)));
  if (texture(baseColorTex, t).a * material.baseColor.a < material.emissive.a) discard;
}
