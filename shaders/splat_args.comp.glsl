#version 460
#extension GL_GOOGLE_include_directive : require
// Splat mode, between two of the sampler's levels: the list this level read is emptied for the
// level after next, and the next level's dispatch, the leaves' and the splat's sized from the counts:
// the splat reads the slots up to the last one used (the free ones are filled first).
#include "shared/bindings.h"
layout(local_size_x = 1) in;
layout(push_constant) uniform Args { int level, budget; } pc;
layout(std430, set = 0, binding = BINDING_SPLAT_COUNTERS) buffer Counters { SplatCounters counters; };

void main() {
  int consumed = pc.level & 1;
  counters.cells[consumed] = 0u;
  counters.sampleDispatch = uvec4((counters.cells[1 - consumed] + uint(SPLAT_GROUP) - 1u) / uint(SPLAT_GROUP), 1u, 1u, 0u);
  counters.leafDispatch = uvec4((min(counters.leaves, uint(pc.budget)) + uint(SPLAT_GROUP) - 1u) / uint(SPLAT_GROUP), 1u, 1u, 0u);
  uint pastFree = counters.placed > counters.freeSlots ? counters.placed - counters.freeSlots : 0u;
  counters.points = min(counters.previousPoints + pastFree, uint(pc.budget));
  counters.keptPoints = counters.previousPoints - counters.freeSlots;
  counters.splatDispatch = uvec4((counters.points + uint(SPLAT_POINT_GROUP) - 1u) / uint(SPLAT_POINT_GROUP), 1u, 1u, 0u);
}
