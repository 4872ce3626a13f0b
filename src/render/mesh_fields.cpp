#include "render/mesh_fields.h"

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <glm/gtc/packing.hpp>
#include <glm/gtc/type_precision.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <map>

#include "core/log.h"
#include "render/brick_texels.h"
#include "scene/camera.h"
#include "scene/sdf_node.h"
#include "shaders/shared/bindings.h"

namespace hybrid {
namespace {

constexpr int kStored = BrickVolume::kStored;
static_assert(kStored == MESH_BRICK_STORED);

float srgbToLinear(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }

// What a reflection of the mesh shows: its first material, the base colour texture averaged.
void flatMaterial(const Model& model, const ModelMesh& mesh, MeshFields::Field& f) {
  for (const Primitive& p : mesh.primitives) {
    if (p.material < 0 || p.indices.empty()) continue;
    const ModelMaterial& m = model.materials[p.material];
    glm::vec3 c(m.baseColor);
    if (m.baseColorTexture.texture >= 0) {
      const ModelImage& img = model.images[model.textures[m.baseColorTexture.texture].image];
      glm::dvec3 sum(0);
      size_t n = size_t(img.width) * img.height;
      for (size_t i = 0; i < n; ++i)
        for (int k = 0; k < 3; ++k) sum[k] += srgbToLinear(img.rgba[4 * i + k] / 255.0f);
      if (n) c *= glm::vec3(sum / double(n));
    }
    f.albedoMetallic = glm::vec4(c, m.metallic);
    f.roughness = m.roughness;
    return;
  }
}

// One line per bake, rewritten in place on a terminal.
struct BakeProgress {
  std::string what;
  bool tty = isatty(STDERR_FILENO);
  int shown = -1;
  void operator()(float fraction) {
    int percent = int(fraction * 100);
    if (!tty || percent == shown) return;
    shown = percent;
    std::fprintf(stderr, "\r%s: %3d%%", what.c_str(), percent);
    std::fflush(stderr);
  }
  void done(const MeshSdf& sdf) {
    if (tty) std::fprintf(stderr, "\r\033[K");
    HYBRID_INFO("%s: %s (%zu bricks, %.1f MiB, %s)", what.c_str(),
                sdf.fromCache ? "from the cache" : ("baked in " + std::to_string(int(sdf.bakeMs)) + " ms").c_str(),
                sdf.volume.brickCount(), sdf.volume.bytes() / 1048576.0, sdf.closed ? "closed" : "open: a shell");
  }
};

}  // namespace

Expected<std::unique_ptr<MeshFields>> MeshFields::create(Context& ctx, const Scene& scene,
                                                         const std::vector<std::shared_ptr<const Model>>& models,
                                                         const std::vector<std::string>& files,
                                                         const std::vector<std::shared_ptr<const BrickVolume>>& shapes) {
  std::unique_ptr<MeshFields> g(new MeshFields(ctx));
  for (const auto& shape : shapes) g->fields.push_back({shape});
  g->shapeCount = shapes.size();
  std::map<std::pair<size_t, int>, int> fieldOf;  // (model, mesh) -> field
  MeshSdfSettings settings;
  settings.resolution = scene.settings.meshFieldResolution;
  std::string cache = defaultCacheDir();
  for (size_t i = 0; i < scene.meshes.size() && !models.empty(); ++i) {
    size_t mi = size_t(std::find(files.begin(), files.end(), scene.meshes[i].file) - files.begin());
    const Model& model = *models[mi];
    for (const ModelInstance& inst : model.instances) {
      auto key = std::make_pair(mi, inst.mesh);
      if (!fieldOf.count(key)) {
        std::vector<glm::vec3> positions;
        std::vector<uint32_t> indices;
        solidTriangles(model, inst.mesh, positions, indices);
        if (indices.empty()) {
          fieldOf[key] = -1;  // points, lines or see-through surfaces only: nothing to bake
          continue;
        }
        BakeProgress progress{"distance field of " + scene.meshes[i].file + " mesh " + std::to_string(inst.mesh) + " (" +
                              std::to_string(indices.size() / 3) + " triangles)"};
        auto sdf = bakeMeshSdfCached(positions, indices, settings, cache, std::ref(progress));
        if (!sdf) return Error{scene.path, "/meshes/" + std::to_string(i) + "/file", scene.meshes[i].file + ": mesh " +
                                                                                    std::to_string(inst.mesh) + ": " + sdf.error().what};
        progress.done(*sdf);
        Field f;
        f.volume = std::make_shared<const BrickVolume>(std::move(sdf->volume));
        flatMaterial(model, model.meshes[inst.mesh], f);
        fieldOf[key] = int(g->fields.size());
        g->fields.push_back(std::move(f));
      }
      if (fieldOf[key] >= 0) g->instances.push_back({int(i), fieldOf[key], inst.world});
    }
  }

  // Cells of every field in one buffer; bricks (kStored^3 values each) in another.
  std::vector<glm::vec2> cells;
  size_t bricks = 0;
  for (Field& f : g->fields) {
    f.cellBase = int(cells.size());
    f.brickBase = int(bricks);
    for (size_t c = 0; c < f.volume->cellBrick.size(); ++c) {
      int32_t b = f.volume->cellBrick[c];
      cells.emplace_back(b < 0 ? -1.0f : float(f.brickBase + b), f.volume->cellDistance[c]);
    }
    bricks += f.volume->brickCount();
  }
  if (cells.empty()) cells.emplace_back(-1.0f, 1e30f);
  size_t values = std::max<size_t>(bricks, 1) * kStored * kStored * kStored;
  if (values > ctx.properties.limits.maxTexelBufferElements)
    return Error{scene.path, "/meshes", "the meshes' distance fields need " + std::to_string(bricks) +
                                            " bricks, more than this device's texel buffers hold (lower mesh.field_resolution)"};
  g->bricks_ = createTexelBuffer(ctx, values * 8, VK_FORMAT_R16G16B16A16_SFLOAT);  // (render/brick_texels.h)
  glm::u16vec4* out = static_cast<glm::u16vec4*>(g->bricks_.mapped);
  std::memset(out, 0, values * 8);
  for (const Field& f : g->fields)
    packBrickTexels(*f.volume, 1.0f / f.volume->voxelSize, out + size_t(f.brickBase) * kStored * kStored * kStored);
  g->cells_ = createTexelBuffer(ctx, cells.size() * sizeof(glm::vec2), VK_FORMAT_R32G32_SFLOAT);
  std::memcpy(g->cells_.mapped, cells.data(), cells.size() * sizeof(glm::vec2));
  g->instances_ = createTexelBuffer(ctx, (1 + MESH_RECORD_TEXELS * std::max<size_t>(g->shapeCount + g->instances.size(), 1)) * 16,
                                    VK_FORMAT_R32G32B32A32_SFLOAT);
  g->allocateLightMaps(scene);
  g->writeInstances(scene);
  return g;
}

// A record: local-from-world rows, the field's box and cells, its scale to world and material, and
// its light maps' lattice.
static void writeRecord(glm::vec4* r, const glm::dmat4& world, const MeshFields::Field& f, float scale,
                        glm::vec4 lightMaps = glm::vec4(0)) {
  glm::dmat4 toLocal = glm::inverse(world);
  for (int row = 0; row < 3; ++row) r[row] = glm::vec4(toLocal[0][row], toLocal[1][row], toLocal[2][row], toLocal[3][row]);
  const BrickVolume& v = *f.volume;
  r[3] = glm::vec4(v.boxMin(), v.voxelSize);
  r[4] = glm::vec4(glm::vec3(v.cells), float(f.cellBase));
  r[5] = glm::vec4(glm::vec3(v.cellOrigin), scale);
  r[6] = f.albedoMetallic;
  r[7] = glm::vec4(f.roughness, v.voxelSize * scale, 0, 0);
  glm::dvec3 lo(v.boxMin()), hi = lo + glm::dvec3(v.cells) * (8.0 * v.voxelSize);
  glm::dvec3 centre = glm::dvec3(world * glm::dvec4(0.5 * (lo + hi), 1.0));
  double radius = 0;
  for (int k = 0; k < 8; ++k) {
    glm::dvec3 corner(k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z);
    radius = std::max(radius, glm::length(glm::dvec3(world * glm::dvec4(corner, 1.0)) - centre));
  }
  r[8] = glm::vec4(glm::vec3(centre), float(radius) * 1.0001f);
  r[9] = lightMaps;
}


void MeshFields::writeInstances(const Scene& scene) {
  std::vector<glm::vec4> t(1 + MESH_RECORD_TEXELS * std::max<size_t>(shapeCount + instances.size(), 1), glm::vec4(0));
  for (size_t k = 0; k < shapeCount; ++k)  // the SDF tree's nodes place them: identity here
    writeRecord(&t[1 + MESH_RECORD_TEXELS * k], glm::dmat4(1), fields[k], 1.0f);
  glm::dvec3 origin = renderOrigin(scene.camera);
  float maxVoxel = 0;
  const int lights = int(std::min<size_t>(scene.lights.size(), MAX_LIGHTS));  // (a light map each: render/mesh_light_maps.cpp)
  int firstMapTexel = 0;
  for (size_t i = 0; i < instances.size(); ++i) {
    const Instance& inst = instances[i];
    const Field& f = fields[inst.field];
    // (Relative to the render origin, as the SDF map's points.)
    glm::dmat4 world = instanceWorld(scene, i);
    world[3] -= glm::dvec4(origin, 0.0);
    float scale = float(smallestSingularValue(glm::dmat3(world)));
    glm::ivec3 lattice = lightMapLattice(i, lights);
    // (z: its object, as the G-buffer's aux.w has it: a pixel of it marches its field, not the map.)
    writeRecord(&t[1 + MESH_RECORD_TEXELS * (shapeCount + i)], world, f, scale,
                glm::vec4(float(lightMapSpacing(i, lights)), float(firstMapTexel),
                          float(scene.sdf.size() + size_t(inst.sceneInstance)), lightMapsMarched(i) ? 1.0f : 0.0f));
    firstMapTexel += lattice.x * lattice.y * lattice.z * lights;
    maxVoxel = std::max(maxVoxel, f.volume->voxelSize * scale);
  }
  t[0] = glm::vec4(float(instances.size()), maxVoxel, float(shapeCount), 0);
  header_ = t[0];
  std::memcpy(instances_.mapped, t.data(), t.size() * sizeof(glm::vec4));
}

glm::dmat4 MeshFields::instanceWorld(const Scene& scene, size_t i) const {
  const MeshInstance& mi = scene.meshes[instances[i].sceneInstance];
  return glm::translate(glm::dmat4(1.0), mi.position) *
         glm::dmat4(glm::mat4(rotationFromDegrees(mi.rotationDeg)) * glm::scale(glm::mat4(1), glm::vec3(mi.scale))) *
         glm::dmat4(instances[i].modelWorld);
}

MeshFields::~MeshFields() {
  vkDeviceWaitIdle(ctx_.device);
  destroyBuffer(ctx_, instances_);
  destroyBuffer(ctx_, cells_);
  destroyBuffer(ctx_, bricks_);
  destroyBuffer(ctx_, lightMap_);
  destroyBuffer(ctx_, lightScratch_);
}

EmptyMeshFields createEmptyMeshFields(Context& ctx) {
  EmptyMeshFields e;
  e.instances = createTexelBuffer(ctx, (1 + MESH_RECORD_TEXELS) * 16, VK_FORMAT_R32G32B32A32_SFLOAT);
  std::memset(e.instances.mapped, 0, (1 + MESH_RECORD_TEXELS) * 16);  // count 0
  e.cells = createTexelBuffer(ctx, sizeof(glm::vec2), VK_FORMAT_R32G32_SFLOAT);
  glm::vec2 none(-1.0f, 1e30f);
  std::memcpy(e.cells.mapped, &none, sizeof none);
  e.bricks = createTexelBuffer(ctx, 8, VK_FORMAT_R16G16B16A16_SFLOAT);
  std::memset(e.bricks.mapped, 0, 8);
  e.lightMap = createTexelBuffer(ctx, 8, VK_FORMAT_R32G32_UINT);
  std::memset(e.lightMap.mapped, 0, 8);
  return e;
}

void destroyEmptyMeshFields(Context& ctx, EmptyMeshFields& e) {
  destroyBuffer(ctx, e.instances);
  destroyBuffer(ctx, e.cells);
  destroyBuffer(ctx, e.bricks);
  destroyBuffer(ctx, e.lightMap);
  e = {};
}

}  // namespace hybrid
