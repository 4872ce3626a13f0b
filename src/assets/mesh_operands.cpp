#include "assets/mesh_operands.h"

#include <set>

#include "assets/gltf_import.h"
#include "assets/mesh_bake.h"
#include "core/log.h"

namespace hybrid {
namespace {

// A mesh shape's triangles: every instance's solid ones, in the file's space.
void fileTriangles(const Model& model, std::vector<glm::vec3>& positions, std::vector<uint32_t>& indices) {
  for (const ModelInstance& inst : model.instances) {
    std::vector<glm::vec3> p;
    std::vector<uint32_t> i;
    solidTriangles(model, inst.mesh, p, i);
    uint32_t base = uint32_t(positions.size());
    for (const glm::vec3& v : p) positions.push_back(glm::vec3(inst.world * glm::vec4(v, 1)));
    for (uint32_t k : i) indices.push_back(base + k);
  }
}

void meshShapeFiles(const SdfNode& n, std::set<std::string>& files) {
  if (n.kind == NodeKind::mesh) files.insert(n.file);
  for (const SdfNode& c : n.children) meshShapeFiles(c, files);
}

}  // namespace

Status MeshOperandCache::resolveNode(const Scene& scene, SdfNode& node, ModelCache* models) {
  for (SdfNode& c : node.children)
    if (Status e = resolveNode(scene, c, models)) return e;
  if (node.kind != NodeKind::mesh) return std::nullopt;
  auto key = std::make_pair(node.file, scene.settings.meshFieldResolution);
  auto found = fields_.find(key);
  if (found == fields_.end()) {
    std::shared_ptr<const Model> model;
    if (models) {
      auto shared = models->get(node.file);
      if (!shared) return Error{scene.path, node.path + "/file", shared.error().message()};
      model = *shared;
    } else {
      auto own = importGltf(node.file);
      if (!own) return Error{scene.path, node.path + "/file", own.error().message()};
      model = std::make_shared<const Model>(std::move(*own));
    }
    std::vector<glm::vec3> positions;
    std::vector<uint32_t> indices;
    fileTriangles(*model, positions, indices);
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

Expected<Scene> MeshOperandCache::resolve(const Scene& scene, ModelCache* models) {
  Scene out = scene;
  for (SdfNode& n : out.sdf)
    if (Status e = resolveNode(out, n, models)) return *e;
  return out;
}

Status prebakeMeshFields(const Scene& scene, const std::function<void(float)>& progress) {
  struct Job {
    std::vector<glm::vec3> positions;
    std::vector<uint32_t> indices;
  };
  std::vector<Job> jobs;  // the same triangles render/mesh_fields.cpp and resolveNode bake
  std::set<std::string> drawn, shapes;
  if (scene.settings.meshFields)
    for (const MeshInstance& m : scene.meshes) drawn.insert(m.file);
  for (const SdfNode& n : scene.sdf) meshShapeFiles(n, shapes);
  for (const std::string& file : drawn) {
    auto model = importGltf(file);
    if (!model) return model.error();
    std::set<int> meshes;
    for (const ModelInstance& inst : model->instances) meshes.insert(inst.mesh);
    for (int m : meshes) {
      Job j;
      solidTriangles(*model, m, j.positions, j.indices);
      if (!j.indices.empty()) jobs.push_back(std::move(j));
    }
  }
  for (const std::string& file : shapes) {
    auto model = importGltf(file);
    if (!model) return model.error();
    Job j;
    fileTriangles(*model, j.positions, j.indices);
    if (!j.indices.empty()) jobs.push_back(std::move(j));
  }
  MeshSdfSettings settings;
  settings.resolution = scene.settings.meshFieldResolution;
  std::string cache = defaultCacheDir();
  for (size_t k = 0; k < jobs.size(); ++k) {
    auto part = [&](float f) { progress((float(k) + f) / float(jobs.size())); };
    auto sdf = bakeMeshSdfCached(jobs[k].positions, jobs[k].indices, settings, cache, part);
    if (!sdf) return sdf.error();
  }
  progress(1.0f);
  return std::nullopt;
}

}  // namespace hybrid
