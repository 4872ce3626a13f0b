#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_ballot : require
// Splat mode, before a sampling that keeps part of the last one, when a quarter of the slots up to
// the last one used are empty: the points past the new end (the points in use) moved into the
// empty slots below it, so that the splat reads no more slots than there are points. Two
// dispatches: LIST_HOLES lists the empty slots below the new end (of those the last sampling left
// empty: the free list's entries past the ones it filled), then each point past the end takes one.
// There are as many of those points as of those holes. (It was a sampling afresh: on the game's
// course, the camera following the marble, one frame in ten, 180-430 ms where a sampling that
// keeps takes 20-50.) The holes are listed in the sampler's cells' room, unused between samplings.
#include "shared/bindings.h"
layout(local_size_x = SPLAT_POINT_GROUP) in;
layout(constant_id = 0) const bool LIST_HOLES = true;
layout(std430, set = 0, binding = BINDING_SPLAT_COUNTERS) buffer Counters { SplatCounters counters; };
layout(std430, set = 0, binding = BINDING_SPLAT_POINTS) buffer Points { vec4 points[]; };
layout(std430, set = 0, binding = BINDING_SPLAT_POINT_CELLS) buffer PointCells { vec4 pointCells[]; };
layout(std430, set = 0, binding = BINDING_SPLAT_FREE_SLOTS) readonly buffer FreeSlots { uint freeSlots[]; };
layout(std430, set = 0, binding = BINDING_SPLAT_CELLS) buffer Holes { uint holes[]; };

void main() {
  uint i = gl_GlobalInvocationID.x;
  uint empty = counters.freeSlots > counters.placed ? counters.freeSlots - counters.placed : 0u;
  uint end = counters.points - empty;  // (every slot below is a point's once compacted)
  if (LIST_HOLES) {
    uint slot = i < empty ? freeSlots[counters.placed + i] : end;
    bool hole = slot < end;
    // (One atomic per subgroup, as the keep pass's list.)
    uvec4 ballot = subgroupBallot(hole);
    uint first = 0u;
    if (subgroupElect()) first = atomicAdd(counters.holes, subgroupBallotBitCount(ballot));
    first = subgroupBroadcastFirst(first);
    if (hole) holes[first + subgroupBallotExclusiveBitCount(ballot)] = slot;
  } else {
    uint from = end + i;
    bool point = from < counters.points && pointCells[from].w > 0.0;  // (an empty slot's cell has size 0)
    uvec4 ballot = subgroupBallot(point);
    uint first = 0u;
    if (subgroupElect()) first = atomicAdd(counters.moved, subgroupBallotBitCount(ballot));
    first = subgroupBroadcastFirst(first);
    if (!point) return;
    uint to = holes[first + subgroupBallotExclusiveBitCount(ballot)];
    pointCells[to] = pointCells[from];
    points[2 * to] = points[2 * from];
    points[2 * to + 1] = points[2 * from + 1];
  }
}
