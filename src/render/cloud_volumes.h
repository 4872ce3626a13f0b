#pragma once
// The scene's clouds on the GPU (shaders/clouds.comp.glsl): every volume's density bricks in one
// texel buffer (RGBA16F, render/brick_texels.h), their cells (brick, or the gap to the nearest
// brick) in another, and a record per volume: index-from-world relative to the render origin, the
// cell grid, the step, the medium. Records are rewritten when values or the render origin change.
#include <memory>
#include <vector>

#include "assets/cloud_volume.h"
#include "gpu/resources.h"
#include "scene/scene.h"

namespace hybrid {

class CloudVolumes {
 public:
  // Reads every volume's grid (OpenVDB in a child process): its file must hold the named float grid,
  // or, unnamed, exactly one; a level set becomes fog. Errors name the scene, the volume and the file.
  static Expected<std::unique_ptr<CloudVolumes>> create(Context& ctx, const Scene& scene);
  // An empty set (one empty cell, no volume), so that every binding is valid.
  static std::unique_ptr<CloudVolumes> empty(Context& ctx);
  ~CloudVolumes();

  void writeRecords(const Scene& scene);

  // What the clouds pass draws of each volume: the pixels its box covers (conservatively: the whole
  // output when the camera is near or inside it), farthest volume first; none off screen.
  struct Dispatch {
    int volume;
    glm::ivec2 first, size;
  };
  std::vector<Dispatch> dispatches(const Scene& scene, VkExtent2D extent) const;
  size_t count() const { return volumes_.size(); }
  const std::vector<CloudVolume>& volumes() const { return volumes_; }
  VkBufferView recordsView() const { return records_.view; }
  VkBufferView cellsView() const { return cells_.view; }
  VkBufferView bricksView() const { return bricks_.view; }

 private:
  explicit CloudVolumes(Context& ctx) : ctx_(ctx) {}
  void upload();
  Context& ctx_;
  std::vector<CloudVolume> volumes_;
  std::vector<int> cellBase_;
  std::vector<glm::dmat4> worldFromIndex_;  // per volume, as last written
  Buffer records_, cells_, bricks_;
};

}  // namespace hybrid
