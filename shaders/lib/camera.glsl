// Pixel rays and depth, as DESIGN.md defines them.
#ifndef HYBRID_CAMERA_GLSL
#define HYBRID_CAMERA_GLSL

// World direction through pixel centre `pixel` (x right, row 0 at the top), with unit forward part.
vec3 pixelRay(vec2 pixel) {
  vec2 ndc = (pixel + 0.5) * frame.resolution.zw * 2.0 - 1.0;
  float t = frame.cameraPosition.w;
  return ndc.x * frame.cameraRight.w * t * frame.cameraRight.xyz - ndc.y * t * frame.cameraUp.xyz +
         frame.cameraForward.xyz;
}

// The output pixel that pass pixel `p` shades: itself at render scale 1, else one of a
// stride x stride block at this frame's phase.
ivec2 outputPixel(ivec2 p) { return p * int(frame.sampling.x) + ivec2(frame.sampling.yz); }

// Linear view depth (along -Z) from reversed-Z depth d: nf / (d (f - n) + n).
float linearDepth(float d) {
  float n = frame.cameraUp.w, f = frame.cameraForward.w;
  return n * f / (d * (f - n) + n);
}

// Its inverse: the reversed-Z depth of view depth z (INF or beyond the far plane: 0, the sky's).
float reversedDepth(float z) {
  float n = frame.cameraUp.w, f = frame.cameraForward.w;
  return z < 1e30 ? clamp((n * f / z - n) / (f - n), 0.0, 1.0) : 0.0;
}
#endif
