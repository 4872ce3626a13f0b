#pragma once
// The scene's glTF meshes on the GPU: one vertex and index buffer per primitive, textures (with
// mipmaps; sRGB for colour), a uniform buffer and descriptor set per material, and the draw list.
// Rebuilt when the scene's mesh files change; instance transforms are read every frame.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "assets/model.h"
#include "assets/model_cache.h"
#include "compile/sdf_program.h"
#include "gpu/pipelines.h"
#include "gpu/resources.h"
#include "render/mesh_fields.h"
#include "scene/scene.h"
#include "shaders/shared/bindings.h"

namespace hybrid {

struct MeshVertex {
  glm::vec3 position;
  glm::vec3 normal;
  glm::vec4 tangent;  // xyz 0 when the primitive has none
  glm::vec2 uv0, uv1;
  glm::vec4 color;
};
static_assert(sizeof(MeshVertex) == 72);

struct MeshDraw {
  int sceneInstance;      // index into Scene::meshes
  glm::mat4 modelWorld;   // the node's world matrix inside its glTF file
  Buffer vertices, indices;
  uint32_t indexCount;
  int material;           // index into GpuMeshes::materials (a default one when the file has none)
  bool doubleSided;
  bool blend;             // alpha mode BLEND: drawn by the forward pass, not the deferred ones
  bool lines;             // a line list (glTF lines, line strips and loops), not triangles
};

// A glTF POINTS primitive of an instance: drawn by the mesh points pass (render/mesh_points.h),
// each point its vertex colour times the material's factors (textures are not read for points).
struct MeshPointSet {
  int sceneInstance;
  glm::mat4 modelWorld;
  const Primitive* primitive;  // (the model cache keeps the model while the meshes hold it)
  ModelMaterial material;      // the primitive's, or glTF's default
};

struct GpuMaterialSet {
  Buffer uniforms;
  VkDescriptorSet set = VK_NULL_HANDLE;
};

class GpuMeshes {
 public:
  // Loads every mesh file of the scene; errors name the scene file, "/meshes/i/file" and the
  // glTF's own problem. `frameUniforms` is bound in every material's set.
  // The program's mesh shapes share the mesh fields' buffers.
  static Expected<std::unique_ptr<GpuMeshes>> create(Context& ctx, const Scene& scene, const SdfProgram& program,
                                                     VkBuffer frameUniforms, VkDescriptorSetLayout layout,
                                                     ModelCache& models);
  ~GpuMeshes();
  static std::string key(const Scene& scene, const SdfProgram& program);  // which files and fields it holds

  const std::vector<MeshDraw>& draws() const { return draws_; }
  const std::vector<GpuMaterialSet>& materials() const { return materials_; }
  const std::vector<MeshPointSet>& pointSets() const { return pointSets_; }
  size_t points() const;  // over every point set
  size_t triangles() const { return triangles_; }
  // The meshes' distance fields (null when mesh.distance_fields is off or nothing has triangles).
  MeshFields* fields() const { return fields_.get(); }
  double importMs() const { return importMs_; }

 private:
  explicit GpuMeshes(Context& ctx) : ctx_(ctx) {}
  Image& texture(const ModelImage& image, bool srgb);
  Context& ctx_;
  std::vector<MeshDraw> draws_;
  std::vector<MeshPointSet> pointSets_;
  std::vector<std::shared_ptr<const Model>> models_;  // (the point sets' primitives)
  std::vector<GpuMaterialSet> materials_;
  std::vector<Image> images_;
  std::vector<Buffer> ownedBuffers_;
  std::map<std::pair<const ModelImage*, bool>, size_t> imageIndex_;
  std::vector<VkSampler> samplers_;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
  Image white_, flatNormal_;
  size_t triangles_ = 0;
  double importMs_ = 0;
  std::unique_ptr<MeshFields> fields_;
};

// The per-draw push constants: camera-relative world and normal matrices.
gpu::MeshPush meshPush(const Scene& scene, const MeshDraw& draw);

}  // namespace hybrid
