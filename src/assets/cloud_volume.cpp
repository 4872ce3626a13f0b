#include "assets/cloud_volume.h"

#include <algorithm>
#include <unordered_map>

#include "scene/sdf_node.h"

namespace hybrid {

namespace {

struct LeafKey {
  size_t operator()(glm::ivec3 o) const {
    return size_t(o.x) * 73856093u ^ size_t(o.y) * 19349663u ^ size_t(o.z) * 83492791u;
  }
};

}  // namespace

glm::dmat4 cloudWorldFromIndex(const VolumeInstance& instance, const glm::dmat4& gridIndexToWorld) {
  glm::dmat4 node(glm::dmat3(rotationFromDegrees(instance.rotationDeg)) * double(instance.scale));
  node[3] = glm::dvec4(instance.position, 1.0);
  return node * gridIndexToWorld;
}

CloudVolume buildCloudVolume(const VdbGrid& grid) {
  std::unordered_map<glm::ivec3, const VdbLeaf*, LeafKey> leaves;
  std::vector<glm::ivec3> origins;
  for (const VdbLeaf& l : grid.leaves) leaves[l.origin] = &l, origins.push_back(l.origin);
  // Inactive voxels hold the background (a fog volume's is 0); beyond the leaves, 0 too.
  auto valueAt = [&](glm::ivec3 i) -> float {
    glm::ivec3 o = i & ~7;
    auto it = leaves.find(o);
    if (it == leaves.end()) return 0.0f;
    glm::ivec3 d = i - o;
    return std::max(it->second->values[size_t((d.x * 8 + d.y) * 8 + d.z)], 0.0f);
  };
  CloudVolume v;
  v.density = packBricks(origins, valueAt, 1.0f, 0.0f, 0.0f);
  v.gridIndexToWorld = grid.info.indexToWorld;
  return v;
}

}  // namespace hybrid
