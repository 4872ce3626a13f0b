#include "gpu/pipelines.h"

#include <map>

namespace hybrid {

VkShaderModule createShaderModule(Context& ctx, const uint32_t* code, size_t bytes) {
  VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  ci.codeSize = bytes;
  ci.pCode = code;
  VkShaderModule m;
  VK_CHECK(vkCreateShaderModule(ctx.device, &ci, nullptr, &m));
  return m;
}

VkRenderingAttachmentInfo renderingAttachment(VkImageView view, VkImageLayout layout, VkAttachmentLoadOp load,
                                              VkAttachmentStoreOp store) {
  VkRenderingAttachmentInfo a{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  a.imageView = view;
  a.imageLayout = layout;
  a.loadOp = load;
  a.storeOp = store;
  return a;  // clearValue zero: reversed-Z far depth, the sky layer, black
}

PipelineLayout createPipelineLayout(Context& ctx, const std::vector<Binding>& bindings, VkShaderStageFlags stages,
                                    uint32_t pushBytes) {
  PipelineLayout pl;
  pl.bindings = bindings;
  std::vector<VkDescriptorSetLayoutBinding> b;
  for (const Binding& x : bindings) b.push_back({x.binding, x.type, 1, stages, nullptr});
  VkDescriptorSetLayoutCreateInfo li{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  li.bindingCount = uint32_t(b.size());
  li.pBindings = b.data();
  VK_CHECK(vkCreateDescriptorSetLayout(ctx.device, &li, nullptr, &pl.setLayout));
  VkPipelineLayoutCreateInfo pi{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  pi.setLayoutCount = 1;
  pi.pSetLayouts = &pl.setLayout;
  VkPushConstantRange push{stages, 0, pushBytes};
  if (pushBytes) pi.pushConstantRangeCount = 1, pi.pPushConstantRanges = &push;
  VK_CHECK(vkCreatePipelineLayout(ctx.device, &pi, nullptr, &pl.layout));
  return pl;
}

void destroyPipelineLayout(Context& ctx, PipelineLayout& pl) {
  if (pl.layout) vkDestroyPipelineLayout(ctx.device, pl.layout, nullptr);
  if (pl.setLayout) vkDestroyDescriptorSetLayout(ctx.device, pl.setLayout, nullptr);
  pl = {};
}

namespace {
// Constant_id i the i-th int of `values` (entries: room for them, kept alive with the info).
VkSpecializationInfo specializationInfo(const std::vector<int32_t>& values, std::vector<VkSpecializationMapEntry>& entries) {
  entries.clear();
  for (size_t i = 0; i < values.size(); ++i) entries.push_back({uint32_t(i), uint32_t(i * sizeof(int32_t)), sizeof(int32_t)});
  return VkSpecializationInfo{uint32_t(entries.size()), entries.data(), values.size() * sizeof(int32_t), values.data()};
}
}  // namespace

VkPipeline createComputePipeline(Context& ctx, VkPipelineLayout layout, const uint32_t* spirv, size_t bytes,
                                 const std::vector<int32_t>& specialization) {
  VkShaderModule module = createShaderModule(ctx, spirv, bytes);
  std::vector<VkSpecializationMapEntry> entries;
  VkSpecializationInfo si = specializationInfo(specialization, entries);
  VkComputePipelineCreateInfo ci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  ci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_COMPUTE_BIT, module, "main",
              specialization.empty() ? nullptr : &si};
  ci.layout = layout;
  VkPipeline p;
  VK_CHECK(vkCreateComputePipelines(ctx.device, VK_NULL_HANDLE, 1, &ci, nullptr, &p));
  vkDestroyShaderModule(ctx.device, module, nullptr);
  return p;
}

VkPipeline createComputePipeline(Context& ctx, VkPipelineLayout layout, const std::vector<uint32_t>& spirv) {
  return createComputePipeline(ctx, layout, spirv.data(), spirv.size() * 4);
}

VkPipeline createGraphicsPipeline(Context& ctx, const GraphicsPipelineDesc& d) {
  VkShaderModule vs = createShaderModule(ctx, d.vertex, d.vertexBytes);
  VkShaderModule fs = createShaderModule(ctx, d.fragment, d.fragmentBytes);
  std::vector<VkSpecializationMapEntry> entries;
  VkSpecializationInfo si = specializationInfo(d.fragmentSpecialization, entries);
  VkPipelineShaderStageCreateInfo stages[2] = {
      {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_VERTEX_BIT, vs, "main"},
      {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_FRAGMENT_BIT, fs, "main",
       d.fragmentSpecialization.empty() ? nullptr : &si}};
  VkPipelineVertexInputStateCreateInfo vertexInput{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  vertexInput.vertexBindingDescriptionCount = uint32_t(d.bindings.size());
  vertexInput.pVertexBindingDescriptions = d.bindings.data();
  vertexInput.vertexAttributeDescriptionCount = uint32_t(d.attributes.size());
  vertexInput.pVertexAttributeDescriptions = d.attributes.data();
  VkPipelineInputAssemblyStateCreateInfo assembly{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  assembly.topology = d.topology;
  VkPipelineViewportStateCreateInfo viewport{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  viewport.viewportCount = 1;
  viewport.scissorCount = 1;
  VkPipelineRasterizationStateCreateInfo raster{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  raster.cullMode = VK_CULL_MODE_NONE;
  raster.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;  // glTF winding; the projection's y flip keeps it
  raster.lineWidth = 1;
  VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
  VkPipelineDepthStencilStateCreateInfo depth{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
  depth.depthTestEnable = d.depthFormat != VK_FORMAT_UNDEFINED;
  depth.depthWriteEnable = depth.depthTestEnable && d.depthWrite;
  depth.depthCompareOp = d.depthCompare;
  std::vector<VkPipelineColorBlendAttachmentState> blends(d.colorFormats.size());
  for (auto& b : blends) {
    b.colorWriteMask = 0xf;
    if (!d.premultipliedBlend) continue;
    b.blendEnable = VK_TRUE;
    b.srcColorBlendFactor = VK_BLEND_FACTOR_ONE;
    b.dstColorBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
    b.colorBlendOp = VK_BLEND_OP_ADD;
    b.srcAlphaBlendFactor = VK_BLEND_FACTOR_ZERO;
    b.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
    b.alphaBlendOp = VK_BLEND_OP_ADD;
  }
  VkPipelineColorBlendStateCreateInfo blend{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  blend.attachmentCount = uint32_t(blends.size());
  blend.pAttachments = blends.data();
  VkDynamicState dyn[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR, VK_DYNAMIC_STATE_CULL_MODE};
  VkPipelineDynamicStateCreateInfo dynamic{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
  dynamic.dynamicStateCount = d.dynamicCull ? 3 : 2;
  dynamic.pDynamicStates = dyn;
  VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
  rendering.colorAttachmentCount = uint32_t(d.colorFormats.size());
  rendering.pColorAttachmentFormats = d.colorFormats.data();
  rendering.depthAttachmentFormat = d.depthFormat;
  VkGraphicsPipelineCreateInfo ci{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
  ci.pNext = d.renderPass ? nullptr : &rendering;
  ci.renderPass = d.renderPass;
  ci.stageCount = 2;
  ci.pStages = stages;
  ci.pVertexInputState = &vertexInput;
  ci.pInputAssemblyState = &assembly;
  ci.pViewportState = &viewport;
  ci.pRasterizationState = &raster;
  ci.pMultisampleState = &ms;
  ci.pDepthStencilState = &depth;
  ci.pColorBlendState = &blend;
  ci.pDynamicState = &dynamic;
  ci.layout = d.layout;
  VkPipeline p;
  VK_CHECK(vkCreateGraphicsPipelines(ctx.device, VK_NULL_HANDLE, 1, &ci, nullptr, &p));
  vkDestroyShaderModule(ctx.device, vs, nullptr);
  vkDestroyShaderModule(ctx.device, fs, nullptr);
  return p;
}

void setViewport(VkCommandBuffer cmd, VkExtent2D e) {
  VkViewport vp{0, 0, float(e.width), float(e.height), 0, 1};
  VkRect2D sc{{0, 0}, e};
  vkCmdSetViewport(cmd, 0, 1, &vp);
  vkCmdSetScissor(cmd, 0, 1, &sc);
}

VkDescriptorPool createDescriptorPool(Context& ctx, const std::vector<Binding>& bindings, uint32_t sets) {
  std::map<VkDescriptorType, uint32_t> counts;
  for (const Binding& b : bindings) counts[b.type] += sets;
  std::vector<VkDescriptorPoolSize> sizes;
  for (auto [type, n] : counts) sizes.push_back({type, n});
  VkDescriptorPoolCreateInfo ci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  ci.maxSets = sets;
  ci.poolSizeCount = uint32_t(sizes.size());
  ci.pPoolSizes = sizes.data();
  VkDescriptorPool pool;
  VK_CHECK(vkCreateDescriptorPool(ctx.device, &ci, nullptr, &pool));
  return pool;
}

VkDescriptorSet allocateSet(Context& ctx, VkDescriptorPool pool, VkDescriptorSetLayout layout) {
  VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  ai.descriptorPool = pool;
  ai.descriptorSetCount = 1;
  ai.pSetLayouts = &layout;
  VkDescriptorSet set;
  VK_CHECK(vkAllocateDescriptorSets(ctx.device, &ai, &set));
  return set;
}

DescriptorWrites& DescriptorWrites::buffer(uint32_t binding, VkBuffer b, VkDeviceSize size) {
  buffers.push_back({b, 0, size});
  pending_.push_back({binding, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, int(buffers.size() - 1)});
  return *this;
}
DescriptorWrites& DescriptorWrites::storageBuffer(uint32_t binding, VkBuffer b) {
  buffers.push_back({b, 0, VK_WHOLE_SIZE});
  pending_.push_back({binding, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, int(buffers.size() - 1)});
  return *this;
}
DescriptorWrites& DescriptorWrites::texelBuffer(uint32_t binding, VkBufferView view) {
  texelViews.push_back(view);
  pending_.push_back({binding, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, int(texelViews.size() - 1)});
  return *this;
}
DescriptorWrites& DescriptorWrites::sampled(uint32_t binding, VkImageView view, VkSampler sampler, VkImageLayout layout) {
  images.push_back({sampler, view, layout});
  pending_.push_back({binding, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, int(images.size() - 1)});
  return *this;
}
DescriptorWrites& DescriptorWrites::storage(uint32_t binding, VkImageView view) {
  images.push_back({VK_NULL_HANDLE, view, VK_IMAGE_LAYOUT_GENERAL});
  pending_.push_back({binding, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, int(images.size() - 1)});
  return *this;
}
void DescriptorWrites::apply(Context& ctx, VkDescriptorSet set) {
  writes.clear();
  for (const Pending& p : pending_) {
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    w.dstSet = set;
    w.dstBinding = p.binding;
    w.descriptorCount = 1;
    w.descriptorType = p.type;
    if (p.type == VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER || p.type == VK_DESCRIPTOR_TYPE_STORAGE_BUFFER)
      w.pBufferInfo = &buffers[p.index];
    else if (p.type == VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER) w.pTexelBufferView = &texelViews[p.index];
    else w.pImageInfo = &images[p.index];
    writes.push_back(w);
  }
  vkUpdateDescriptorSets(ctx.device, uint32_t(writes.size()), writes.data(), 0, nullptr);
}

}  // namespace hybrid
