#version 460
#extension GL_GOOGLE_include_directive : require
// Splat mode, before an edit's resampling: the points of the cells it will not read again are
// copied from the last half of the points into the next, where the sampler adds the rest (the
// sampler counts from the copied points). A full sampling does not run this.
#include "shared/bindings.h"
#include "lib/splat_dirty.glsl"
layout(local_size_x = SPLAT_GROUP) in;
layout(push_constant) uniform Keep {
  int from, to;  // the two halves' first points
  int budget, pad;
  vec4 boxMin, boxMax;  // what the edit touched
} pc;
layout(std430, set = 0, binding = BINDING_SPLAT_COUNTERS) buffer Counters { SplatCounters counters; };
layout(std430, set = 0, binding = BINDING_SPLAT_POINTS) buffer Points { vec4 points[]; };
layout(std430, set = 0, binding = BINDING_SPLAT_POINT_CELLS) buffer PointCells { vec4 pointCells[]; };

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= min(counters.previousPoints, uint(pc.budget))) return;
  vec4 cell = pointCells[pc.from + int(i)];
  if (splatCellDirty(cell.xyz, cell.w, pc.boxMin.xyz, pc.boxMax.xyz)) return;
  uint k = atomicAdd(counters.points, 1u);  // (the kept fit: they were fewer than the budget)
  atomicAdd(counters.keptPoints, 1u);
  int a = 2 * (pc.from + int(i)), b = 2 * (pc.to + int(k));
  points[b] = points[a];
  points[b + 1] = points[a + 1];
  pointCells[pc.to + int(k)] = cell;
}
