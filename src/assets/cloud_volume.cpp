#include "assets/cloud_volume.h"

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
  v.maxValue = std::max(grid.maxValue, 0.0f);
  return v;
}

float sampleCloudDensity(const CloudVolume& v, glm::dvec3 index) {
  const BrickVolume& b = v.density;
  if (b.cellBrick.empty()) return 0.0f;
  glm::dvec3 lo = glm::dvec3(b.cellOrigin) - 0.5, hi = glm::dvec3(b.cellOrigin + BrickVolume::kBrick * b.cells) - 0.5;
  if (glm::any(glm::lessThan(index, lo)) || glm::any(glm::greaterThanEqual(index, hi))) return 0.0f;
  glm::ivec3 c = glm::clamp(glm::ivec3(glm::floor((index + 0.5 - glm::dvec3(b.cellOrigin)) / 8.0)), glm::ivec3(0), b.cells - 1);
  int32_t brick = b.cellBrick[size_t(c.x) + size_t(b.cells.x) * (size_t(c.y) + size_t(b.cells.y) * size_t(c.z))];
  if (brick < 0) return 0.0f;
  const int S = BrickVolume::kStored;
  glm::dvec3 f = glm::clamp(index - glm::dvec3(b.cellOrigin + c * 8) + 1.0, glm::dvec3(0.0), glm::dvec3(S - 1.001));
  glm::ivec3 i0(f);
  glm::dvec3 t = f - glm::dvec3(i0);
  auto at = [&](int x, int y, int z) { return double(b.values[size_t(brick) * S * S * S + size_t((z * S + y) * S + x)]); };
  double v00 = glm::mix(at(i0.x, i0.y, i0.z), at(i0.x + 1, i0.y, i0.z), t.x);
  double v10 = glm::mix(at(i0.x, i0.y + 1, i0.z), at(i0.x + 1, i0.y + 1, i0.z), t.x);
  double v01 = glm::mix(at(i0.x, i0.y, i0.z + 1), at(i0.x + 1, i0.y, i0.z + 1), t.x);
  double v11 = glm::mix(at(i0.x, i0.y + 1, i0.z + 1), at(i0.x + 1, i0.y + 1, i0.z + 1), t.x);
  return float(glm::mix(glm::mix(v00, v10, t.y), glm::mix(v01, v11, t.y), t.z));
}

}  // namespace hybrid
