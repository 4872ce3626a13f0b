#include "render/mesh_fields.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <glm/gtc/packing.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <map>

#include "core/log.h"
#include "gpu/vk_check.h"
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

// The smallest singular value of a: distances in local units times it never exceed world ones.
double smallestSingularValue(const glm::dmat3& a) {
  glm::dmat3 m = glm::transpose(a) * a;  // symmetric; eigenvalues by the trigonometric method
  double p1 = m[0][1] * m[0][1] + m[0][2] * m[0][2] + m[1][2] * m[1][2];
  double q = (m[0][0] + m[1][1] + m[2][2]) / 3;
  if (p1 < 1e-30 * q * q) return std::sqrt(std::max(0.0, std::min({m[0][0], m[1][1], m[2][2]})));
  double p2 = (m[0][0] - q) * (m[0][0] - q) + (m[1][1] - q) * (m[1][1] - q) + (m[2][2] - q) * (m[2][2] - q) + 2 * p1;
  double p = std::sqrt(p2 / 6);
  glm::dmat3 b = (m - q * glm::dmat3(1)) * (1 / p);
  double r = glm::clamp(glm::determinant(b) / 2, -1.0, 1.0);
  double phi = std::acos(r) / 3;
  double smallest = q + 2 * p * std::cos(phi + 2 * M_PI / 3);
  return std::sqrt(std::max(0.0, smallest));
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

Expected<std::unique_ptr<MeshFields>> MeshFields::create(Context& ctx, const Scene& scene, const std::vector<Model>& models,
                                                         const std::vector<std::string>& files) {
  std::unique_ptr<MeshFields> g(new MeshFields(ctx));
  auto start = std::chrono::steady_clock::now();
  std::map<std::pair<size_t, int>, int> fieldOf;  // (model, mesh) -> field
  MeshSdfSettings settings;
  settings.resolution = scene.settings.meshFieldResolution;
  std::string cache = defaultCacheDir();
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    size_t mi = size_t(std::find(files.begin(), files.end(), scene.meshes[i].file) - files.begin());
    const Model& model = models[mi];
    for (const ModelInstance& inst : model.instances) {
      auto key = std::make_pair(mi, inst.mesh);
      if (!fieldOf.count(key)) {
        std::vector<glm::vec3> positions;
        std::vector<uint32_t> indices;
        for (const Primitive& p : model.meshes[inst.mesh].primitives) {
          // Blended and alpha-tested surfaces are not solid where they are see-through: only opaque
          // ones occlude (a field of their triangles would shadow through the holes).
          if (p.material >= 0 && model.materials[p.material].alpha != ModelMaterial::Alpha::opaque) continue;
          uint32_t base = uint32_t(positions.size());
          positions.insert(positions.end(), p.positions.begin(), p.positions.end());
          for (uint32_t k : p.indices) indices.push_back(base + k);
        }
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
        f.volume = std::move(sdf->volume);
        flatMaterial(model, model.meshes[inst.mesh], f);
        fieldOf[key] = int(g->fields.size());
        g->fields.push_back(std::move(f));
      }
      if (fieldOf[key] >= 0) g->instances.push_back({int(i), fieldOf[key], inst.world});
    }
  }
  g->bakeMs_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

  // Cells of every field in one buffer; bricks in one atlas of kStored^3 slots.
  std::vector<glm::vec2> cells;
  size_t bricks = 0;
  for (Field& f : g->fields) {
    f.cellBase = int(cells.size());
    f.brickBase = int(bricks);
    for (size_t c = 0; c < f.volume.cellBrick.size(); ++c) {
      int32_t b = f.volume.cellBrick[c];
      cells.emplace_back(b < 0 ? -1.0f : float(f.brickBase + b), f.volume.cellDistance[c]);
    }
    bricks += f.volume.brickCount();
  }
  if (cells.empty()) cells.emplace_back(-1.0f, 1e30f);
  uint32_t maxSlots = ctx.properties.limits.maxImageDimension3D / kStored;
  uint32_t side = std::max(1u, uint32_t(std::ceil(std::cbrt(double(std::max<size_t>(bricks, 1))))));
  side = std::min(side, maxSlots);
  uint32_t depth = uint32_t((std::max<size_t>(bricks, 1) + side * side - 1) / (side * side));
  if (depth > maxSlots)
    return Error{scene.path, "/meshes", "the meshes' distance fields need " + std::to_string(bricks) +
                                            " bricks, more than this device's 3D images hold (lower mesh.field_resolution)"};
  g->slotsPerRow_ = glm::ivec2(side, side);
  VkExtent3D extent{side * kStored, side * kStored, depth * kStored};
  size_t texels = size_t(extent.width) * extent.height * extent.depth;
  Buffer staging = createBuffer(ctx, texels * 2, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true);
  uint16_t* out = static_cast<uint16_t*>(staging.mapped);
  std::memset(out, 0, texels * 2);
  for (const Field& f : g->fields)
    for (size_t b = 0; b < f.volume.brickCount(); ++b) {
      size_t slot = f.brickBase + b;
      glm::uvec3 at(slot % side, (slot / side) % side, slot / (side * side));
      at *= kStored;
      const float* v = &f.volume.values[b * kStored * kStored * kStored];
      for (int z = 0; z < kStored; ++z)
        for (int y = 0; y < kStored; ++y)
          for (int x = 0; x < kStored; ++x)
            out[(size_t(at.z + z) * extent.height + (at.y + y)) * extent.width + (at.x + x)] =
                glm::packHalf1x16(*v++ / f.volume.voxelSize);
    }
  g->atlas_ = createImage3D(ctx, extent, VK_FORMAT_R16_SFLOAT, VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT);
  Image& atlas = g->atlas_;
  ctx.submitNow([&](VkCommandBuffer cmd) {
    imageBarrier(cmd, atlas, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, 0,
                 VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = extent;
    vkCmdCopyBufferToImage(cmd, staging.buffer, atlas.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
    imageBarrier(cmd, atlas, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                 VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                 VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
  });
  destroyBuffer(ctx, staging);
  g->cells_ = createTexelBuffer(ctx, cells.size() * sizeof(glm::vec2), VK_FORMAT_R32G32_SFLOAT);
  std::memcpy(g->cells_.mapped, cells.data(), cells.size() * sizeof(glm::vec2));
  g->instances_ = createTexelBuffer(ctx, (1 + MESH_RECORD_TEXELS * std::max<size_t>(g->instances.size(), 1)) * 16,
                                    VK_FORMAT_R32G32B32A32_SFLOAT);
  VkSamplerCreateInfo si{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  si.magFilter = si.minFilter = VK_FILTER_LINEAR;  // trilinear within a brick (its apron holds the neighbours)
  si.addressModeU = si.addressModeV = si.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  VK_CHECK(vkCreateSampler(ctx.device, &si, nullptr, &g->sampler_));
  g->bytes_ = texels * 2 + cells.size() * sizeof(glm::vec2);
  g->writeInstances(scene);
  return g;
}

void MeshFields::writeInstances(const Scene& scene) {
  std::vector<glm::vec4> t(1 + MESH_RECORD_TEXELS * std::max<size_t>(instances.size(), 1), glm::vec4(0));
  glm::dvec3 origin = renderOrigin(scene.camera);
  float maxVoxel = 0;
  for (size_t i = 0; i < instances.size(); ++i) {
    const Instance& inst = instances[i];
    const Field& f = fields[inst.field];
    const MeshInstance& mi = scene.meshes[inst.sceneInstance];
    // World (relative to the render origin, as the SDF map's points) from the mesh's local space.
    glm::dmat4 world = glm::dmat4(glm::mat4(rotationFromDegrees(mi.rotationDeg)) * glm::scale(glm::mat4(1), glm::vec3(mi.scale))) *
                       glm::dmat4(inst.modelWorld);
    world[3] += glm::dvec4(mi.position - origin, 0.0);
    glm::dmat4 toLocal = glm::inverse(world);
    double scale = smallestSingularValue(glm::dmat3(world));
    glm::vec4* r = &t[1 + MESH_RECORD_TEXELS * i];
    for (int row = 0; row < 3; ++row)
      r[row] = glm::vec4(toLocal[0][row], toLocal[1][row], toLocal[2][row], toLocal[3][row]);
    const BrickVolume& v = f.volume;
    r[3] = glm::vec4(v.boxMin(), v.voxelSize);
    r[4] = glm::vec4(glm::vec3(v.cells), float(f.cellBase));
    r[5] = glm::vec4(glm::vec3(v.cellOrigin), float(scale));
    r[6] = f.albedoMetallic;
    r[7] = glm::vec4(f.roughness, v.voxelSize * float(scale), 0, 0);
    maxVoxel = std::max(maxVoxel, v.voxelSize * float(scale));
  }
  t[0] = glm::vec4(float(instances.size()), maxVoxel, float(slotsPerRow_.x), float(slotsPerRow_.y));
  std::memcpy(instances_.mapped, t.data(), t.size() * sizeof(glm::vec4));
}

MeshFields::~MeshFields() {
  vkDeviceWaitIdle(ctx_.device);
  destroyBuffer(ctx_, instances_);
  destroyBuffer(ctx_, cells_);
  destroyImage(ctx_, atlas_);
  if (sampler_) vkDestroySampler(ctx_.device, sampler_, nullptr);
}

EmptyMeshFields createEmptyMeshFields(Context& ctx) {
  EmptyMeshFields e;
  e.instances = createTexelBuffer(ctx, (1 + MESH_RECORD_TEXELS) * 16, VK_FORMAT_R32G32B32A32_SFLOAT);
  std::memset(e.instances.mapped, 0, (1 + MESH_RECORD_TEXELS) * 16);  // count 0
  e.cells = createTexelBuffer(ctx, sizeof(glm::vec2), VK_FORMAT_R32G32_SFLOAT);
  glm::vec2 none(-1.0f, 1e30f);
  std::memcpy(e.cells.mapped, &none, sizeof none);
  e.atlas = createImage3D(ctx, {1, 1, 1}, VK_FORMAT_R16_SFLOAT, VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT);
  Image& atlas = e.atlas;
  ctx.submitNow([&](VkCommandBuffer cmd) {
    imageBarrier(cmd, atlas, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, 0,
                 VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
    VkClearColorValue zero{};
    VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    vkCmdClearColorImage(cmd, atlas.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &zero, 1, &range);
    imageBarrier(cmd, atlas, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                 VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                 VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
  });
  VkSamplerCreateInfo si{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  si.magFilter = si.minFilter = VK_FILTER_NEAREST;
  si.addressModeU = si.addressModeV = si.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  VK_CHECK(vkCreateSampler(ctx.device, &si, nullptr, &e.sampler));
  return e;
}

void destroyEmptyMeshFields(Context& ctx, EmptyMeshFields& e) {
  destroyBuffer(ctx, e.instances);
  destroyBuffer(ctx, e.cells);
  destroyImage(ctx, e.atlas);
  if (e.sampler) vkDestroySampler(ctx.device, e.sampler, nullptr);
  e = {};
}

}  // namespace hybrid
