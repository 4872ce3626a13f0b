#pragma once
// Pipeline and descriptor helpers: compute pipelines and the fullscreen-triangle graphics pipeline
// (dynamic rendering), descriptor layouts from a list of bindings.
#include <vulkan/vulkan.h>

#include <cstdint>
#include <vector>

#include "gpu/context.h"

namespace hybrid {

VkShaderModule createShaderModule(Context& ctx, const uint32_t* code, size_t bytes);

// An attachment for dynamic rendering: cleared to zero or loaded, always stored (NONE for
// read-only depth).
VkRenderingAttachmentInfo renderingAttachment(VkImageView view, VkImageLayout layout, VkAttachmentLoadOp load,
                                              VkAttachmentStoreOp store = VK_ATTACHMENT_STORE_OP_STORE);

struct Binding {
  uint32_t binding;
  VkDescriptorType type;
};

struct PipelineLayout {
  VkDescriptorSetLayout setLayout = VK_NULL_HANDLE;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  std::vector<Binding> bindings;
};
// `pushBytes`: a push-constant range of that size for the same stages (0: none).
PipelineLayout createPipelineLayout(Context& ctx, const std::vector<Binding>& bindings, VkShaderStageFlags stages,
                                    uint32_t pushBytes = 0);
void destroyPipelineLayout(Context& ctx, PipelineLayout& layout);

VkPipeline createComputePipeline(Context& ctx, VkPipelineLayout layout, const std::vector<uint32_t>& spirv);
// `specialization`: the values of constant_id 0, 1, ... (int each).
VkPipeline createComputePipeline(Context& ctx, VkPipelineLayout layout, const uint32_t* spirv, size_t bytes,
                                 const std::vector<int32_t>& specialization = {});

// A graphics pipeline for dynamic rendering (or, given `renderPass`, for its first subpass): triangle
// (or line) lists, viewport and scissor dynamic (and the cull mode, when `dynamicCull`), one blend
// state for every colour attachment.
struct GraphicsPipelineDesc {
  VkPipelineLayout layout;
  const uint32_t* vertex;
  size_t vertexBytes;
  const uint32_t* fragment;
  size_t fragmentBytes;
  std::vector<VkVertexInputBindingDescription> bindings;      // none: the fullscreen triangle
  std::vector<VkVertexInputAttributeDescription> attributes;
  std::vector<VkFormat> colorFormats;
  VkFormat depthFormat = VK_FORMAT_UNDEFINED;
  bool depthWrite = true;
  VkCompareOp depthCompare = VK_COMPARE_OP_GREATER_OR_EQUAL;  // reversed Z
  bool dynamicCull = false;
  bool premultipliedBlend = false;  // src ONE, dst ONE_MINUS_SRC_ALPHA, destination alpha kept
  VkPrimitiveTopology topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  VkRenderPass renderPass = VK_NULL_HANDLE;  // (the window's UI pass, which ImGui's backend draws in)
  std::vector<int32_t> fragmentSpecialization;  // the fragment shader's constant_id 0, 1, ... (int each)
};
VkPipeline createGraphicsPipeline(Context& ctx, const GraphicsPipelineDesc& desc);

void setViewport(VkCommandBuffer cmd, VkExtent2D extent);  // and the scissor, to the whole extent

// A descriptor pool sized for `sets` sets of the given layout.
VkDescriptorPool createDescriptorPool(Context& ctx, const std::vector<Binding>& bindings, uint32_t sets);
VkDescriptorSet allocateSet(Context& ctx, VkDescriptorPool pool, VkDescriptorSetLayout layout);

// Writes one set: buffers or image views per binding, in any order.
struct DescriptorWrites {
  std::vector<VkWriteDescriptorSet> writes;
  std::vector<VkDescriptorBufferInfo> buffers;
  std::vector<VkBufferView> texelViews;
  std::vector<VkDescriptorImageInfo> images;
  DescriptorWrites& buffer(uint32_t binding, VkBuffer buffer, VkDeviceSize size);  // uniform
  DescriptorWrites& storageBuffer(uint32_t binding, VkBuffer buffer);                // all of it
  DescriptorWrites& texelBuffer(uint32_t binding, VkBufferView view);  // uniform texel buffer
  DescriptorWrites& sampled(uint32_t binding, VkImageView view, VkSampler sampler, VkImageLayout layout);
  DescriptorWrites& storage(uint32_t binding, VkImageView view);
  void apply(Context& ctx, VkDescriptorSet set);

 private:
  struct Pending {
    uint32_t binding;
    VkDescriptorType type;
    int index;
  };
  std::vector<Pending> pending_;
};

}  // namespace hybrid
