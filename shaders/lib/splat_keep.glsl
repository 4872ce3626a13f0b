// Splat mode: which cells a sampling keeps from the last one (their points copied, not sampled
// again: splat_keep.comp.glsl), and the reference eye of the sampler's decisions. Needs `frame`.
//
// A cell's level of detail, its points' obliqueness and facing are decided from a reference eye:
// the camera's position rounded to a lattice whose spacing grows with the cell's distance (a
// quarter of it, in bands of half an octave). So they change only where the eye crosses that
// lattice, and a camera move leaves most of the view's decisions as they were. (The reference eye
// is within 22 % of the distance of the true one, 13 degrees of its direction: the facing test's
// margin is 17. Against march mode, lattices of 1/16, 1/8 and 1/4 drew the default scene with the
// same holes, depth error and PSNR; on an orbit of a degree a frame they kept 54, 74 and 90 % of
// the points.)
//
// A cell is kept, and the sampler stops there, when its whole subtree would decide as before:
// - after an edit, the cell is far from the box of the nodes it touched. The edit changes the
//   distance field everywhere, but those nodes are at least as far as the box, so a cell whose
//   centre is more than 4 half diagonals from it decides as before (its surface test, the Newton
//   steps within 2 half diagonals of its centre, the gradients there take the other nodes');
// - after a camera move, the cell's parent is wholly in view from both cameras, and its distances
//   from both lie in one band whose lattice rounds both eyes to the same point. (Its parent's: a
//   parent split then and a leaf now would draw its point over its children's kept ones. A cell
//   further up is at least four times the leaves' size and rarely becomes a leaf: an oblique one
//   at splat.lod 1 can. On an orbit of the default scene, the cell's own sphere kept 90 % of the
//   points a frame, its parent's 87 %, its grandparent's 80 %; on the tests' walk the cell's own
//   doubled 0.13 % of the points, its parent's none with oblique cells up to 2x, one pixel's
//   worth up to 4x.)
// Both hold for a cell's children when they hold for it (a child's centre is its half diagonal
// from the parent's, its bounds half the parent's; a child's distances are within the parent's), so
// a kept cell's subtree is kept whole: the points kept and the points sampled again are the
// sampling afresh's.
#ifndef HYBRID_SPLAT_KEEP_GLSL
#define HYBRID_SPLAT_KEEP_GLSL

#ifndef SPLAT_EYE_LATTICE
#define SPLAT_EYE_LATTICE 4.0  // the lattice's spacing: the band's distance over this
#endif
float splatBandStep(float distance) {  // the reference eye's lattice at this distance
  return exp2(floor(2.0 * log2(distance)) * 0.5) / SPLAT_EYE_LATTICE;
}
vec3 splatReferenceEye(vec3 eye, float distance) {
  float s = splatBandStep(distance);
  return (floor(eye / s) + 0.5) * s;
}

// The sphere (centre relative to the eye, radius) wholly inside the view's frustum: right and up
// (xyz, tan of the half angle in w), forward (xyz) and march far.
bool splatWhollyInView(vec3 q, float r, vec3 right, vec3 up, vec3 forward, float tx, float ty, float near, float far) {
  float z = dot(q, forward), x = dot(q, right), y = dot(q, up);
  return z - r > near && z + r < far && abs(x) + r * sqrt(1.0 + tx * tx) <= tx * z && abs(y) + r * sqrt(1.0 + ty * ty) <= ty * z;
}

bool splatCellKept(vec3 c, float h, vec4 dirtyMin, vec4 dirtyMax, vec4 lastEye, vec4 lastRight, vec4 lastUp, vec4 lastForward) {
  if (dirtyMin.w == 0.0) return false;  // sampling afresh
  float r = 1.7320508 * h;
  vec3 outside = max(max(dirtyMin.xyz - c, c - dirtyMax.xyz), vec3(0.0));
  if (length(outside) <= 4.0 * r) return false;  // near what an edit touched
  if (lastEye.w < 0.0) return true;              // the same camera
  // (The camera's tests on the sphere that holds the cell's parent: the parent's own decision
  // stays too, so it does not become a leaf where its children's points are kept.)
  r *= 3.0;
  vec3 eye = frame.cameraPosition.xyz, q = c - eye, lastQ = c - lastEye.xyz;
  float ty = frame.cameraPosition.w, tx = ty * frame.cameraRight.w;
  float lastTy = lastEye.w, lastTx = lastTy * lastRight.w;
  if (!splatWhollyInView(q, r, frame.cameraRight.xyz, frame.cameraUp.xyz, frame.cameraForward.xyz, tx, ty, frame.cameraUp.w,
                         frame.march.z) ||
      !splatWhollyInView(lastQ, r, lastRight.xyz, lastUp.xyz, lastForward.xyz, lastTx, lastTy, lastUp.w, lastForward.w))
    return false;
  float d = length(q), lastD = length(lastQ);
  float band = floor(2.0 * log2(max(d - r, frame.cameraUp.w)));
  if (floor(2.0 * log2(d + r)) != band || floor(2.0 * log2(max(lastD - r, lastUp.w))) != band ||
      floor(2.0 * log2(lastD + r)) != band)
    return false;
  float s = exp2(band * 0.5) / SPLAT_EYE_LATTICE;
  return all(equal(floor(eye / s), floor(lastEye.xyz / s)));
}
#endif
