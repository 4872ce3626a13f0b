#include "assets/mesh_operands.h"

#include "assets/gltf_import.h"
#include "assets/mesh_bake.h"
#include "core/log.h"

namespace hybrid {

Status MeshOperandCache::resolveNode(const Scene& scene, SdfNode& node) {
  for (SdfNode& c : node.children)
    if (Status e = resolveNode(scene, c)) return e;
  if (node.kind != NodeKind::mesh) return std::nullopt;
  auto key = std::make_pair(node.file, scene.settings.meshFieldResolution);
  auto found = fields_.find(key);
  if (found == fields_.end()) {
    auto model = importGltf(node.file);
    if (!model) return Error{scene.path, node.path + "/file", model.error().message()};
    // Every instance's solid triangles, in the file's space.
    std::vector<glm::vec3> positions;
    std::vector<uint32_t> indices;
    for (const ModelInstance& inst : model->instances) {
      std::vector<glm::vec3> p;
      std::vector<uint32_t> i;
      solidTriangles(*model, inst.mesh, p, i);
      uint32_t base = uint32_t(positions.size());
      for (const glm::vec3& v : p) positions.push_back(glm::vec3(inst.world * glm::vec4(v, 1)));
      for (uint32_t k : i) indices.push_back(base + k);
    }
    if (indices.empty()) return Error{scene.path, node.path + "/file", node.file + ": has no opaque triangles to make a shape of"};
    MeshSdfSettings settings;
    settings.resolution = scene.settings.meshFieldResolution;
    auto sdf = bakeMeshSdfCached(positions, indices, settings, defaultCacheDir());
    if (!sdf) return Error{scene.path, node.path + "/file", node.file + ": " + sdf.error().what};
    HYBRID_INFO("mesh shape %s: %s, %zu bricks", node.file.c_str(), sdf->fromCache ? "from the cache" : "baked",
                sdf->volume.brickCount());
    found = fields_.emplace(key, std::make_shared<const BrickVolume>(std::move(sdf->volume))).first;
  }
  node.meshField = found->second;
  return std::nullopt;
}

Expected<Scene> MeshOperandCache::resolve(const Scene& scene) {
  Scene out = scene;
  for (SdfNode& n : out.sdf)
    if (Status e = resolveNode(out, n)) return *e;
  return out;
}

}  // namespace hybrid
