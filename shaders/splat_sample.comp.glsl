// Splat mode's sampler, one level of a subdivision per dispatch (render/splat_pass.cpp runs the
// levels): each cell of this level that lies in the view and that the surface can cross
// (|map(centre)| within its half diagonal, the Lipschitz bound) is either fine enough, its size at
// most splat.lod pixels at its distance (level of detail by distance), and becomes a point moved
// onto the surface by Newton steps along the gradient; or it is split into eight for the next level.
// After an edit, only the cells near the box of the nodes it touched are read (`dirty`): the
// points of the others were kept (splat_keep.comp.glsl), and those cells would decide as before.
// The scene header (bindings, P[], map(), mapSurface()) is prepended at run time.
#include "lib/camera.glsl"
#include "lib/march.glsl"

layout(local_size_x = SPLAT_GROUP) in;
layout(push_constant) uniform SplatLevel {
  int level, lastLevel;  // a cell of the last level is a point whatever its size
  int capacity, budget;  // cells per level's list; points
  float lod;             // splat.lod
  int pointBase;         // the half of the points this sampling fills
  vec4 boxMin, boxMax;   // what an edit touched (everything: a sampling afresh)
} pc;
layout(std430, set = 0, binding = BINDING_SPLAT_CELLS) buffer Cells { vec4 cells[]; };  // two lists of `capacity`
layout(std430, set = 0, binding = BINDING_SPLAT_COUNTERS) buffer Counters { SplatCounters counters; };
layout(std430, set = 0, binding = BINDING_SPLAT_POINTS) writeonly buffer Points { vec4 points[]; };
layout(std430, set = 0, binding = BINDING_SPLAT_POINT_CELLS) writeonly buffer PointCells { vec4 pointCells[]; };
#include "lib/splat_dirty.glsl"

// The sphere (centre relative to the camera, radius) meets the view's frustum, nearer than the far plane.
bool inView(vec3 q, float r) {
  float z = dot(q, frame.cameraForward.xyz), x = dot(q, frame.cameraRight.xyz), y = dot(q, frame.cameraUp.xyz);
  float ty = frame.cameraPosition.w, tx = ty * frame.cameraRight.w;
  return z > -r && z - r < frame.march.z && abs(x) - tx * z <= r * sqrt(1.0 + tx * tx) &&
         abs(y) - ty * z <= r * sqrt(1.0 + ty * ty);
}

void main() {
  int in_ = pc.level & 1;
  uint i = gl_GlobalInvocationID.x;
  if (i >= counters.cells[in_]) return;
  vec4 cell = cells[in_ * pc.capacity + int(i)];
  vec3 c = cell.xyz;
  float h = cell.w, r = h * 1.7320508;
  vec3 q = c - frame.cameraPosition.xyz;
  if (!inView(q, r) || !splatCellDirty(c, h, pc.boxMin.xyz, pc.boxMax.xyz)) return;
  atomicAdd(counters.sampledCells, 1u);
  float d = map(c);
  if (abs(d) > r) return;  // no surface in the cell
  float pixel = frame.march.w;  // a pixel's size per metre of distance
  float dist = max(length(q) - r, frame.cameraUp.w);
  float target = pc.lod * pixel * dist;
  // Near the leaves' size, a surface seen obliquely needs fewer points for the same pixels: its
  // cell may be 1 / sqrt(cos) larger (up to 2x: the larger a disc, the more it overhangs a
  // silhouette), so that a point still covers about a pixel.
  bool fine = 2.0 * h <= target;
  float e = max(0.25 * h, 1e-5);
  vec3 n = vec3(0.0);  // (the gradient at the centre, where it was needed)
  if (!fine && 2.0 * h <= 2.0 * target) {
    n = sdfNormal(c, e);
    fine = 2.0 * h * sqrt(max(abs(dot(n, q)) / max(length(q), 1e-20), 0.25)) <= target;
  }
  if (!fine && pc.level < pc.lastLevel) {
    uint at = atomicAdd(counters.cells[1 - in_], 8u);
    if (at + 8u > uint(pc.capacity)) {
      atomicAdd(counters.droppedCells, 1u);
      return;
    }
    for (int k = 0; k < 8; ++k) {
      vec3 corner = vec3(k & 1, (k >> 1) & 1, (k >> 2) & 1) * 2.0 - 1.0;
      cells[(1 - in_) * pc.capacity + int(at) + k] = vec4(c + corner * (0.5 * h), 0.5 * h);
    }
    return;
  }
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
  vec3 fromEye = p - frame.cameraPosition.xyz;
  if (dot(n, fromEye) > 0.3 * length(fromEye)) return;
  uint k = atomicAdd(counters.points, 1u);
  if (k >= uint(pc.budget)) {
    atomicAdd(counters.droppedPoints, 1u);
    return;
  }
  pointCells[pc.pointBase + int(k)] = cell;
  k += uint(pc.pointBase);
  // The disc that covers the surface's part of the cell and half the way into its neighbours': 1.5 times the
  // cell's half diagonal (a crease between two surfaces draws each side's points on one of them).
  points[2 * k] = vec4(p, 1.5 * r);
  points[2 * k + 1] = vec4(n, s.y * 1024.0 + (s.z + 1.0));
}
