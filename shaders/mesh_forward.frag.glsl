#version 460
#extension GL_GOOGLE_include_directive : require
// Blended (alpha mode BLEND) mesh surfaces: drawn after the deferred passes, back to front, lit
// forward with the same BRDF (direct light and the gradient sky, no shadow rays), over the lit image.
#include "shared/bindings.h"
layout(set = 0, binding = MESH_BINDING_FRAME, std140) uniform FrameBlock { FrameUniforms frame; };
#include "mesh_material.glsl"
#include "lib/brdf.glsl"
#include "lib/sky.glsl"
layout(location = 5) in vec3 inRelPosition;
layout(location = 0) out vec4 outColor;

void main() {
  Surface s = surface();
  vec3 n = s.normal, v = normalize(-inRelPosition);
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
    color += ggx(n, v, l, s.base.rgb, s.metallic, s.roughness) * radiance;
  }
  color += s.base.rgb * (1.0 - s.metallic) * skyColor(n) * frame.ambientOcclusion.z * s.occlusion;
  color += fresnelSchlick(mix(vec3(0.04), s.base.rgb, s.metallic), max(dot(n, v), 0.0)) * skyColor(reflect(-v, n)) * s.occlusion;
  color = unlit(s) ? s.base.rgb + s.emissive : color + s.emissive;
  outColor = vec4(color * s.base.a, s.base.a);  // premultiplied: blend ONE, ONE_MINUS_SRC_ALPHA
}
