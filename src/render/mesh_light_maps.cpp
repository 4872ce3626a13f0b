// MeshFields' light maps (mesh.light_map): per instance and light, the instance's own soft shadow
// toward the light at each point of a lattice over its field's box (shaders/mesh_light_map.comp.glsl
// builds them; lib/mesh_field.glsl reads them). A map is built again when what it was built for
// changes: the light seen from the instance (its direction or position in the instance's space,
// its size), the instance's scale or the shadow settings; once it holds still for a frame (while it
// moves, the instance's shadow rays march its field).
#include <cmath>

#include "render/mesh_fields.h"
#include "scene/camera.h"
#include "shaders/shared/bindings.h"

namespace hybrid {
namespace {

int lightCount(const Scene& scene) { return int(std::min<size_t>(scene.lights.size(), MAX_LIGHTS)); }

size_t latticePoints(glm::ivec3 voxels, int spacing) {
  return size_t(voxels.x / spacing + 1) * size_t(voxels.y / spacing + 1) * size_t(voxels.z / spacing + 1);
}
}  // namespace

// (A power of two up to a brick: it divides a brick's voxels. At least what keeps every map within
// kLightMapPoints, and all of them together within kLightMapTexels.)
int MeshFields::lightMapSpacing(size_t instance, int lights) const {
  if (leastSpacing_.x != lights) {  // (the same for every instance: found once per light count)
    int least = 1;
    for (;; least *= 2) {
      size_t total = 0;
      for (const Instance& inst : instances)
        total += latticePoints(fields[inst.field].volume->cells * BrickVolume::kBrick, least) * size_t(lights);
      if (total <= kLightMapTexels || least == BrickVolume::kBrick) break;
    }
    leastSpacing_ = glm::ivec2(lights, least);
  }
  int spacing = 1, least = leastSpacing_.y;
  glm::ivec3 voxels = fields[instances[instance].field].volume->cells * BrickVolume::kBrick;
  while (spacing < BrickVolume::kBrick && (spacing < least || latticePoints(voxels, spacing) > kLightMapPoints)) spacing *= 2;
  return spacing;
}

glm::ivec3 MeshFields::lightMapLattice(size_t instance, int lights) const {
  return fields[instances[instance].field].volume->cells * (BrickVolume::kBrick / lightMapSpacing(instance, lights)) + 1;
}

size_t MeshFields::lightMapTexels(const Scene& scene) const {
  if (!samplingOf(scene.settings).meshLightMap || !scene.settings.shadows) return 0;
  size_t texels = 0;
  const int lights = lightCount(scene);
  for (size_t i = 0; i < instances.size(); ++i) {
    glm::ivec3 n = lightMapLattice(i, lights);
    texels += size_t(n.x) * n.y * n.z;
  }
  return texels * size_t(lights);
}

void MeshFields::allocateLightMaps(const Scene& scene) {
  size_t largest = 1;  // (the scratch holds one map's lattice at a time)
  if (lightMapTexels(scene) > 0)
    for (size_t i = 0; i < instances.size(); ++i) {
      glm::ivec3 n = lightMapLattice(i, lightCount(scene));
      largest = std::max(largest, size_t(n.x) * n.y * n.z);
    }
  destroyBuffer(ctx_, lightMap_);
  destroyBuffer(ctx_, lightScratch_);
  lightMapCapacity_ = lightMapTexels(scene);
  // (A texel: four lattice points' two unorm8 values, as two words. Unpacked as two vec4s, they
  // cost llvmpipe far less than 16-bit values: measured.)
  lightMap_ = createBuffer(ctx_, std::max<size_t>(lightMapCapacity_, 1) * 8,
                           VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT, false);
  lightMap_.view = createBufferView(ctx_, lightMap_, VK_FORMAT_R32G32_UINT);
  lightScratch_ = createBuffer(ctx_, largest * 8, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, false);
  lightMapBuiltFor_.clear();  // (nothing in the new buffer yet)
}

std::vector<MeshFields::LightMapBuild> MeshFields::staleLightMaps(const Scene& scene) {
  std::vector<LightMapBuild> out;
  if (lightMapCapacity_ == 0) return out;
  const int lights = lightCount(scene);
  std::array<float, 8> never;
  never.fill(NAN);
  lightMapBuiltFor_.resize(instances.size() * size_t(lights), never);
  lightMapAskedFor_.resize(instances.size() * size_t(lights), never);
  marched_.resize(instances.size(), false);
  const RenderSettings& s = scene.settings;
  int first = 0;
  for (size_t i = 0; i < instances.size(); ++i) {
    glm::ivec3 n = lightMapLattice(i, lights);
    int points = n.x * n.y * n.z;
    // The instance's local space (the render origin cancels: the light and the instance are moved by it alike).
    glm::dmat4 world = instanceWorld(scene, i);
    glm::dmat4 local = glm::inverse(world);
    float scale = float(glm::length(glm::dvec3(world[0])));
    bool stale = false;
    for (int l = 0; l < lights; ++l) {
      const Light& light = scene.lights[l];
      bool directional = light.type == Light::Type::directional;
      glm::dvec4 seen = directional ? local * glm::dvec4(glm::dvec3(light.direction), 0.0) : local * glm::dvec4(light.position, 1.0);
      std::array<float, 8> key = {scale, float(directional), float(seen.x), float(seen.y), float(seen.z), light.radius,
                                  s.shadowSoftness, float(s.shadowMaxSteps)};
      std::array<float, 8>& built = lightMapBuiltFor_[i * size_t(lights) + size_t(l)];
      std::array<float, 8>& asked = lightMapAskedFor_[i * size_t(lights) + size_t(l)];
      bool neverBuilt = std::isnan(built[0]), moving = key != asked;
      asked = key;
      if (built == key) continue;
      if (moving && !neverBuilt) {  // (a build every frame of a drag: 40-90 ms each)
        stale = true;
        continue;
      }
      out.push_back({int(i), l, first + points * l, points});
      built = key;
    }
    if (marched_[i] != stale) marched_[i] = stale, writeMarched(i);
    first += points * lights;
  }
  return out;
}

void MeshFields::writeMarched(size_t instance) {
  // (Texel 9.w of the instance's record, in the mapped buffer: the last frame is done with it.)
  glm::vec4* record = static_cast<glm::vec4*>(instances_.mapped) + 1 + MESH_RECORD_TEXELS * (shapeCount + instance);
  record[9].w = marched_[instance] ? 1.0f : 0.0f;
}

}  // namespace hybrid
