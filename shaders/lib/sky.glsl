#ifndef HYBRID_SKY_GLSL
#define HYBRID_SKY_GLSL
#if defined(SKY_CUBEMAP) || defined(SKY_EITHER)
layout(set = 0, binding = BINDING_SKY) uniform samplerCube skyCube;
vec3 skyCubeColor(vec3 d) { return texture(skyCube, d).rgb * frame.skyHorizon.w; }
#endif
vec3 skyGradient(vec3 d) {
  float y = d.y;
  vec3 up = mix(frame.skyHorizon.rgb, frame.skyZenith.rgb, pow(clamp(y, 0.0, 1.0), 0.5));
  vec3 down = mix(frame.skyHorizon.rgb, frame.skyGround.rgb, pow(clamp(-y, 0.0, 1.0), 0.4));
  return (y >= 0.0 ? up : down) * frame.skyHorizon.w;
}
// Sky radiance in direction d: a zenith-horizon-ground gradient, or the cubemap; in the static
// shaders (SKY_EITHER, compiled once for every scene) whichever their specialization constant
// SKY_CUBE names, declared before this file. (A select on the frame's uniform, as it was, ran both:
// llvmpipe filtered the cubemap at every sky pixel of a gradient sky.)
vec3 skyColor(vec3 d) {
#if defined(SKY_CUBEMAP)
  return skyCubeColor(d);
#elif defined(SKY_EITHER)
  return SKY_CUBE ? skyCubeColor(d) : skyGradient(d);
#else
  return skyGradient(d);
#endif
}
#endif
