#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_ballot : require
// Splat mode, before a sampling that keeps part of the last one (after an edit or a camera move):
// the points of the cells it keeps (lib/splat_keep.glsl) stay in their slots; the others' slots
// are emptied (a radius of 0, which the splat skips) and listed with the slots already empty, for
// the sampler to fill first. (It copied the kept points into the other half of the buffers, three
// vec4 read and three written a point: on an orbit of the default scene at 640x360, a degree a
// frame, 0.56 M points kept a sampling, the sampler took 46 ms a frame with the copy and 36 without,
// the medians of six alternated runs; the splat's time the same, 6.8 and 6.3 ms.)
#include "shared/bindings.h"
layout(set = 0, binding = BINDING_FRAME, std140) uniform FrameBlock { FrameUniforms frame; };
layout(local_size_x = SPLAT_POINT_GROUP) in;
layout(std430, set = 0, binding = BINDING_SPLAT_COUNTERS) buffer Counters { SplatCounters counters; };
layout(set = 0, binding = BINDING_SPLAT_KEEP, std140) uniform KeepBlock { SplatKeepParams keep; };
#include "lib/splat_keep.glsl"
layout(std430, set = 0, binding = BINDING_SPLAT_POINTS) buffer Points { vec4 points[]; };
layout(std430, set = 0, binding = BINDING_SPLAT_POINT_CELLS) buffer PointCells { vec4 pointCells[]; };
layout(std430, set = 0, binding = BINDING_SPLAT_FREE_SLOTS) buffer FreeSlots { uint freeSlots[]; };

void main() {
  uint i = gl_GlobalInvocationID.x;
  bool slot = i < counters.previousPoints;  // (at most splat.budget)
  vec4 cell = slot ? pointCells[i] : vec4(0.0);
  bool point = cell.w > 0.0;  // (an empty slot's cell has size 0)
  bool free = slot && !(point && splatCellKept(cell.xyz, cell.w));
  // One atomic per subgroup for the places of its free slots in the list (on llvmpipe an atomic
  // per point was most of this pass).
  uvec4 ballot = subgroupBallot(free);
  uint first = 0u;
  if (subgroupElect()) first = atomicAdd(counters.freeSlots, subgroupBallotBitCount(ballot));
  first = subgroupBroadcastFirst(first);
  if (!free) return;
  freeSlots[first + subgroupBallotExclusiveBitCount(ballot)] = i;
  if (point) {
    pointCells[i].w = 0.0;
    points[2 * i].w = 0.0;
  }
}
