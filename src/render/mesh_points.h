#pragma once
// glTF point clouds (POINTS primitives) on the GPU: each point a record in render-origin
// coordinates, written when the scene's values change, and the visibility buffer the mesh points
// pass splats them into (shaders/mesh_points_splat.comp.glsl) before resolving them into the mesh
// G-buffer and raster depth (shaders/mesh_points.frag.glsl), so that they composite with the
// meshes and the SDF layer as meshes do, in march and splat mode alike.
#include "gpu/resources.h"
#include "render/gpu_meshes.h"

namespace hybrid {

class MeshPoints {
 public:
  explicit MeshPoints(Context& ctx) : ctx_(ctx) {}
  ~MeshPoints();
  MeshPoints(const MeshPoints&) = delete;
  MeshPoints& operator=(const MeshPoints&) = delete;

  // The records of every point set, placed by the scene's instances (none: `meshes` null).
  // Four vec4 a point: position (render-origin relative) and its object (the temporal pass's
  // motion), normal (0: unlit) and roughness, albedo and metallic, emission.
  // True when a buffer was made anew (the descriptors must be written again).
  // (The visibility buffer holds a pixel of `extent`.)
  bool write(const Scene& scene, const GpuMeshes* meshes, glm::dvec3 origin, VkExtent2D extent);
  uint32_t count() const { return count_; }
  const Buffer& records() const { return records_; }
  const Buffer& visibility() const { return visibility_; }

 private:
  Context& ctx_;
  uint32_t count_ = 0;
  Buffer records_, visibility_;
};

}  // namespace hybrid
