// Splat mode: which cells a sampling keeps from the last one (their points left in their slots,
// not sampled again: splat_keep.comp.glsl), and the reference eye of the sampler's decisions.
// Needs `frame`, `keep` (SplatKeepParams) and `counters` (SplatCounters).
//
// A cell's level of detail, its points' obliqueness and facing are decided from a reference eye:
// the camera's position rounded to a lattice whose spacing grows with the cell's distance (a
// quarter of it, in bands of half an octave: splatBand). So they change only where the eye crosses
// that lattice, and a camera move leaves most of the view's decisions as they were. (Against march
// mode, lattices of 1/16, 1/8 and 1/4 drew the default scene with the same holes, depth error and
// PSNR; on an orbit of a degree a frame they kept 54, 74 and 90 % of the points.)
//
// A cell is kept, and the sampler stops there, when its whole subtree would decide as before:
// - after an edit, the cell is far from the boxes of the nodes it touched. The edit changes the
//   distance field everywhere, but those nodes are at least as far as the box, so a cell whose
//   centre is more than 4 half diagonals from it decides as before (its surface test, the Newton
//   steps within 2 half diagonals of its centre, the gradients there take the other nodes');
// - after a camera move, the cell is wholly in view from both cameras, and every band its
//   decisions and its parent's may take (splatBands), from either eye, rounds both eyes to the
//   same point. A decision's distance is a cell's nearest (centre distance less half
//   diagonal r): the parent's, from d - 3r to d - r, where d is the cell's centre distance; the
//   cell's, d - r; its descendants', from d - r to d + r. (The parent's: a parent split then and a
//   leaf now would draw its point over its children's kept ones. A cell further up is at least
//   four times the leaves' size and rarely becomes a leaf: an oblique one at splat.lod 1 can.
//   Its view needs no test: a parent split now and then met both views, as its child does.) On an
//   orbit of the default scene, a degree a frame, the parent's whole sphere (d - 3r to d + 3r, in
//   view too) had each sampling read 207 k cells and keep 91 % of the points; these bounds, 132 k
//   and 95 %, the image the same. On the tests' walk the cell's own distance alone doubled 0.13 %
//   of the points; these bounds none. With the bands from the eye's own distance, which had to be
//   one for all those distances, the orbit's samplings read 135 k cells (two thirds for a band's
//   end among the distances) and kept 95 %; from the rounded eyes, 40 k and 98.5 %.
// Both hold for a cell's children when they hold for it (a child's centre is its half diagonal
// from the parent's, its bounds half the parent's, so its bounds lie within the parent's), so a
// kept cell's subtree is kept whole: the points kept and the points sampled again are the
// sampling afresh's.
#ifndef HYBRID_SPLAT_KEEP_GLSL
#define HYBRID_SPLAT_KEEP_GLSL

// A uniform as a branch of the sampler or the keep pass reads it: plus a storage buffer's 0, so
// that the branch is not on push constants or uniform-buffer values alone. Mesa 22.3's lavapipe
// compiles a shader again with such values as constants ("inlined uniforms") at every bind of its
// pipeline, with no cache of what it compiled, once the first time removed half the shader; the
// sampler binds its pipeline at every level. The game's course, an edit a frame, the camera
// still: 31 k cells read a sampling, 300 ms a frame with the branches on the uniforms, 21 ms
// without (with Mesa's disk cache; without it, 10-15 s). Needs `counters` (SplatCounters).
int splatOpaque(int x) { return x + int(counters.zero); }
float splatOpaque(float x) { return x + float(counters.zero); }

#ifndef SPLAT_EYE_LATTICE
#define SPLAT_EYE_LATTICE 4.0  // the lattice's spacing: the band's distance over this
#endif
// Band b: the distances from 2^(b/2) to 2^((b+1)/2); its reference eye, the eye rounded to a
// lattice of spacing 2^(b/2) / SPLAT_EYE_LATTICE.
float splatBandStart(int b) { return exp2(float(b) * 0.5); }
vec3 splatBandEye(vec3 eye, int b) {
  float s = splatBandStart(b) / SPLAT_EYE_LATTICE;
  return (floor(eye / s) + 0.5) * s;
}
// The first band of the view of a sphere (centre c, radius r: a cell's): the nearest band
// whose reference eye sees the sphere's nearest point nearer than the band's end. A function of the
// reference eyes alone, so it changes where they do, not as the eye moves. (Taken from the eye's
// own distance, a cell whose decisions' distances met a band's end had to be read again at every
// move.) The search starts a band
// below the true distance's: no band below holds it (its reference eye is within 0.22 of that
// band's start from the eye, which leaves the sphere past its end), and the second band above
// always does. The reference eye is then within 26 % of the true distance (15 degrees of its
// direction; the facing test's margin is 17).
int splatBand(vec3 c, float r, vec3 eye, float near) {
  int b = int(floor(2.0 * log2(max(length(c - eye) - r, near)))) - 1;
  for (int k = 0; k < 2; ++k) {
    if (max(length(c - splatBandEye(eye, b)) - r, near) < splatBandStart(b + 1)) break;
    ++b;
  }
  return b;
}
vec3 splatReferenceEye(vec3 eye, vec3 c, float r, float near) { return splatBandEye(eye, splatBand(c, r, eye, near)); }
// The bands whose reference eyes decide the band of any sphere whose nearest point is from
// `nearest` to `farthest` from the eye (true band t: distance 2^(t/2) B to 2^((t+1)/2)): the band
// below t only from B to 1.156 B (further, its reference eye leaves the sphere past its end), the
// band above only from 1.194 B (nearer, band t's always holds it).
ivec2 splatBands(float nearest, float farthest, float near) {
  vec2 d = max(vec2(nearest, farthest), near);
  ivec2 t = ivec2(floor(2.0 * log2(d)));
  vec2 start = exp2(vec2(t) * 0.5);
  return t + ivec2(d.x < 1.156 * start.x ? -1 : 0, d.y < 1.194 * start.y ? 0 : 1);
}

// The sphere (centre relative to the eye, radius) wholly inside the view's frustum: right and up
// (xyz, tan of the half angle in w), forward (xyz) and march far.
bool splatWhollyInView(vec3 q, float r, vec3 right, vec3 up, vec3 forward, float tx, float ty, float near, float far) {
  float z = dot(q, forward), x = dot(q, right), y = dot(q, up);
  return z - r > near && z + r < far && abs(x) + r * sqrt(1.0 + tx * tx) <= tx * z && abs(y) + r * sqrt(1.0 + ty * ty) <= ty * z;
}

bool splatCellKept(vec3 c, float h) {
  if (splatOpaque(keep.dirtyMin[0].w) == 0.0) return false;  // sampling afresh
  float r = 1.7320508 * h;
  bool near = false;  // what an edit touched
  for (int k = 0; k < SPLAT_DIRTY_BOXES; ++k)
    near = near || length(max(max(keep.dirtyMin[k].xyz - c, c - keep.dirtyMax[k].xyz), vec3(0.0))) <= 4.0 * r;
  if (near) return false;
  if (splatOpaque(keep.lastEye.w) < 0.0) return true;         // the same camera
  vec3 eye = frame.cameraPosition.xyz, q = c - eye, lastQ = c - keep.lastEye.xyz;
  float ty = frame.cameraPosition.w, tx = ty * frame.cameraRight.w;
  float lastTy = keep.lastEye.w, lastTx = lastTy * keep.lastRight.w;
  if (!splatWhollyInView(q, r, frame.cameraRight.xyz, frame.cameraUp.xyz, frame.cameraForward.xyz, tx, ty, frame.cameraUp.w,
                         frame.march.z) ||
      !splatWhollyInView(lastQ, r, keep.lastRight.xyz, keep.lastUp.xyz, keep.lastForward.xyz, lastTx, lastTy, keep.lastUp.w,
                         keep.lastForward.w))
    return false;
  // (Every band a decision's sphere may take, from either eye, has the same reference eye from both.)
  float d = length(q), lastD = length(lastQ);
  ivec2 bands = splatBands(min(d, lastD) - 3.0 * r, max(d, lastD) + r, frame.cameraUp.w);
  if (bands.y - bands.x >= 8) return false;
  bool same = true;
  for (int b = bands.x; b <= bands.y; ++b) {
    float s = splatBandStart(b) / SPLAT_EYE_LATTICE;
    same = same && all(equal(floor(eye / s), floor(keep.lastEye.xyz / s)));
  }
  return same;
}
#endif
