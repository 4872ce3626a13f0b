#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_int64 : require
#extension GL_EXT_shader_atomic_int64 : require
// Splat mode's splat: each point into the pixel its centre falls in, kept with 64-bit atomicMin of
// (its centre's view depth bits, point index), so that the nearest point wins whatever order they
// come in; the SDF pass then meets the pixel's ray with the winner's tangent plane. (Keyed by that
// plane's depth at the pixel's ray, as it was, an oblique point's plane could win over the surface
// in front of it at creases and CSG cuts, and the splat read the normal and met the plane for every
// point: against march, csg.json 35.7 -> 36.6 dB, the default scene 34.1 -> 35.0 dB and 0.26 ->
// 0.15 mm mean depth error; the splat 3.1 -> 2.55 ms for 600,198 points.)
// depth-tested against the raster depth (the composite of DESIGN.md, per output pixel) where the
// scene has meshes (BEHIND_MESHES: elsewhere the raster depth is empty, and its read a fifth of
// the splat's time; a point behind a mesh would lose the composite later all the same). The
// points' discs reach past their pixel: the SDF pass (SPLAT_MODE) gathers each pixel's and its
// neighbours' and keeps the nearest disc its ray meets (one atomic per point, not one per covered
// pixel: on llvmpipe an atomic and its loop were most of the splat's cost).
#include "shared/bindings.h"
layout(set = 0, binding = BINDING_FRAME, std140) uniform FrameBlock { FrameUniforms frame; };
#include "lib/camera.glsl"
#include "lib/splat.glsl"
layout(local_size_x = SPLAT_POINT_GROUP) in;
layout(constant_id = 0) const bool BEHIND_MESHES = true;
layout(set = 0, binding = BINDING_RASTER_DEPTH) uniform sampler2D rasterDepth;
layout(std430, set = 0, binding = BINDING_SPLAT_COUNTERS) readonly buffer Counters { SplatCounters counters; };
// (The points as a texel buffer: gathered, where a storage buffer is read lane by lane on llvmpipe.)
layout(set = 0, binding = BINDING_SPLAT_POINTS) uniform samplerBuffer points;
layout(std430, set = 0, binding = BINDING_SPLAT_VISIBILITY) buffer Visibility { uint64_t visibility[]; };
layout(push_constant) uniform Splat { int budget; } pc;

// Straight-line code to one atomic under one condition: on llvmpipe the early returns this had (past
// the count, behind the eye, off the screen, behind a mesh) made it 4.9 ms for the default scene's
// 600,198 points, and this took 3.0-3.4. (An invocation past the count reads the first point, and
// splats nothing; so does an empty slot, whose radius is 0.)
void main() {
  uint i = gl_GlobalInvocationID.x;
  bool splats = i < min(counters.points, uint(pc.budget));
  i = splats ? i : 0u;
  vec4 pr = texelFetch(points, 2 * int(i));
  splats = splats && pr.w > 0.0;
  vec3 q = pr.xyz - frame.cameraPosition.xyz;
  float z = dot(q, frame.cameraForward.xyz);
  vec4 clip = frame.viewProjRel * vec4(q, 1.0);
  ivec2 px = ivec2(floor((clip.xy / clip.w * 0.5 + 0.5) * frame.resolution.xy));
  ivec2 size = ivec2(frame.resolution.xy);
  splats = splats && z > frame.cameraUp.w && all(greaterThanEqual(px, ivec2(0))) && all(lessThan(px, size));
  if (BEHIND_MESHES) splats = splats && reversedDepth(z) >= texelFetch(rasterDepth, clamp(px, ivec2(0), size - 1), 0).r;
  // (Points equally near are ordered by their positions' hash in the depth's 8 lowest bits, 1.5e-5
  // of it: not by their numbers, which vary from run to run. The sampler put the hash in the
  // radius's lowest bits: computed here, it was 6 % of this pass, 5.96 against 5.63 ms, the medians
  // of ten alternated runs. Two points an invocation instead of one: 5.53 against 5.12 ms.)
  uint bits = (floatBitsToUint(z) & 0xffffff00u) | (floatBitsToUint(pr.w) & 0xffu);
  if (splats) atomicMin(visibility[px.y * size.x + px.x], (uint64_t(bits) << 32) | uint64_t(i));
}
