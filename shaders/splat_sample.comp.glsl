// Splat mode's sampler, one level of a subdivision per dispatch (render/splat_pass.cpp runs the
// levels): each cell of this level that lies in the view and that the surface can cross
// (|map(centre)| within its half diagonal, the Lipschitz bound) is either fine enough, its size at
// most splat.lod pixels at its distance (level of detail by distance), and becomes a leaf; or it is
// split into eight for the next level. After the last level, one dispatch over the leaves (level
// -1) moves each onto the surface by Newton steps along the gradient and makes it a point. (In the
// levels' dispatches about one cell in eight read was a leaf, and llvmpipe's 8-wide groups ran the
// Newton steps' map calls in nearly every group; over the dense list of leaves, no lane idles.)
// Its decisions are taken from the reference eye of the cell's distance (lib/splat_keep.glsl), so
// that after a camera move or an edit most cells decide as before: those are kept (their points
// stay in their slots: splat_keep.comp.glsl), and the sampler reads only the others.
// The scene header (bindings, P[], map(), mapSurface()) is prepended at run time.
#include "lib/camera.glsl"
#include "lib/march.glsl"

layout(local_size_x = SPLAT_GROUP) in;
// One atomic per subgroup for what its active invocations add, each given its place (on llvmpipe
// an atomic per cell and per point was much of the sampler's cost).
#define SUBGROUP_ADD(counter, amount, place)                                   \
  {                                                                            \
    uint total_ = subgroupAdd(amount), first_ = 0u;                            \
    if (subgroupElect()) first_ = atomicAdd(counter, total_);                  \
    place = subgroupBroadcastFirst(first_) + subgroupExclusiveAdd(amount);     \
  }
layout(push_constant) uniform SplatLevel {
  int level, lastLevel;  // a cell of the last level is a point whatever its size
  int capacity, budget;  // split cells per level's list (eight cells each); points
  float lod;             // splat.lod
  int leafBase;          // the leaves' first place, past the points' slots (splat.budget)
} pc;
layout(std430, set = 0, binding = BINDING_SPLAT_CELLS) buffer Cells { vec4 cells[]; };  // two lists of `capacity`
layout(std430, set = 0, binding = BINDING_SPLAT_COUNTERS) buffer Counters { SplatCounters counters; };
layout(set = 0, binding = BINDING_SPLAT_KEEP, std140) uniform KeepBlock { SplatKeepParams keep; };
// (A leaf: its cell in pointCells[], its gradient, or 0 where not computed, and distance in points[], at
// the leaf's place past the slots.)
layout(std430, set = 0, binding = BINDING_SPLAT_POINTS) buffer Points { vec4 points[]; };
layout(std430, set = 0, binding = BINDING_SPLAT_POINT_CELLS) buffer PointCells { vec4 pointCells[]; };
layout(std430, set = 0, binding = BINDING_SPLAT_FREE_SLOTS) readonly buffer FreeSlots { uint freeSlots[]; };
#include "lib/splat_keep.glsl"
#include "lib/splat.glsl"

// The sphere (centre relative to the camera, radius) meets the view's frustum, nearer than the far plane.
bool inView(vec3 q, float r) {
  float z = dot(q, frame.cameraForward.xyz), x = dot(q, frame.cameraRight.xyz), y = dot(q, frame.cameraUp.xyz);
  float ty = frame.cameraPosition.w, tx = ty * frame.cameraRight.w;
  return z > -r && z - r < frame.march.z && abs(x) - tx * z <= r * sqrt(1.0 + tx * tx) &&
         abs(y) - ty * z <= r * sqrt(1.0 + ty * ty);
}

// A leaf, seen from the reference eye of `eye` at the cell's distance (`near`: the camera's): at
// most splat.lod pixels there. Near that size, a surface seen obliquely needs fewer points for the
// same pixels: its cell may be 1 / sqrt(cos) larger, so that a point still covers about a pixel,
// up to 4 pixels and 2 to 4 times the target (4 at splat.lod 1, 2 from splat.lod 2: the larger a
// disc, the more it overhangs a silhouette). (Up to 2x at every level of detail, the default
// scene took 1.05 M points; up to 4 pixels, 0.60 M, the splat 10 ms instead of 18, with 0.10 %
// holes instead of 0.03 % and a mean depth error of 0.3 mm instead of 4.8; 4x at a budget's
// coarser level of detail drew 2 % holes.) `n`: the gradient at the centre, computed where needed.
bool splatLeaf(vec3 c, float h, vec3 eye, float near, float e, inout vec3 n) {
  float r = 1.7320508 * h;
  vec3 q = c - splatReferenceEye(eye, c, r, near);
  float target = pc.lod * frame.march.w * max(length(q) - r, near);  // (march.w: a pixel per metre of distance)
  if (2.0 * h <= target) return true;
  float most = clamp(4.0 / pc.lod, 2.0, 4.0);  // the largest an oblique cell may be, over the target
  if (2.0 * h > most * target) return false;
  if (dot(n, n) == 0.0) n = sdfNormal(c, e);
  return 2.0 * h * sqrt(max(abs(dot(n, q)) / max(length(q), 1e-20), 1.0 / (most * most))) <= target;
}

void makePoint(vec3 c, float h, float d, vec3 n, vec3 eye) {
  float r = h * 1.7320508, e = max(0.25 * h, 1e-5);
  // Onto the surface: Newton steps along the gradient (a distance field's has length 1), the first
  // from the centre's distance and gradient; the point's normal is the last step's gradient.
  if (dot(n, n) == 0.0) n = sdfNormal(c, e);
  vec3 p = c - d * n;
  for (int k = 0; k < 2; ++k) {
    n = sdfNormal(p, e);
    p -= map(p) * n;
  }
  // A point far outside its cell belongs to another's; one that did not reach the surface (a fold,
  // the edge of a CSG cut) is left out.
  vec3 off = abs(p - c);
  if (max(off.x, max(off.y, off.z)) > 2.0 * h) return;
  vec3 s = mapSurface(p);
  if (abs(s.x) > h) return;
  // Facing away: an SDF surface bounds a solid, whose side toward the camera is nearer. (Those just
  // past a silhouette are kept: they cover it.)
  vec3 fromEye = p - eye;
  if (dot(n, fromEye) > 0.3 * length(fromEye)) return;
  // Its slot: the free ones first (the keep pass listed them), then those past the last one used.
  uint k;
  SUBGROUP_ADD(counters.placed, 1u, k);
  uint free = counters.freeSlots;
  k = k < free ? freeSlots[k] : counters.previousPoints + (k - free);
  if (k >= uint(pc.budget)) {
    atomicAdd(counters.droppedPoints, 1u);
    return;
  }
  pointCells[k] = vec4(c, h);
  // The disc that covers the surface's part of the cell and half the way into its neighbours': 1.5 times the
  // cell's half diagonal (a crease between two surfaces draws each side's points on one of them).
  // (The radius's 8 lowest bits, at most 3e-5 of it, hold its position's hash: the splat's order of
  // points equally near, which it then need not compute.)
  points[2 * k] = vec4(p, uintBitsToFloat((floatBitsToUint(1.5 * r) & 0xffffff00u) | (splatSeed(p) & 0xffu)));
  points[2 * k + 1] = vec4(n, s.y * 1024.0 + (s.z + 1.0));
}

void findCells() {
  int in_ = pc.level & 1;
  uint i = gl_GlobalInvocationID.x;
  if (i >= counters.cells[in_]) return;
  // The list holds the cells split at the last level, each the parent of eight of this level (at
  // level 0, the root); each split cell writes one record, not its eight children (on llvmpipe a
  // storage buffer is written lane by lane). (A negative size: the last sampling had a leaf above
  // the cell, so nothing below it was kept.)
  vec4 parent = cells[in_ * pc.capacity + int(i >> 3u)];
  vec3 c = parent.xyz;
  float h = abs(parent.w);
  if (splatOpaque(pc.level) > 0) {
    h *= 0.5;
    c += (vec3(i & 1u, (i >> 1u) & 1u, (i >> 2u) & 1u) * 2.0 - 1.0) * h;
  }
  float r = h * 1.7320508;
  bool noneKept = parent.w < 0.0;
  vec3 q = c - frame.cameraPosition.xyz;
  if (!inView(q, r) || (!noneKept && splatCellKept(c, h)))
    return;
  uint unused;
  SUBGROUP_ADD(counters.sampledCells, 1u, unused);
  float d = map(c);
  if (abs(d) > r) return;  // no surface in the cell
  float e = max(0.25 * h, 1e-5);
  vec3 n = vec3(0.0);
  bool fine = splatLeaf(c, h, frame.cameraPosition.xyz, frame.cameraUp.w, e, n);
  if (!fine && splatOpaque(pc.level) < pc.lastLevel) {
    // A leaf of the last sampling (seen from its camera) that is split now has no points below
    // it to keep.
    if (!noneKept && splatOpaque(keep.dirtyMin[0].w) != 0.0 && splatOpaque(keep.lastEye.w) >= 0.0)
      noneKept = splatLeaf(c, h, keep.lastEye.xyz, keep.lastUp.w, e, n);
    uint at;
    SUBGROUP_ADD(counters.cells[1 - in_], 8u, at);
    if (at + 8u > 8u * uint(pc.capacity)) {
      atomicAdd(counters.droppedCells, 1u);
      return;
    }
    cells[(1 - in_) * pc.capacity + int(at >> 3u)] = vec4(c, noneKept ? -h : h);
    return;
  }
  uint j;
  SUBGROUP_ADD(counters.leaves, 1u, j);
  if (j >= uint(pc.budget)) {
    atomicAdd(counters.droppedPoints, 1u);
    return;
  }
  pointCells[pc.leafBase + int(j)] = vec4(c, h);
  points[2 * (pc.leafBase + int(j))] = vec4(n, d);
}

void placePoint() {
  uint j = gl_GlobalInvocationID.x;
  if (j >= min(counters.leaves, uint(pc.budget))) return;
  vec4 cell = pointCells[pc.leafBase + int(j)], nd = points[2 * (pc.leafBase + int(j))];
  vec3 c = cell.xyz, n = nd.xyz;
  float h = cell.w, r = h * 1.7320508, d = nd.w;
  vec3 camera = frame.cameraPosition.xyz;
  vec3 eye = splatReferenceEye(camera, c, r, frame.cameraUp.w);  // (splatLeaf's)
  makePoint(c, h, d, n, eye);
}

void main() {
  if (splatOpaque(pc.level) < 0)
    placePoint();
  else
    findCells();
}
