#ifndef HYBRID_SKY_GLSL
#define HYBRID_SKY_GLSL
#ifdef SKY_CUBEMAP
layout(set = 0, binding = BINDING_SKY) uniform samplerCube skyCube;
vec3 skyCubeColor(vec3 d) { return texture(skyCube, d).rgb * frame.skyHorizon.w; }
#endif
// Sky radiance in direction d: a zenith-horizon-ground gradient, or the cubemap.
vec3 skyGradient(vec3 d) {
  float y = d.y;
  vec3 up = mix(frame.skyHorizon.rgb, frame.skyZenith.rgb, pow(clamp(y, 0.0, 1.0), 0.5));
  vec3 down = mix(frame.skyHorizon.rgb, frame.skyGround.rgb, pow(clamp(-y, 0.0, 1.0), 0.4));
  return (y >= 0.0 ? up : down) * frame.skyHorizon.w;
}
vec3 skyColor(vec3 d) {
#ifdef SKY_CUBEMAP
  return skyCubeColor(d);
#else
  return skyGradient(d);
#endif
}
#endif
