// The clouds passes' push constants (shaders/clouds*.comp.glsl).
#ifndef HYBRID_CLOUD_DISPATCH_GLSL
#define HYBRID_CLOUD_DISPATCH_GLSL
// One dispatch over the pixels the volumes' boxes cover on screen (render/clouds_pass.cpp).
layout(push_constant) uniform CloudDispatch {
  ivec4 rect;      // first pixel, size (of the pass's image: the output, or the clouds' grid)
  ivec4 which;     // y: output pixels per grid pixel along each axis; z: the frame (the steps' jitter);
                   // w: 1 when the last frame's grid may be reused (the camera only turned)
  ivec4 previous;  // the last frame's grid rectangle (first, size): where its grid is this frame's history
} dispatch;
#endif
