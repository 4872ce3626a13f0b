#version 460
#extension GL_GOOGLE_include_directive : require
// Blended (alpha mode BLEND) mesh surfaces: drawn after the deferred passes, back to front, lit
// forward with the same BRDF (direct light and sky, no shadow rays), over the lit image.
#include "shared/bindings.h"
layout(set = 0, binding = MESH_BINDING_FRAME, std140) uniform FrameBlock { FrameUniforms frame; };
layout(set = 0, binding = MESH_BINDING_MATERIAL, std140) uniform MaterialBlock { GpuMaterial material; };
layout(set = 0, binding = MESH_BINDING_BASE_COLOR) uniform sampler2D baseColorTex;
layout(set = 0, binding = MESH_BINDING_METAL_ROUGH) uniform sampler2D metalRoughTex;
layout(set = 0, binding = MESH_BINDING_NORMAL) uniform sampler2D normalTex;
layout(set = 0, binding = MESH_BINDING_OCCLUSION) uniform sampler2D occlusionTex;
layout(set = 0, binding = MESH_BINDING_EMISSIVE) uniform sampler2D emissiveTex;
#include "lib/brdf.glsl"
#include "lib/sky.glsl"
layout(location = 0) in vec3 inNormal;
layout(location = 1) in vec4 inTangent;
layout(location = 2) in vec2 inUV0;
layout(location = 3) in vec2 inUV1;
layout(location = 4) in vec4 inColor;
layout(location = 5) in vec3 inRelPosition;
layout(location = 0) out vec4 outColor;

vec2 uvFor(int k, float set) {
  vec2 uv = set > 0.5 ? inUV1 : inUV0;
  return vec2(dot(material.uvTransform[2 * k].xyz, vec3(uv, 1.0)), dot(material.uvTransform[2 * k + 1].xyz, vec3(uv, 1.0)));
}

void main() {
  vec4 base = texture(baseColorTex, uvFor(0, material.texCoords.x)) * material.baseColor * inColor;
  vec4 mr = texture(metalRoughTex, uvFor(1, material.texCoords.y));
  float metallic = clamp(material.factors.x * mr.b, 0.0, 1.0);
  float roughness = clamp(material.factors.y * mr.g, 0.0, 1.0);
  vec3 n = normalize(inNormal);
  if (!gl_FrontFacing) n = -n;
  vec3 v = normalize(-inRelPosition);
  vec3 p = frame.cameraPosition.xyz + inRelPosition;
  vec3 color = vec3(0.0);
  for (int i = 0; i < int(frame.skyGround.w); ++i) {
    GpuLight light = frame.lights[i];
    vec3 l, radiance = light.colorRadius.rgb;
    if (light.positionOrDirection.w == LIGHT_DIRECTIONAL) {
      l = -light.positionOrDirection.xyz;
    } else {
      vec3 toLight = light.positionOrDirection.xyz - p;
      l = normalize(toLight);
      radiance /= max(dot(toLight, toLight), 1e-4);
    }
    color += ggx(n, v, l, base.rgb, metallic, roughness) * radiance;
  }
  float occlusion = mix(1.0, texture(occlusionTex, uvFor(3, material.texCoords.w)).r, material.factors.w);
  color += base.rgb * (1.0 - metallic) * skyColor(n) * frame.ambientOcclusion.z * occlusion;
  color += fresnelSchlick(mix(vec3(0.04), base.rgb, metallic), max(dot(n, v), 0.0)) * skyColor(reflect(-v, n)) * occlusion;
  color += texture(emissiveTex, uvFor(4, material.options.x)).rgb * material.emissive.rgb;
  outColor = vec4(color * base.a, base.a);  // premultiplied: blend ONE, ONE_MINUS_SRC_ALPHA
}
