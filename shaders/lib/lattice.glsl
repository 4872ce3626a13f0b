// Lattices packed for two-fetch trilinear lookups (the clouds' and the meshes' light maps): a
// texel holds a point's value with its +x, +y and +xy neighbours', so that a lookup reads the
// texel at its cell's corner and the one a layer up.
#ifndef HYBRID_LATTICE_GLSL
#define HYBRID_LATTICE_GLSL

// Point `at` of a lattice of n points (x fastest): its index and its +x, +y, +xy neighbours'
// (clamped at the last point of each axis).
ivec4 latticeTexelPoints(ivec3 at, ivec3 n) {
  ivec3 last = n - 1;
  int x1 = min(at.x + 1, last.x), y1 = min(at.y + 1, last.y);
  return ivec4(at.x, x1, at.x, x1) + n.x * (ivec4(at.y, at.y, y1, y1) + n.y * at.z);
}

#endif
