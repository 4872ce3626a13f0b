#include "render/mesh_points.h"

#include <algorithm>
#include <cstring>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "scene/sdf_node.h"

namespace hybrid {

MeshPoints::~MeshPoints() {
  destroyBuffer(ctx_, records_);
  destroyBuffer(ctx_, visibility_);
}

bool MeshPoints::write(const Scene& scene, const GpuMeshes* meshes, glm::dvec3 origin, VkExtent2D extent) {
  std::vector<glm::vec4> records;
  if (meshes)
    for (const MeshPointSet& set : meshes->pointSets()) {
      const MeshInstance& mi = scene.meshes[size_t(set.sceneInstance)];
      // In double: the instance's place, then relative to the render origin.
      glm::dmat4 world = glm::dmat4(glm::dmat3(rotationFromDegrees(mi.rotationDeg))) * glm::scale(glm::dmat4(1.0), glm::dvec3(mi.scale)) *
                         glm::dmat4(set.modelWorld);
      world[3] += glm::dvec4(mi.position - origin, 0.0);
      glm::mat3 normals = glm::transpose(glm::inverse(glm::mat3(world)));
      const Primitive& p = *set.primitive;
      const ModelMaterial& m = set.material;
      float object = float(scene.sdf.size() + size_t(set.sceneInstance));
      for (size_t k = 0; k < p.positions.size(); ++k) {
        glm::vec3 at(world * glm::dvec4(p.positions[k], 1.0));
        glm::vec3 base = glm::vec3(m.baseColor) * (p.colors.empty() ? glm::vec3(1.0f) : glm::vec3(p.colors[k]));
        records.push_back(glm::vec4(at, object));
        if (p.unlit || p.normals.empty()) {  // (as the mesh passes: a zero normal, the colour as emission)
          records.push_back(glm::vec4(0.0f, 0.0f, 0.0f, m.roughness));
          records.push_back(glm::vec4(0.0f));
          records.push_back(glm::vec4(base + m.emissive, 1.0f));
        } else {
          records.push_back(glm::vec4(glm::normalize(normals * p.normals[k]), m.roughness));
          records.push_back(glm::vec4(base, m.metallic));
          records.push_back(glm::vec4(m.emissive, 1.0f));
        }
      }
    }
  count_ = uint32_t(records.size() / 4);
  size_t bytes = std::max<size_t>(records.size(), 4) * sizeof(glm::vec4);
  bool made = false;
  if (records_.size < bytes) {
    made = true;
    vkDeviceWaitIdle(ctx_.device);
    destroyBuffer(ctx_, records_);
    records_ = createTexelBuffer(ctx_, bytes, VK_FORMAT_R32G32B32A32_SFLOAT);
  }
  if (!records.empty()) std::memcpy(records_.mapped, records.data(), records.size() * sizeof(glm::vec4));
  size_t pixels = count_ > 0 ? size_t(extent.width) * extent.height : 1;
  if (visibility_.size < pixels * sizeof(uint64_t)) {
    made = true;
    vkDeviceWaitIdle(ctx_.device);
    destroyBuffer(ctx_, visibility_);
    const VkBufferUsageFlags usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT |
                                     VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;
    visibility_ = createBuffer(ctx_, pixels * sizeof(uint64_t), usage, false);
    visibility_.view = createBufferView(ctx_, visibility_, VK_FORMAT_R32G32_UINT);
  }
  return made;
}

}  // namespace hybrid
