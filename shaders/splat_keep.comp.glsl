#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_ballot : require
// Splat mode, before a sampling that keeps part of the last one (after an edit or a camera move):
// the points of the cells it keeps (lib/splat_keep.glsl) are copied from the last half of the
// points into the next, where the sampler adds the rest (counting from the copied points).
#include "shared/bindings.h"
layout(set = 0, binding = BINDING_FRAME, std140) uniform FrameBlock { FrameUniforms frame; };
layout(local_size_x = SPLAT_POINT_GROUP) in;
layout(push_constant) uniform Keep {
  int from, to;  // the two halves' first points
  int budget;
} pc;
layout(std430, set = 0, binding = BINDING_SPLAT_COUNTERS) buffer Counters { SplatCounters counters; };
layout(set = 0, binding = BINDING_SPLAT_KEEP, std140) uniform KeepBlock { SplatKeepParams keep; };
#include "lib/splat_keep.glsl"
layout(std430, set = 0, binding = BINDING_SPLAT_POINTS) buffer Points { vec4 points[]; };
layout(std430, set = 0, binding = BINDING_SPLAT_POINT_CELLS) buffer PointCells { vec4 pointCells[]; };

void main() {
  uint i = gl_GlobalInvocationID.x;
  vec4 cell = vec4(0.0);
  bool kept = i < min(counters.previousPoints, uint(pc.budget));
  if (kept) {
    cell = pointCells[pc.from + int(i)];
    kept = splatCellKept(cell.xyz, cell.w);
  }
  // One atomic per subgroup for the places of its kept points (on llvmpipe the atomics, one per
  // point, were most of this pass). (The kept fit: they were fewer than the budget.)
  uvec4 ballot = subgroupBallot(kept);
  uint first = 0u;
  if (subgroupElect()) first = atomicAdd(counters.points, subgroupBallotBitCount(ballot));
  first = subgroupBroadcastFirst(first);
  if (!kept) return;
  uint k = first + subgroupBallotExclusiveBitCount(ballot);
  int a = 2 * (pc.from + int(i)), b = 2 * (pc.to + int(k));
  points[b] = points[a];
  points[b + 1] = points[a + 1];
  pointCells[pc.to + int(k)] = cell;
}
