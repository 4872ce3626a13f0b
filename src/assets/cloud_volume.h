#pragma once
// A cloud's density for the GPU: a VDB grid's leaves as the engine's sparse brick volume
// (compile/brick_volume.h) in the grid's index space (voxel (i, j, k) centred at (i, j, k)), and
// the transform from there to the world (the grid's own index-to-world, then the instance's scale,
// rotation and position). An empty cell's value is the gap to the nearest brick, so a ray skips it.
#include <glm/glm.hpp>

#include "assets/vdb_import.h"
#include "compile/brick_volume.h"
#include "scene/scene.h"

namespace hybrid {

struct CloudVolume {
  BrickVolume density;        // the grid's values; voxel size 1 (index space)
  glm::dmat4 gridIndexToWorld{1};  // the grid's own transform (before the instance's)
};

// World from the grid's index space: the grid's own transform, then the instance's.
glm::dmat4 cloudWorldFromIndex(const VolumeInstance& instance, const glm::dmat4& gridIndexToWorld);
CloudVolume buildCloudVolume(const VdbGrid& grid);

}  // namespace hybrid
