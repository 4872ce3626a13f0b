// hybrid bench SCENE --bake: what baking the scene's mesh distance fields costs.
#include <set>

#include "app/bench.h"
#include "assets/gltf_import.h"
#include "assets/mesh_bake.h"

namespace hybrid {

Expected<nlohmann::ordered_json> benchBakes(const Scene& scene) {
  nlohmann::ordered_json bakes = nlohmann::ordered_json::array();
  MeshSdfSettings settings;
  settings.resolution = scene.settings.meshFieldResolution;
  std::set<std::string> seen;
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    const std::string& file = scene.meshes[i].file;
    if (!seen.insert(file).second) continue;
    auto model = importGltf(file);
    if (!model) return Error{scene.path, "/meshes/" + std::to_string(i) + "/file", model.error().message()};
    for (size_t m = 0; m < model->meshes.size(); ++m) {
      std::vector<glm::vec3> positions;
      std::vector<uint32_t> indices;
      solidTriangles(*model, int(m), positions, indices);
      if (indices.empty()) continue;
      auto sdf = bakeMeshSdf(positions, indices, settings);
      if (!sdf) return Error{scene.path, "/meshes/" + std::to_string(i) + "/file", file + ": mesh " + std::to_string(m) + ": " + sdf.error().what};
      const BrickVolume& v = sdf->volume;
      glm::ivec3 voxels = v.cells * BrickVolume::kBrick;
      bakes.push_back({{"file", file},
                       {"mesh", m},
                       {"triangles", sdf->triangles},
                       {"resolution", settings.resolution},
                       {"closed", sdf->closed},
                       {"bake_ms", sdf->bakeMs},
                       {"bake_ms_per_100k_triangles", sdf->bakeMs * 1e5 / double(sdf->triangles)},
                       {"bricks", v.brickCount()},
                       {"cells", {v.cells.x, v.cells.y, v.cells.z}},
                       {"dense_voxels", size_t(voxels.x) * voxels.y * voxels.z},
                       {"mib", v.bytes() / 1048576.0}});
    }
  }
  return bakes;
}

}  // namespace hybrid
