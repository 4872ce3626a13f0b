#pragma once
// The meshes' distance fields on the GPU, which the lighting pass's shadow, AO and reflection rays
// march with the SDF map: every mesh's bricks in one texel buffer (R16F, voxel units), every mesh's
// cells in another, and a record per drawn instance (world-to-local, the field's box and
// cells, a conservative scale to world units, and a flat material for what reflections see),
// rewritten when transforms change. Layout: shaders/lib/mesh_field.glsl.
#include <memory>
#include <string>
#include <vector>

#include "assets/mesh_bake.h"
#include "assets/model.h"
#include "gpu/resources.h"
#include "scene/scene.h"

namespace hybrid {

class MeshFields {
 public:
  // Bakes (or reads from the cache) the field of every mesh the scene's instances draw (models, as
  // loaded from files; none when the lighting does not use them), after the SDF tree's mesh shapes'.
  static Expected<std::unique_ptr<MeshFields>> create(Context& ctx, const Scene& scene,
                                                      const std::vector<std::shared_ptr<const Model>>& models,
                                                      const std::vector<std::string>& files,
                                                      const std::vector<std::shared_ptr<const BrickVolume>>& shapes);
  ~MeshFields();
  // The instance records for the scene's current transforms.
  void writeInstances(const Scene& scene);

  VkBufferView instancesView() const { return instances_.view; }
  VkBufferView cellsView() const { return cells_.view; }
  VkBufferView bricksView() const { return bricks_.view; }
  size_t instanceCount() const { return instances.size(); }
  // What the frame uniforms hold of them: (instances, largest voxel, first instance record, 0).
  glm::vec4 header() const { return header_; }

  struct Field {
    std::shared_ptr<const BrickVolume> volume;
    int cellBase = 0, brickBase = 0;
    glm::vec4 albedoMetallic{0.8f, 0.8f, 0.8f, 0};  // linear; the mesh's first material, textures averaged
    float roughness = 0.5f;
  };
  struct Instance {
    int sceneInstance;
    int field;
    glm::mat4 modelWorld;  // the node's world matrix in its file
  };
  std::vector<Field> fields;  // the mesh shapes' first (record k: shape k), then the instances'
  std::vector<Instance> instances;
  size_t shapeCount = 0;

 private:
  explicit MeshFields(Context& ctx) : ctx_(ctx) {}
  Context& ctx_;
  Buffer instances_, cells_, bricks_;
  glm::vec4 header_{0};
};

// Resources for a scene without mesh fields (no instance, one empty cell, one value), so every
// binding is valid.
struct EmptyMeshFields {
  Buffer instances, cells, bricks;
};
EmptyMeshFields createEmptyMeshFields(Context& ctx);
void destroyEmptyMeshFields(Context& ctx, EmptyMeshFields& e);

}  // namespace hybrid
