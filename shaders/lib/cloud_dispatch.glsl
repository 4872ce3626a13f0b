// The clouds passes' push constants (shaders/clouds*.comp.glsl).
#ifndef HYBRID_CLOUD_DISPATCH_GLSL
#define HYBRID_CLOUD_DISPATCH_GLSL
// One dispatch per volume, over the pixels its box covers on screen (render/clouds_pass.cpp),
// farthest volume first: each composites over what is behind it.
layout(push_constant) uniform CloudDispatch {
  ivec4 rect;   // first pixel, size (of the pass's image: the output, or the clouds' grid)
  ivec4 which;  // x: the volume, y: output pixels per grid pixel along each axis
} dispatch;
#endif
