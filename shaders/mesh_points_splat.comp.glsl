#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_ARB_gpu_shader_int64 : require
#extension GL_EXT_shader_atomic_int64 : require
// glTF point clouds, the splat (render/mesh_points.h): each point into the pixel its centre falls
// in, kept with 64-bit atomicMin of (view depth bits, point) so that the nearest wins whatever the
// order, depth-tested against the triangle meshes' raster depth (the composite of DESIGN.md). The
// mesh points pass then resolves each pixel from its own and its neighbours' points.
#include "shared/bindings.h"
layout(set = 0, binding = BINDING_FRAME, std140) uniform FrameBlock { FrameUniforms frame; };
#include "lib/camera.glsl"
#include "lib/splat.glsl"
layout(local_size_x = SPLAT_GROUP) in;
layout(set = 0, binding = BINDING_RASTER_DEPTH) uniform sampler2D rasterDepth;
layout(set = 0, binding = BINDING_MESH_POINTS) uniform samplerBuffer records;
layout(std430, set = 0, binding = BINDING_MESH_POINT_VISIBILITY) buffer Visibility { uint64_t visibility[]; };
layout(push_constant) uniform Points { int count; } pc;

// (Straight-line code to one atomic under one condition: on llvmpipe, early returns before an
// atomic made shaders/splat.comp.glsl half again slower.)
void main() {
  int i = int(gl_GlobalInvocationID.x);
  bool splats = i < pc.count;
  i = splats ? i : 0;  // (the first point, in range; it splats nothing)
  vec3 p = texelFetch(records, 4 * i).xyz, q = p - frame.cameraPosition.xyz;
  float z = dot(q, frame.cameraForward.xyz);
  vec4 clip = frame.viewProjRel * vec4(q, 1.0);
  ivec2 px = ivec2(floor((clip.xy / clip.w * 0.5 + 0.5) * frame.resolution.xy));
  ivec2 size = ivec2(frame.resolution.xy);
  splats = splats && z > frame.cameraUp.w && z < frame.cameraForward.w && all(greaterThanEqual(px, ivec2(0))) &&
           all(lessThan(px, size));
  splats = splats && reversedDepth(z) >= texelFetch(rasterDepth, clamp(px, ivec2(0), size - 1), 0).r;  // (not behind a mesh)
  // (Points equally near are ordered by their positions' hash, as splat mode's are.)
  uint bits = (floatBitsToUint(z) & 0xffffff00u) | (splatSeed(p) & 0xffu);
  if (splats) atomicMin(visibility[px.y * size.x + px.x], (uint64_t(bits) << 32) | uint64_t(i));
}
