#pragma once
// The meshes' distance fields on the GPU, which the lighting pass's shadow, AO and reflection rays
// march with the SDF map: every mesh's bricks in one texel buffer (R16F, voxel units), every mesh's
// cells in another, and a record per drawn instance (world-to-local, the field's box and
// cells, a conservative scale to world units, and a flat material for what reflections see),
// rewritten when transforms change. Layout: shaders/lib/mesh_field.glsl.
// With mesh.light_map, also each instance's light maps (render/mesh_light_maps.cpp): on a lattice
// over its field's box, the closest approach of its field on the way to each light, so that a
// shadow ray's part in the mesh is one lookup instead of a march. Built by
// shaders/mesh_light_map.comp.glsl when the light or the instance moved.
#include <array>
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

  // The light maps: a lattice per instance (its spacing in voxels, a power of two that keeps it
  // within kLightMapPoints and all of them within kLightMapTexels), one map per light. Fit:
  // allocated for the scene's lights and configuration (else allocateLightMaps, and the
  // descriptors rewritten).
  static constexpr size_t kLightMapPoints = size_t(1) << 21, kLightMapTexels = size_t(1) << 23;  // (64 MiB)
  struct LightMapBuild {
    int instance, light, firstTexel, points;
  };
  bool lightMapsFit(const Scene& scene) const { return lightMapTexels(scene) == lightMapCapacity_; }
  void allocateLightMaps(const Scene& scene);
  // The maps to build this frame: those never built, and those whose light or instance moved and
  // then held still for a frame. While they move (what a map was built for changed since the last
  // call too), an instance's maps are not built every frame but marked stale in its record, and
  // its shadow rays march its field whole (a mesh dragged in the editor, a turning light).
  std::vector<LightMapBuild> staleLightMaps(const Scene& scene);
  bool lightMapsMarched(size_t instance) const { return instance < marched_.size() && marched_[instance]; }
  VkBufferView lightMapView() const { return lightMap_.view; }
  size_t lightMapBytes() const { return lightMapCapacity_ * 8; }
  VkBuffer lightMapBuffer() const { return lightMap_.buffer; }
  VkBuffer lightScratchBuffer() const { return lightScratch_.buffer; }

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
  glm::dmat4 instanceWorld(const Scene& scene, size_t instance) const;  // world-from-local (world coordinates)
  int lightMapSpacing(size_t instance, int lights) const;       // voxels between lattice points
  glm::ivec3 lightMapLattice(size_t instance, int lights) const;  // lattice points along each axis
  size_t lightMapTexels(const Scene& scene) const;    // every instance's maps (0: none built)
  Context& ctx_;
  Buffer instances_, cells_, bricks_;
  glm::vec4 header_{0};
  Buffer lightMap_, lightScratch_;    // (at least one texel each, so that every binding is valid)
  size_t lightMapCapacity_ = 0;       // texels the maps were allocated for
  mutable glm::ivec2 leastSpacing_{-1, 1};  // (light count, the spacing every lattice has at least)
  // Per instance and light: what its map was built for (NaN: never built), and what it was asked
  // for at the last call; per instance: whether its maps are stale (its records' texel 9.w).
  std::vector<std::array<float, 8>> lightMapBuiltFor_, lightMapAskedFor_;
  std::vector<bool> marched_;
  void writeMarched(size_t instance);
};

// Resources for a scene without mesh fields (no instance, one empty cell, one value), so every
// binding is valid.
struct EmptyMeshFields {
  Buffer instances, cells, bricks, lightMap;
};
EmptyMeshFields createEmptyMeshFields(Context& ctx);
void destroyEmptyMeshFields(Context& ctx, EmptyMeshFields& e);

}  // namespace hybrid
