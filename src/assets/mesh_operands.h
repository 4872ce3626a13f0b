#pragma once
// `mesh` shapes in the SDF tree: each names a glTF file, whose opaque triangles (every instance
// of the default scene, in the file's space) are baked into a distance field that the SDF tree
// then uses like any shape. Fields are kept in memory by file and resolution, and on disk by the
// bake's cache.
#include <map>
#include <memory>
#include <string>

#include "compile/brick_volume.h"
#include "core/error.h"
#include "scene/scene.h"

namespace hybrid {

class MeshOperandCache {
 public:
  // A copy of the scene whose mesh nodes carry their fields; errors name the node's file field.
  Expected<Scene> resolve(const Scene& scene);

 private:
  Status resolveNode(const Scene& scene, SdfNode& node);
  std::map<std::pair<std::string, int>, std::shared_ptr<const BrickVolume>> fields_;
};

}  // namespace hybrid
