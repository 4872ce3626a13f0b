// compile/brick_volume.h: a brick's empty octants, which the clouds' march crosses at once.
#include <gtest/gtest.h>

#include "compile/brick_volume.h"

using namespace hybrid;

// One brick holding a single non-zero voxel (its neighbours' values reach the apron): an octant is
// marked empty exactly when no trilinear sample in it (sampleBrickVolume, the GPU's mirror) is
// other than 0, over a lattice of points finer than the voxels.
TEST(BrickVolume, AnOctantIsEmptyExactlyWhenNoSampleInItReadsAValue) {
  for (glm::ivec3 voxel : {glm::ivec3(5, 2, 3), glm::ivec3(3, 4, 0), glm::ivec3(0, 7, 7), glm::ivec3(8, 3, 3),
                           glm::ivec3(-1, -1, -1)}) {
    BrickVolume v = packBricks({glm::ivec3(0)}, [&](glm::ivec3 c) { return c == voxel ? 1.0f : 0.0f; }, 1.0f, 0, 0);
    ASSERT_EQ(v.brickCount(), 1u);
    uint32_t mask = brickEmptyOctants(v, 0);
    for (int o = 0; o < 8; ++o) {
      glm::vec3 lo = glm::vec3((o & 1) * 4, (o >> 1 & 1) * 4, (o >> 2 & 1) * 4) - 0.5f;
      float largest = 0;
      for (int z = 0; z < 16; ++z)
        for (int y = 0; y < 16; ++y)
          for (int x = 0; x < 16; ++x)
            largest = std::max(largest, sampleBrickVolume(v, lo + (glm::vec3(x, y, z) + 0.5f) * 0.25f));
      bool empty = mask >> o & 1;
      EXPECT_EQ(empty, largest == 0.0f) << "voxel " << voxel.x << " " << voxel.y << " " << voxel.z << ", octant " << o
                                        << ": largest sample " << largest;
    }
  }
  // A brick of zeros is empty throughout; one of ones nowhere.
  EXPECT_EQ(brickEmptyOctants(packBricks({glm::ivec3(0)}, [](glm::ivec3) { return 0.0f; }, 1, 0, 0), 0), 255u);
  EXPECT_EQ(brickEmptyOctants(packBricks({glm::ivec3(0)}, [](glm::ivec3) { return 1.0f; }, 1, 0, 0), 0), 0u);
}
