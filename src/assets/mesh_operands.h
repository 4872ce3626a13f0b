#pragma once
// `mesh` shapes in the SDF tree: each names a glTF file, whose opaque triangles (every instance
// of the default scene, in the file's space) are baked into a distance field that the SDF tree
// then uses like any shape. Fields are kept in memory by file and resolution, and on disk by the
// bake's cache.
#include <functional>
#include <map>
#include <memory>
#include <string>

#include "assets/model_cache.h"
#include "compile/brick_volume.h"
#include "core/error.h"
#include "scene/scene.h"

namespace hybrid {

class MeshOperandCache {
 public:
  // A copy of the scene whose mesh nodes carry their fields; errors name the node's file field.
  // A file is read through `models` when given (shared with the drawn meshes).
  Expected<Scene> resolve(const Scene& scene, ModelCache* models = nullptr);

 private:
  Status resolveNode(const Scene& scene, SdfNode& node, ModelCache* models);
  std::map<std::pair<std::string, int>, std::shared_ptr<const BrickVolume>> fields_;
};

// Bakes into the disk cache every distance field the scene will need (its glTF meshes', when
// mesh.distance_fields is on, and its mesh shapes'), reporting progress over all of them: for a UI
// that bakes on a worker and stays responsive; the renderer then finds them in the cache.
Status prebakeMeshFields(const Scene& scene, const std::function<void(float)>& progress);

}  // namespace hybrid
