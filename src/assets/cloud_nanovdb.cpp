#include "assets/cloud_nanovdb.h"

#include <cstring>

#include <nanovdb/util/GridBuilder.h>

namespace hybrid {

std::vector<uint32_t> buildNanoGrid(const VdbGrid& grid) {
  nanovdb::GridBuilder<float> builder(grid.background, nanovdb::GridClass::FogVolume);
  auto acc = builder.getAccessor();
  for (const VdbLeaf& leaf : grid.leaves)
    for (int n = 0; n < 512; ++n)
      if (leaf.active[n / 64] >> (n % 64) & 1) {
        glm::ivec3 ijk = leaf.origin + glm::ivec3(n >> 6, (n >> 3) & 7, n & 7);  // (x-major, as OpenVDB)
        acc.setValue(nanovdb::Coord(ijk.x, ijk.y, ijk.z), leaf.values[size_t(n)]);
      }
  auto handle = builder.getHandle<>(1.0, nanovdb::Vec3d(0.0), grid.info.name);
  std::vector<uint32_t> words((handle.size() + 3) / 4, 0u);
  std::memcpy(words.data(), handle.data(), handle.size());
  return words;
}

}  // namespace hybrid
