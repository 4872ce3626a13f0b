// The clouds' density read from NanoVDB grids (clouds.layout nanovdb; assets/cloud_nanovdb.h):
// PNanoVDB.h compiled as GLSL over a texel buffer of 32-bit words, every volume's grid at its
// record's word offset. A lookup walks the tree (the accessor caches the leaf for the lookup's eight
// corners); an empty node (a tile of the background) is crossed at once, as the bricks' empty cells
// are (without their gap to the nearest brick: NanoVDB keeps no such distance).
#ifndef HYBRID_CLOUD_NANOVDB_GLSL
#define HYBRID_CLOUD_NANOVDB_GLSL
layout(set = 0, binding = BINDING_CLOUD_NANOVDB) uniform usamplerBuffer cloudNano;

#define PNANOVDB_GLSL
#define PNANOVDB_BUF_CUSTOM
struct pnanovdb_buf_t {
  uint unused;
};
uint pnanovdb_buf_read_uint32(pnanovdb_buf_t buf, uint byte_offset) { return texelFetch(cloudNano, int(byte_offset >> 2u)).x; }
uvec2 pnanovdb_buf_read_uint64(pnanovdb_buf_t buf, uint byte_offset) {
  return uvec2(pnanovdb_buf_read_uint32(buf, byte_offset), pnanovdb_buf_read_uint32(buf, byte_offset + 4u));
}
#define pnanovdb_grid_type_t uint
#define PNANOVDB_GRID_TYPE_GET(grid_typeIn, nameIn) pnanovdb_grid_type_constants[grid_typeIn].nameIn
#include "nanovdb/PNanoVDB.h"

// As cloudSample (lib/clouds.glsl): x the value at index point q, trilinear; y, in an empty node,
// how far along unit index direction u the ray goes before the node ends.
vec2 nanoSample(Cloud c, vec3 q, vec3 u) {
  ++cloudReads;
  pnanovdb_buf_t buf;
  pnanovdb_grid_handle_t grid;
  grid.address.byte_offset = floatBitsToUint(c.lightMaps.z) * 4u;
  pnanovdb_readaccessor_t acc;
  pnanovdb_readaccessor_init(acc, pnanovdb_tree_get_root(buf, pnanovdb_grid_get_tree(buf, grid)));
  ivec3 i0 = ivec3(floor(q));
  vec3 t = q - vec3(i0);
  // A tile or an empty node that holds all eight corners: the background (0) while the corners stay
  // in it, so the ray crosses it at once. (Its box less a voxel on the high sides.)
  int dim = int(pnanovdb_readaccessor_get_dim(PNANOVDB_GRID_TYPE_FLOAT, buf, acc, i0));
  vec3 lo = floor(vec3(i0) / float(dim)) * float(dim), hi = lo + float(dim) - 1.0;
  if (dim > 1 && all(lessThanEqual(vec3(i0 + 1), hi))) {
    vec3 toExit = (mix(lo, hi, greaterThan(u, vec3(0.0))) - q) / mix(u, vec3(1e-20), lessThan(abs(u), vec3(1e-20)));
    cloudVoxelReads += frame.clouds.w != 0.0 ? 1 : 0;  // (the dense march counts a read at every step)
    return vec2(0.0, max(min(toExit.x, min(toExit.y, toExit.z)), 0.0) + 1e-3);
  }
  ++cloudVoxelReads;
  float v[8];
  for (int k = 0; k < 8; ++k) {
    ivec3 ijk = i0 + ivec3(k & 1, (k >> 1) & 1, k >> 2);
    v[k] = pnanovdb_read_float(buf, pnanovdb_readaccessor_get_value_address(PNANOVDB_GRID_TYPE_FLOAT, buf, acc, ijk));
  }
  vec4 alongX = mix(vec4(v[0], v[2], v[4], v[6]), vec4(v[1], v[3], v[5], v[7]), t.x);
  vec2 alongY = mix(alongX.xz, alongX.yw, t.y);
  return vec2(mix(alongY.x, alongY.y, t.z), 0.0);
}
#endif
