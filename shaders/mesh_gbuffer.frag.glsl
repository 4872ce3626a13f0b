#version 460
#extension GL_GOOGLE_include_directive : require
// Mesh G-buffer pass: the glTF metallic-roughness material into the same G-buffer the SDF pass
// writes, so one lighting pass shades both. Depth test EQUAL against the prepass.
#include "shared/bindings.h"
layout(set = 0, binding = MESH_BINDING_MATERIAL, std140) uniform MaterialBlock { GpuMaterial material; };
layout(set = 0, binding = MESH_BINDING_BASE_COLOR) uniform sampler2D baseColorTex;
layout(set = 0, binding = MESH_BINDING_METAL_ROUGH) uniform sampler2D metalRoughTex;
layout(set = 0, binding = MESH_BINDING_NORMAL) uniform sampler2D normalTex;
layout(set = 0, binding = MESH_BINDING_OCCLUSION) uniform sampler2D occlusionTex;
layout(set = 0, binding = MESH_BINDING_EMISSIVE) uniform sampler2D emissiveTex;
layout(location = 0) in vec3 inNormal;
layout(location = 1) in vec4 inTangent;
layout(location = 2) in vec2 inUV0;
layout(location = 3) in vec2 inUV1;
layout(location = 4) in vec4 inColor;
layout(location = 0) out vec4 outAlbedo;
layout(location = 1) out vec4 outNormal;
layout(location = 2) out vec4 outEmissive;
layout(location = 3) out vec4 outAux;
layout(location = 4) out float outRasterDepth;

vec2 uvFor(int k, float set) {
  vec2 uv = set > 0.5 ? inUV1 : inUV0;
  return vec2(dot(material.uvTransform[2 * k].xyz, vec3(uv, 1.0)), dot(material.uvTransform[2 * k + 1].xyz, vec3(uv, 1.0)));
}

void main() {
  vec4 base = texture(baseColorTex, uvFor(0, material.texCoords.x)) * material.baseColor * inColor;
  int alphaMode = int(material.options.y);
  if (alphaMode == ALPHA_MASK && base.a < material.emissive.a) discard;  // (blended surfaces: the forward pass)
  vec4 mr = texture(metalRoughTex, uvFor(1, material.texCoords.y));
  float metallic = clamp(material.factors.x * mr.b, 0.0, 1.0);
  float roughness = clamp(material.factors.y * mr.g, 0.0, 1.0);
  vec3 n = normalize(inNormal);
  if (!gl_FrontFacing) n = -n;  // double-sided: the back face's own normal
  if (dot(inTangent.xyz, inTangent.xyz) > 1e-12) {
    vec3 t = normalize(inTangent.xyz - n * dot(n, inTangent.xyz));
    vec3 b = cross(n, t) * (inTangent.w < 0.0 ? -1.0 : 1.0);
    vec3 tn = texture(normalTex, uvFor(2, material.texCoords.z)).xyz * 2.0 - 1.0;
    tn.xy *= material.factors.z;
    n = normalize(mat3(t, b, n) * tn);
  }
  float occlusion = mix(1.0, texture(occlusionTex, uvFor(3, material.texCoords.w)).r, material.factors.w);
  vec3 emissive = texture(emissiveTex, uvFor(4, material.options.x)).rgb * material.emissive.rgb;
  outAlbedo = vec4(base.rgb, metallic);
  outNormal = vec4(n, roughness);
  outEmissive = vec4(emissive, occlusion);
  outAux = vec4(LAYER_MESH, 0.0, 0.0, 0.0);
  outRasterDepth = gl_FragCoord.z;
}
