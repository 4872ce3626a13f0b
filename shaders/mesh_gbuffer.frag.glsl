#version 460
#extension GL_GOOGLE_include_directive : require
// Mesh G-buffer pass: the glTF metallic-roughness material into the same G-buffer the SDF pass
// writes, so one lighting pass shades both. Depth test EQUAL against the prepass.
#include "shared/bindings.h"
#include "mesh_material.glsl"
layout(location = 0) out vec4 outAlbedo;
layout(location = 1) out vec4 outNormal;
layout(location = 2) out vec4 outEmissive;
layout(location = 3) out vec4 outAux;
layout(location = 4) out float outRasterDepth;
layout(location = 6) flat in float inObject;

void main() {
  Surface s = surface();
  if (int(material.options.y) == ALPHA_MASK && s.base.a < material.emissive.a) discard;  // (blended: the forward pass)
  // (Unlit: no albedo and a zero normal, which the lighting pass takes as the mark, and the colour
  // as emission.)
  bool noLight = unlit(s);
  outAlbedo = noLight ? vec4(0.0) : vec4(s.base.rgb, s.metallic);
  outNormal = vec4(s.normal, s.roughness);
  outEmissive = noLight ? vec4(s.base.rgb + s.emissive, 1.0) : vec4(s.emissive, s.occlusion);
  outAux = vec4(LAYER_MESH, 0.0, 0.0, inObject);
  outRasterDepth = gl_FragCoord.z;
}
