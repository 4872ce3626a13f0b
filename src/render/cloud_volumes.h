#pragma once
// The scene's clouds on the GPU (shaders/clouds.comp.glsl): every volume's density bricks in one
// texel buffer (RGBA16F, render/brick_texels.h), their cells (brick, or the gap to the nearest
// brick) in another, and a record per volume: index-from-world relative to the render origin, the
// cell grid, the step, the medium, its light maps. Records are rewritten when values or the render
// origin change.
//
// The light maps (clouds.light_map): per volume and directional light, the grid's integral toward
// the light (value x metres, to the box's exit) at the points of a lattice over the box, every
// `clouds.light_map_voxels` voxels, as RGBA16F neighbour texels. Built on the GPU
// (shaders/cloud_light_map.comp.glsl) when a light or a volume turns, or the lattice changes.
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
  // output when the camera is near or inside it); none off screen. (Each ray sorts the boxes it
  // crosses itself: the rectangles come in no order.)
  struct Dispatch {
    glm::ivec2 first, size;
  };
  std::vector<Dispatch> dispatches(const Scene& scene, VkExtent2D extent) const;
  // What the clouds' sky map covers: the directions of the volumes' bounding spheres seen from the
  // camera (azimuth about -z toward +x: centre, half-width; least and greatest elevation; radians;
  // every direction from inside one), and the radius of the sphere around the camera it is seen on,
  // the mean distance to the volumes' centres (reflections of clouds about that far are placed right).
  struct SkyMapView {
    glm::dvec4 bounds;
    double radius;
  };
  SkyMapView skyMapView(const Scene& scene) const;
  size_t count() const { return volumes_.size(); }
  const std::vector<CloudVolume>& volumes() const { return volumes_; }
  VkBufferView recordsView() const { return records_.view; }
  VkBufferView cellsView() const { return cells_.view; }
  VkBufferView bricksView() const { return bricks_.view; }

  // The light maps' buffers fit the scene's suns and lattice (else the caller, with the GPU idle,
  // calls allocateLightMaps and rewrites the descriptors).
  bool lightMapsFit(const Scene& scene) const { return lightMapTexels(scene) == lightMapCapacity_; }
  void allocateLightMaps(const Scene& scene);
  // The maps the scene's suns need that were not built for them yet, marked built: the caller
  // records their pass (render/clouds_pass.cpp) before anything reads them.
  struct LightMapBuild {
    int volume;
    int firstTexel;
    int points;
    glm::vec3 toLight;  // unit, world
  };
  std::vector<LightMapBuild> staleLightMaps(const Scene& scene);
  VkBufferView lightMapView() const { return lightMap_.view; }
  VkBufferView nanoView() const { return nano_.view; }  // clouds.layout nanovdb: every volume's NanoVDB grid (R32UI)
  VkBuffer lightMapBuffer() const { return lightMap_.buffer; }
  VkBuffer lightScratchBuffer() const { return lightScratch_.buffer; }

 private:
  explicit CloudVolumes(Context& ctx) : ctx_(ctx) {}
  void upload();
  void allocateLightMaps(size_t texels, size_t largestLattice);
  glm::ivec3 lattice(size_t volume, int spacing) const;  // the light map's points per axis
  size_t lightMapTexels(const Scene& scene) const;        // every volume's maps (0: none built)
  Context& ctx_;
  std::vector<CloudVolume> volumes_;
  std::vector<int> cellBase_;
  std::vector<glm::dmat4> worldFromIndex_;  // per volume, as last written
  Buffer records_, cells_, bricks_;
  Buffer lightMap_, lightScratch_;  // (at least one texel each, so that every binding is valid)
  std::vector<std::vector<uint32_t>> nanoGrids_;  // clouds.layout nanovdb: each volume's NanoVDB grid
  std::vector<uint32_t> nanoBase_;                // its first word in nano_
  Buffer nano_;
  size_t lightMapCapacity_ = 0;     // texels the maps were allocated for
  std::vector<glm::vec4> lightMapBuiltFor_;  // per volume and sun: the sun's index direction, the spacing
};

}  // namespace hybrid
