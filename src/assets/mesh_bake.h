#pragma once
// Mesh -> narrow-band signed distance field (OpenVDB's meshToLevelSet; for open meshes its
// unsigned field, less half a voxel: the surface counts as a shell that thick), in the mesh's
// local space, packed into a BrickVolume. The voxel size is the bounds' longest side over the
// resolution. Bakes are cached on disk, keyed by the triangles' content and the settings.
#include <cstdint>
#include <functional>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "assets/model.h"
#include "compile/brick_volume.h"
#include "core/error.h"

namespace hybrid {

struct MeshSdfSettings {
  int resolution = 64;         // voxels along the bounds' longest side
  float bandVoxels = 3;        // narrow band half width, at least (inside: exactly)
  // Outside, the band reaches at least this fraction of the longest side: soft shadows take their
  // penumbrae from the band's values only, so its width in metres must not follow the voxel size.
  float outerBandFraction = 0.04f;
};

struct MeshSdf {
  BrickVolume volume;
  bool closed = false;     // every edge shared by two triangles (after welding equal positions)
  size_t triangles = 0;
  double bakeMs = 0;       // 0 when it came from the cache
  bool fromCache = false;
};

// progress(fraction in [0, 1]) is called now and then while baking.
Expected<MeshSdf> bakeMeshSdf(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices,
                              const MeshSdfSettings& settings, const std::function<void(float)>& progress = {});

// As bakeMeshSdf, through the cache folder (created when missing; "" = no cache). A cache file
// that cannot be read or is stale is baked again.
Expected<MeshSdf> bakeMeshSdfCached(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices,
                                    const MeshSdfSettings& settings, const std::string& cacheDir,
                                    const std::function<void(float)>& progress = {});

// The triangles of a model's mesh that occlude, merged: every primitive's, but those of blended
// and alpha-tested materials (see-through in places: a field of them would shadow through holes).
void solidTriangles(const Model& model, int mesh, std::vector<glm::vec3>& positions, std::vector<uint32_t>& indices);

// $HYBRID_CACHE_DIR, else $XDG_CACHE_HOME/hybrid, else ~/.cache/hybrid.
std::string defaultCacheDir();

}  // namespace hybrid
