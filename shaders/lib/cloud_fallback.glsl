// The clouds' composite's list of pixels that march their own rays (clouds_fallback.comp.glsl):
// the indirect dispatch's group counts, then the count and the pixels (x | y << 16).
#ifndef HYBRID_CLOUD_FALLBACK_GLSL
#define HYBRID_CLOUD_FALLBACK_GLSL
layout(set = 0, binding = BINDING_CLOUD_FALLBACK, std430) buffer Fallback {
  uvec3 groups;  // (reset to 0, 1, 1 each frame)
  uint count;
  uint pixels[];
} fallback;
#endif
