#include "render/gpu_meshes.h"

#include <chrono>
#include <cmath>
#include <cstring>
#include <glm/gtc/matrix_transform.hpp>

#include "assets/gltf_import.h"

namespace hybrid {

namespace {

Buffer upload(Context& ctx, const void* data, size_t bytes, VkBufferUsageFlags usage) {
  Buffer staging = createBuffer(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true);
  std::memcpy(staging.mapped, data, bytes);
  Buffer b = createBuffer(ctx, bytes, usage | VK_BUFFER_USAGE_TRANSFER_DST_BIT, false);
  ctx.submitNow([&](VkCommandBuffer cmd) {
    VkBufferCopy region{0, 0, bytes};
    vkCmdCopyBuffer(cmd, staging.buffer, b.buffer, 1, &region);
  });
  destroyBuffer(ctx, staging);
  return b;
}

// An RGBA8 image with a full mip chain made by linear blits.
Image createTexture(Context& ctx, int w, int h, const uint8_t* rgba, bool srgb) {
  uint32_t levels = 1 + uint32_t(std::floor(std::log2(std::max(w, h))));
  Image img = createImage(ctx, {uint32_t(w), uint32_t(h)}, srgb ? VK_FORMAT_R8G8B8A8_SRGB : VK_FORMAT_R8G8B8A8_UNORM,
                          VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                          levels);

  size_t bytes = size_t(w) * h * 4;
  Buffer staging = createBuffer(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true);
  std::memcpy(staging.mapped, rgba, bytes);
  ctx.submitNow([&](VkCommandBuffer cmd) {
    auto barrier = [&](uint32_t level, VkImageLayout from, VkImageLayout to, VkAccessFlags2 src, VkAccessFlags2 dst) {
      VkImageSubresourceRange one{VK_IMAGE_ASPECT_COLOR_BIT, level, 1, 0, 1};
      bool sampled = to == VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
      imageBarrier(cmd, img, from, to, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, src,
                   sampled ? VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT : VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, dst, &one);
    };
    for (uint32_t l = 0; l < levels; ++l)
      barrier(l, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 0, VK_ACCESS_2_TRANSFER_WRITE_BIT);
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {uint32_t(w), uint32_t(h), 1};
    vkCmdCopyBufferToImage(cmd, staging.buffer, img.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
    int32_t mw = w, mh = h;
    for (uint32_t l = 1; l < levels; ++l) {
      barrier(l - 1, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
              VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
      VkImageBlit blit{};
      blit.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, l - 1, 0, 1};
      blit.srcOffsets[1] = {mw, mh, 1};
      mw = std::max(1, mw / 2), mh = std::max(1, mh / 2);
      blit.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, l, 0, 1};
      blit.dstOffsets[1] = {mw, mh, 1};
      vkCmdBlitImage(cmd, img.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, img.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                     1, &blit, VK_FILTER_LINEAR);
      barrier(l - 1, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
              VK_ACCESS_2_TRANSFER_READ_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
    }
    barrier(levels - 1, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
            VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
  });
  destroyBuffer(ctx, staging);
  return img;
}

VkSamplerAddressMode wrap(int gl) {
  return gl == 33071 ? VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE
         : gl == 33648 ? VK_SAMPLER_ADDRESS_MODE_MIRRORED_REPEAT : VK_SAMPLER_ADDRESS_MODE_REPEAT;
}

VkSampler createSampler(Context& ctx, const ModelTexture* t) {
  VkSamplerCreateInfo si{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  bool nearestMag = t && t->magFilter == 9728;
  bool nearestMin = t && (t->minFilter == 9728 || t->minFilter == 9984 || t->minFilter == 9986);
  si.magFilter = nearestMag ? VK_FILTER_NEAREST : VK_FILTER_LINEAR;
  si.minFilter = nearestMin ? VK_FILTER_NEAREST : VK_FILTER_LINEAR;
  si.mipmapMode = VK_SAMPLER_MIPMAP_MODE_LINEAR;
  si.addressModeU = wrap(t ? t->wrapS : 10497);
  si.addressModeV = wrap(t ? t->wrapT : 10497);
  si.addressModeW = VK_SAMPLER_ADDRESS_MODE_REPEAT;
  si.maxLod = (t && (t->minFilter == 9728 || t->minFilter == 9729)) ? 0.0f : VK_LOD_CLAMP_NONE;  // no mips asked
  VkSampler s;
  VK_CHECK(vkCreateSampler(ctx.device, &si, nullptr, &s));
  return s;
}

void packTransform(glm::vec4* rows, int k, const glm::mat3& m) {
  rows[2 * k] = glm::vec4(m[0][0], m[1][0], m[2][0], 0);
  rows[2 * k + 1] = glm::vec4(m[0][1], m[1][1], m[2][1], 0);
}

}  // namespace

std::string GpuMeshes::key(const Scene& scene, const SdfProgram& program) {
  std::string k;
  for (const MeshInstance& m : scene.meshes) k += m.file + "\n";
  if (scene.settings.meshFields) k += "fields " + std::to_string(scene.settings.meshFieldResolution);
  char shape[32];
  for (const auto& f : program.meshFields) k += (std::snprintf(shape, sizeof shape, " %p", (const void*)f.get()), shape);
  return k;
}

Image& GpuMeshes::texture(const ModelImage& image, bool srgb) {
  auto it = imageIndex_.find({&image, srgb});
  if (it != imageIndex_.end()) return images_[it->second];
  images_.push_back(createTexture(ctx_, image.width, image.height, image.rgba.data(), srgb));
  imageIndex_[{&image, srgb}] = images_.size() - 1;
  return images_.back();
}

Expected<std::unique_ptr<GpuMeshes>> GpuMeshes::create(Context& ctx, const Scene& scene, const SdfProgram& program,
                                                       VkBuffer frameUniforms, VkDescriptorSetLayout layout,
                                                       ModelCache& modelCache) {
  std::unique_ptr<GpuMeshes> g(new GpuMeshes(ctx));
  auto start = std::chrono::steady_clock::now();
  std::vector<std::shared_ptr<const Model>> models;
  std::map<std::string, size_t> byFile;
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    const std::string& file = scene.meshes[i].file;
    if (byFile.count(file)) continue;
    auto model = modelCache.get(file);
    if (!model) return Error{scene.path, "/meshes/" + std::to_string(i) + "/file", model.error().message()};
    byFile[file] = models.size();
    models.push_back(*model);
  }
  g->importMs_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

  uint8_t white[4] = {255, 255, 255, 255}, flat[4] = {128, 128, 255, 255};
  g->white_ = createTexture(ctx, 1, 1, white, false);
  g->flatNormal_ = createTexture(ctx, 1, 1, flat, false);
  size_t materialCount = 1;  // [0]: the glTF default material
  for (const auto& m : models) materialCount += m->materials.size();
  const VkDescriptorType ubo = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, tex = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  g->pool_ = createDescriptorPool(ctx, {{0, ubo}, {1, ubo}, {2, tex}, {3, tex}, {4, tex}, {5, tex}, {6, tex}},
                                  uint32_t(materialCount));
  g->samplers_.push_back(createSampler(ctx, nullptr));

  auto addMaterial = [&](const Model* model, const ModelMaterial& m) {
    gpu::GpuMaterial u{};
    u.baseColor = m.baseColor;
    u.emissive = glm::vec4(m.emissive, m.alpha == ModelMaterial::Alpha::opaque ? 0.0f : m.alphaCutoff);
    u.factors = glm::vec4(m.metallic, m.roughness, m.normalTexture.scale, m.occlusionTexture.texture >= 0 ? m.occlusionTexture.scale : 0.0f);
    u.texCoords = glm::vec4(m.baseColorTexture.texCoord, m.metallicRoughnessTexture.texCoord, m.normalTexture.texCoord,
                            m.occlusionTexture.texCoord);
    u.options = glm::vec4(m.emissiveTexture.texCoord, float(int(m.alpha)), 0, 0);
    const TextureRef* refs[5] = {&m.baseColorTexture, &m.metallicRoughnessTexture, &m.normalTexture, &m.occlusionTexture,
                                 &m.emissiveTexture};
    for (int k = 0; k < 5; ++k) packTransform(u.uvTransform, k, refs[k]->transform);
    GpuMaterialSet set;
    set.uniforms = createBuffer(ctx, sizeof u, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, true);
    std::memcpy(set.uniforms.mapped, &u, sizeof u);
    set.set = allocateSet(ctx, g->pool_, layout);
    DescriptorWrites w;
    w.buffer(MESH_BINDING_FRAME, frameUniforms, sizeof(gpu::FrameUniforms));
    w.buffer(MESH_BINDING_MATERIAL, set.uniforms.buffer, sizeof u);
    const bool srgb[5] = {true, false, false, false, true};
    const uint32_t bindings[5] = {MESH_BINDING_BASE_COLOR, MESH_BINDING_METAL_ROUGH, MESH_BINDING_NORMAL,
                                  MESH_BINDING_OCCLUSION, MESH_BINDING_EMISSIVE};
    for (int k = 0; k < 5; ++k) {
      const TextureRef& r = *refs[k];
      if (model && r.texture >= 0) {
        const ModelTexture& t = model->textures[r.texture];
        g->samplers_.push_back(createSampler(ctx, &t));
        w.sampled(bindings[k], g->texture(model->images[t.image], srgb[k]).view, g->samplers_.back(),
                  VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
      } else {
        w.sampled(bindings[k], (k == 2 ? g->flatNormal_ : g->white_).view, g->samplers_[0],
                  VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
      }
    }
    w.apply(ctx, set.set);
    g->materials_.push_back(std::move(set));
  };
  addMaterial(nullptr, ModelMaterial{});
  std::vector<int> materialBase;
  for (const auto& m : models) {
    materialBase.push_back(int(g->materials_.size()));
    for (const ModelMaterial& mat : m->materials) addMaterial(m.get(), mat);
  }

  // One vertex/index buffer per (model, mesh, primitive), shared by the instances drawing it.
  std::map<std::tuple<size_t, int, size_t>, std::pair<Buffer, Buffer>> uploaded;
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    size_t mi = byFile[scene.meshes[i].file];
    const Model& model = *models[mi];
    for (const ModelInstance& inst : model.instances)
      for (size_t p = 0; p < model.meshes[inst.mesh].primitives.size(); ++p) {
        const Primitive& prim = model.meshes[inst.mesh].primitives[p];
        if (prim.mode == "points") {  // (the mesh points pass)
          ModelMaterial m = prim.material >= 0 ? model.materials[prim.material] : ModelMaterial{};
          if (!prim.positions.empty()) g->pointSets_.push_back({int(i), inst.world, &prim, m});
          continue;
        }
        // Triangles, or lines.
        bool lines = prim.indices.empty();
        const std::vector<uint32_t>& indices = lines ? prim.lineIndices : prim.indices;
        if (indices.empty()) continue;
        auto key = std::make_tuple(mi, inst.mesh, p);
        if (!uploaded.count(key)) {
          std::vector<MeshVertex> v(prim.positions.size());
          for (size_t k = 0; k < v.size(); ++k) {
            v[k].position = prim.positions[k];
            v[k].normal = prim.normals[k];
            v[k].tangent = prim.tangents.empty() ? glm::vec4(0) : prim.tangents[k];
            v[k].uv0 = prim.uv0.empty() ? glm::vec2(0) : prim.uv0[k];
            v[k].uv1 = prim.uv1.empty() ? glm::vec2(0) : prim.uv1[k];
            v[k].color = prim.colors.empty() ? glm::vec4(1) : prim.colors[k];
          }
          uploaded[key] = {upload(ctx, v.data(), v.size() * sizeof(MeshVertex), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT),
                           upload(ctx, indices.data(), indices.size() * 4, VK_BUFFER_USAGE_INDEX_BUFFER_BIT)};
        }
        MeshDraw d;
        d.sceneInstance = int(i);
        d.modelWorld = inst.world;
        d.vertices = uploaded[key].first;
        d.indices = uploaded[key].second;
        d.indexCount = uint32_t(indices.size());
        d.lines = lines;
        d.material = prim.material >= 0 ? materialBase[mi] + prim.material : 0;
        d.doubleSided = prim.material >= 0 && model.materials[prim.material].doubleSided;
        d.blend = prim.material >= 0 && model.materials[prim.material].alpha == ModelMaterial::Alpha::blend;
        g->triangles_ += prim.indices.size() / 3;
        g->draws_.push_back(d);
      }
  }
  if (!g->pointSets_.empty()) g->models_ = models;
  // Buffers are shared between draws; keep one owner list.
  for (auto& [k, b] : uploaded) g->ownedBuffers_.push_back(b.first), g->ownedBuffers_.push_back(b.second);
  if (scene.settings.meshFields || !program.meshFields.empty()) {
    std::vector<std::string> files(byFile.size());
    for (auto& [file, index] : byFile) files[index] = file;
    auto fields = MeshFields::create(ctx, scene, scene.settings.meshFields ? models : std::vector<std::shared_ptr<const Model>>{}, files,
                                     program.meshFields);
    if (!fields) return fields.error();
    if ((*fields)->instanceCount() > 0 || !program.meshFields.empty()) g->fields_ = std::move(*fields);
  }
  return g;
}

GpuMeshes::~GpuMeshes() {
  vkDeviceWaitIdle(ctx_.device);
  fields_.reset();
  for (Buffer& b : ownedBuffers_) destroyBuffer(ctx_, b);
  for (GpuMaterialSet& m : materials_) destroyBuffer(ctx_, m.uniforms);
  for (Image& i : images_) destroyImage(ctx_, i);
  destroyImage(ctx_, white_);
  destroyImage(ctx_, flatNormal_);
  for (VkSampler s : samplers_) vkDestroySampler(ctx_.device, s, nullptr);
  if (pool_) vkDestroyDescriptorPool(ctx_.device, pool_, nullptr);
}

size_t GpuMeshes::points() const {
  size_t n = 0;
  for (const MeshPointSet& s : pointSets_) n += s.primitive->positions.size();
  return n;
}

gpu::MeshPush meshPush(const Scene& scene, const MeshDraw& draw) {
  const MeshInstance& mi = scene.meshes[draw.sceneInstance];
  glm::mat4 instance = glm::mat4(rotationFromDegrees(mi.rotationDeg)) * glm::scale(glm::mat4(1), glm::vec3(mi.scale));
  // Camera-relative in double: large world coordinates lose no precision before the subtraction.
  glm::dmat4 world = glm::dmat4(instance) * glm::dmat4(draw.modelWorld);
  world[3] += glm::dvec4(mi.position - scene.camera.position, 0.0);
  gpu::MeshPush push;
  push.world = glm::mat4(world);
  push.normalMatrix = glm::mat4(glm::transpose(glm::inverse(glm::mat3(world))));
  // (Its unused corner: the instance's object for the temporal pass's per-object motion, after
  // the top-level SDF nodes.)
  push.normalMatrix[3][3] = float(scene.sdf.size() + size_t(draw.sceneInstance));
  return push;
}

}  // namespace hybrid
