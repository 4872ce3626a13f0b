#include "render/cloud_volumes.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "assets/cloud_nanovdb.h"
#include "assets/vdb_import.h"
#include "core/log.h"
#include "render/brick_texels.h"
#include "scene/camera.h"
#include "shaders/shared/bindings.h"

namespace hybrid {

Expected<std::unique_ptr<CloudVolumes>> CloudVolumes::create(Context& ctx, const Scene& scene) {
  std::unique_ptr<CloudVolumes> c(new CloudVolumes(ctx));
  if (scene.volumes.size() > MAX_CLOUD_VOLUMES)
    return Error{scene.path, "/volumes", std::to_string(scene.volumes.size()) + " volumes: at most " +
                                             std::to_string(MAX_CLOUD_VOLUMES) + " are drawn"};
  for (size_t i = 0; i < scene.volumes.size(); ++i) {
    const VolumeInstance& v = scene.volumes[i];
    std::string where = "/volumes/" + std::to_string(i);
    auto vdb = readVdb(v.file, v.grid, /*asDensity=*/true);
    if (!vdb) return Error{scene.path, where + "/file", vdb.error().message()};
    if (v.grid.empty()) {  // unnamed: the file's only float grid
      std::string floats;
      int count = 0;
      for (const VdbGridInfo& g : vdb->grids)
        if (g.valueType == "float") floats += (count++ ? ", '" : "'") + g.name + "'";
      if (count == 0) return Error{scene.path, where + "/file", v.file + ": holds no float grid to draw as a cloud"};
      if (count > 1)
        return Error{scene.path, where + "/grid", v.file + " holds several float grids (" + floats + "): name one"};
    }
    if (!vdb->loaded) return Error{scene.path, where + "/file", v.file + ": no grid was loaded"};
    if (vdb->loaded->fromLevelSet)
      HYBRID_INFO("%s: grid '%s' is a level set: drawn as the fog volume OpenVDB makes of it (1 inside)", v.file.c_str(),
                  vdb->loaded->info.name.c_str());
    c->volumes_.push_back(buildCloudVolume(*vdb->loaded));
    if (scene.settings.cloudLayout == "nanovdb") c->nanoGrids_.push_back(buildNanoGrid(*vdb->loaded));
  }
  c->upload();
  c->writeRecords(scene);
  return c;
}

std::unique_ptr<CloudVolumes> CloudVolumes::empty(Context& ctx) {
  std::unique_ptr<CloudVolumes> c(new CloudVolumes(ctx));
  c->upload();
  return c;
}

void CloudVolumes::upload() {
  constexpr size_t perBrick = size_t(BrickVolume::kStored) * BrickVolume::kStored * BrickVolume::kStored;
  std::vector<glm::vec2> cells;
  size_t bricks = 0;
  for (const CloudVolume& v : volumes_) {
    cellBase_.push_back(int(cells.size()));
    for (size_t k = 0; k < v.density.cellBrick.size(); ++k) {
      int32_t b = v.density.cellBrick[k];
      // (A brick's cell: its empty octants, crossed at once as an empty cell is.)
      cells.emplace_back(b < 0 ? -1.0f : float(bricks + size_t(b)),
                         b < 0 ? v.density.cellDistance[k] : float(brickEmptyOctants(v.density, size_t(b))));
    }
    bricks += v.density.brickCount();
  }
  if (cells.empty()) cells.emplace_back(-1.0f, 1e30f);
  cells_ = createTexelBuffer(ctx_, cells.size() * sizeof(glm::vec2), VK_FORMAT_R32G32_SFLOAT);
  std::memcpy(cells_.mapped, cells.data(), cells.size() * sizeof(glm::vec2));
  size_t texels = std::max<size_t>(bricks, 1) * perBrick;
  bricks_ = createTexelBuffer(ctx_, texels * 8, VK_FORMAT_R16G16B16A16_SFLOAT);
  auto* out = static_cast<glm::u16vec4*>(bricks_.mapped);
  std::memset(out, 0, texels * 8);
  for (const CloudVolume& v : volumes_) {
    packBrickTexels(v.density, 1.0f, out);
    out += v.density.brickCount() * perBrick;
  }
  std::vector<uint32_t> nano;
  for (const std::vector<uint32_t>& g : nanoGrids_) nanoBase_.push_back(uint32_t(nano.size())), nano.insert(nano.end(), g.begin(), g.end());
  if (nano.empty()) nano.push_back(0);
  nano_ = createTexelBuffer(ctx_, nano.size() * 4, VK_FORMAT_R32_UINT);
  std::memcpy(nano_.mapped, nano.data(), nano.size() * 4);
  records_ = createTexelBuffer(ctx_, std::max<size_t>(volumes_.size(), 1) * CLOUD_RECORD_TEXELS * 16,
                               VK_FORMAT_R32G32B32A32_SFLOAT);
  std::memset(records_.mapped, 0, std::max<size_t>(volumes_.size(), 1) * CLOUD_RECORD_TEXELS * 16);
  allocateLightMaps(0, 1);  // (none until a scene asks: the buffers of one texel, for the bindings)
}

namespace {
int sunCount(const Scene& scene) {
  int suns = 0;
  for (size_t i = 0; i < scene.lights.size() && i < MAX_LIGHTS; ++i) suns += scene.lights[i].type == Light::Type::directional;
  return suns;
}
}  // namespace

glm::ivec3 CloudVolumes::lattice(size_t volume, int spacing) const {
  return volumes_[volume].density.cells * (BrickVolume::kBrick / spacing) + 1;  // (spacing divides a brick)
}

size_t CloudVolumes::lightMapTexels(const Scene& scene) const {
  if (!samplingOf(scene.settings).cloudLightMap) return 0;
  size_t texels = 0;
  for (size_t i = 0; i < volumes_.size(); ++i) {
    glm::ivec3 n = lattice(i, scene.settings.cloudLightMapVoxels);
    texels += size_t(n.x) * n.y * n.z;
  }
  return texels * size_t(sunCount(scene));
}

void CloudVolumes::allocateLightMaps(const Scene& scene) {
  size_t largest = 1;  // (the scratch holds one map's lattice at a time)
  for (size_t i = 0; i < volumes_.size(); ++i) {
    glm::ivec3 n = lattice(i, scene.settings.cloudLightMapVoxels);
    largest = std::max(largest, size_t(n.x) * n.y * n.z);
  }
  allocateLightMaps(lightMapTexels(scene), largest);
}

void CloudVolumes::allocateLightMaps(size_t texels, size_t largest) {
  destroyBuffer(ctx_, lightMap_);
  destroyBuffer(ctx_, lightScratch_);
  lightMapCapacity_ = texels;
  lightMap_ = createBuffer(ctx_, std::max<size_t>(lightMapCapacity_, 1) * 8,
                           VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT, false);
  lightMap_.view = createBufferView(ctx_, lightMap_, VK_FORMAT_R16G16B16A16_SFLOAT);
  lightScratch_ = createBuffer(ctx_, largest * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, false);
  lightMapBuiltFor_.clear();  // (nothing in the new buffer yet)
}

std::vector<CloudVolumes::LightMapBuild> CloudVolumes::staleLightMaps(const Scene& scene) {
  std::vector<LightMapBuild> out;
  if (lightMapCapacity_ == 0) return out;
  int suns = sunCount(scene), spacing = scene.settings.cloudLightMapVoxels;
  lightMapBuiltFor_.resize(volumes_.size() * size_t(suns), glm::vec4(0.0f));
  int first = 0;
  for (size_t i = 0; i < volumes_.size() && i < worldFromIndex_.size(); ++i) {
    glm::ivec3 n = lattice(i, spacing);
    int points = n.x * n.y * n.z;
    glm::dmat3 indexFromWorld = glm::inverse(glm::dmat3(worldFromIndex_[i]));
    int sun = 0;
    for (size_t k = 0; k < scene.lights.size() && k < MAX_LIGHTS; ++k) {
      if (scene.lights[k].type != Light::Type::directional) continue;
      glm::vec3 toLight = -glm::normalize(scene.lights[k].direction);
      glm::vec4 key(glm::vec3(indexFromWorld * glm::dvec3(toLight)), float(spacing));
      glm::vec4& built = lightMapBuiltFor_[i * size_t(suns) + size_t(sun)];
      if (built != key) out.push_back({int(i), first + points * sun, points, toLight});
      built = key;
      ++sun;
    }
    first += points * suns;
  }
  return out;
}

void CloudVolumes::writeRecords(const Scene& scene) {
  glm::dvec3 origin = renderOrigin(scene.camera);
  std::vector<glm::vec4> t(std::max<size_t>(volumes_.size(), 1) * CLOUD_RECORD_TEXELS, glm::vec4(0));
  worldFromIndex_.assign(volumes_.size(), glm::dmat4(1));
  const int steps = samplingOf(scene.settings).cloudSteps;
  int firstMapTexel = 0;
  for (size_t i = 0; i < volumes_.size() && i < scene.volumes.size(); ++i) {
    const CloudVolume& v = volumes_[i];
    const VolumeInstance& inst = scene.volumes[i];
    glm::dmat4 world = cloudWorldFromIndex(inst, v.gridIndexToWorld);
    worldFromIndex_[i] = world;
    world[3] -= glm::dvec4(origin, 0.0);  // (in double: small floats near the camera)
    glm::dmat4 index = glm::inverse(world);
    glm::vec4* r = &t[i * CLOUD_RECORD_TEXELS];
    for (int row = 0; row < 3; ++row) r[row] = glm::vec4(index[0][row], index[1][row], index[2][row], index[3][row]);
    const BrickVolume& d = v.density;
    r[3] = glm::vec4(glm::vec3(d.cells), float(cellBase_[i]));
    r[4] = glm::vec4(glm::vec3(d.cellOrigin), float(steps));
    r[5] = glm::vec4(inst.density, inst.albedo, inst.phaseG, 0.0f);
    int spacing = scene.settings.cloudLightMapVoxels;
    glm::ivec3 n = lattice(i, spacing);
    int points = n.x * n.y * n.z;
    r[6] = glm::vec4(glm::vec3(n), float(spacing));
    uint32_t nanoBase = i < nanoBase_.size() ? nanoBase_[i] : 0u;
    float nanoBits;  // (the word offset of its NanoVDB grid, bit for bit)
    std::memcpy(&nanoBits, &nanoBase, 4);
    r[7] = glm::vec4(float(firstMapTexel), float(points), nanoBits, 0.0f);
    firstMapTexel += points * sunCount(scene);
  }
  std::memcpy(records_.mapped, t.data(), t.size() * sizeof(glm::vec4));
}

std::vector<CloudVolumes::Dispatch> CloudVolumes::dispatches(const Scene& scene, VkExtent2D extent) const {
  CameraBasis cam = cameraBasis(scene.camera, int(extent.width), int(extent.height));
  std::vector<Dispatch> out;
  for (size_t i = 0; i < volumes_.size() && i < worldFromIndex_.size(); ++i) {
    const BrickVolume& d = volumes_[i].density;
    if (d.cellBrick.empty()) continue;
    glm::dvec3 lo = glm::dvec3(d.cellOrigin) - 0.5, hi = glm::dvec3(d.cellOrigin + BrickVolume::kBrick * d.cells) - 0.5;
    // The box cut by the near plane: its corners in front of it and where its edges cross it
    // bound what the box covers on screen (a box reaching behind the camera covers only what lies
    // in front, often a small part of the screen).
    glm::dvec3 rel[8];
    double z[8];
    for (int k = 0; k < 8; ++k) {
      glm::dvec3 corner((k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z);
      rel[k] = glm::dvec3(worldFromIndex_[i] * glm::dvec4(corner, 1.0)) - cam.position;
      z[k] = glm::dot(rel[k], cam.forward);
    }
    glm::dvec2 pmin(1e300), pmax(-1e300);
    auto cover = [&](glm::dvec3 r, double depth) {
      glm::dvec2 ndc(glm::dot(r, cam.right) / (depth * cam.tanHalfFov * cam.aspect), glm::dot(r, cam.up) / (depth * cam.tanHalfFov));
      glm::dvec2 pixel((ndc.x + 1) * 0.5 * extent.width, (1 - ndc.y) * 0.5 * extent.height);
      pmin = glm::min(pmin, pixel), pmax = glm::max(pmax, pixel);
    };
    for (int k = 0; k < 8; ++k) {
      if (z[k] >= cam.near) cover(rel[k], z[k]);
      for (int axis = 1; axis < 8; axis <<= 1) {  // (each edge once: from its corner without the bit)
        int m = k | axis;
        if (m == k || (z[k] >= cam.near) == (z[m] >= cam.near)) continue;
        double u = (cam.near - z[k]) / (z[m] - z[k]);
        cover(glm::mix(rel[k], rel[m], u), cam.near);
      }
    }
    if (pmin.x > pmax.x) continue;  // wholly behind the near plane
    glm::ivec2 first(0), last(int(extent.width) - 1, int(extent.height) - 1);
    glm::dvec2 lowest = glm::max(glm::floor(pmin) - 1.0, glm::dvec2(first)), highest = glm::min(glm::ceil(pmax) + 1.0, glm::dvec2(last));
    first = glm::ivec2(lowest), last = glm::ivec2(highest);
    if (glm::any(glm::lessThan(last, first))) continue;  // off screen
    out.push_back({first, last - first + 1});
  }
  return out;
}

CloudVolumes::SkyMapView CloudVolumes::skyMapView(const Scene& scene) const {
  const double pi = 3.14159265358979;
  glm::dvec3 eye = cameraBasis(scene.camera, 1, 1).position;
  std::vector<std::pair<glm::dvec3, double>> spheres;  // (centre from the eye, radius)
  for (size_t i = 0; i < volumes_.size() && i < worldFromIndex_.size(); ++i) {
    const BrickVolume& d = volumes_[i].density;
    glm::dvec3 lo = glm::dvec3(d.cellOrigin) - 0.5, hi = lo + glm::dvec3(BrickVolume::kBrick * d.cells);
    glm::dvec3 centre(worldFromIndex_[i] * glm::dvec4(0.5 * (lo + hi), 1.0));
    double radius = glm::length(glm::dvec3(worldFromIndex_[i] * glm::dvec4(hi, 1.0)) - centre);
    for (int k = 0; k < 8; ++k) {  // (a rotated or sheared box: its farthest corner)
      glm::dvec3 corner((k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z);
      radius = std::max(radius, glm::length(glm::dvec3(worldFromIndex_[i] * glm::dvec4(corner, 1.0)) - centre));
    }
    spheres.push_back({centre - eye, radius});
  }
  SkyMapView view{glm::dvec4(0.0, pi, -pi / 2, pi / 2), 1e6};
  if (spheres.empty()) return view;
  glm::dvec3 mean(0.0);
  double distance = 0;
  for (auto& [c, r] : spheres) mean += glm::normalize(c), distance += glm::length(c);
  view.radius = std::max(distance / double(spheres.size()), 1.0);
  double centre = std::atan2(mean.x, -mean.z), half = 0, low = pi / 2, high = -pi / 2;
  for (auto& [c, r] : spheres) {
    double length = glm::length(c);
    if (length <= r * 1.01) return view;  // (inside or at a cloud's sphere: every direction)
    double spread = std::asin(r / length), elevation = std::asin(glm::clamp(c.y / length, -1.0, 1.0));
    double azimuth = std::remainder(std::atan2(c.x, -c.z) - centre, 2 * pi);
    // (Near a pole the azimuth's spread grows without bound: all of it.)
    double cosine = std::cos(std::min(std::abs(elevation) + spread, pi / 2));
    half = std::max(half, std::abs(azimuth) + (cosine > std::sin(spread) ? std::asin(std::sin(spread) / cosine) : pi));
    low = std::min(low, elevation - spread), high = std::max(high, elevation + spread);
  }
  view.bounds = glm::dvec4(centre, std::min(half, pi), std::max(low, -pi / 2), std::min(high, pi / 2));
  return view;
}

CloudVolumes::~CloudVolumes() {
  destroyBuffer(ctx_, records_);
  destroyBuffer(ctx_, cells_);
  destroyBuffer(ctx_, bricks_);
  destroyBuffer(ctx_, lightMap_);
  destroyBuffer(ctx_, lightScratch_);
  destroyBuffer(ctx_, nano_);
}

}  // namespace hybrid
