#include "render/mesh_passes.h"

#include <algorithm>

#include "render/static_shaders.h"

namespace hybrid {

namespace {

enum class MeshPass { depth, gbuffer, forward };

VkPipeline createMeshPipeline(Context& ctx, VkPipelineLayout layout, StaticSpirv vs, StaticSpirv fs, MeshPass pass) {
  bool gbuffer = pass != MeshPass::depth;  // the vertex stage and attributes of the G-buffer pass
  VkShaderModule v = createShaderModule(ctx, vs.code, vs.bytes), f = createShaderModule(ctx, fs.code, fs.bytes);
  VkPipelineShaderStageCreateInfo stages[2] = {
      {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_VERTEX_BIT, v, "main"},
      {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_FRAGMENT_BIT, f, "main"}};
  VkVertexInputBindingDescription binding{0, sizeof(MeshVertex), VK_VERTEX_INPUT_RATE_VERTEX};
  VkVertexInputAttributeDescription attributes[] = {
      {0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(MeshVertex, position)},
      {1, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(MeshVertex, normal)},
      {2, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(MeshVertex, tangent)},
      {3, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(MeshVertex, uv0)},
      {4, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(MeshVertex, uv1)},
      {5, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(MeshVertex, color)}};
  VkPipelineVertexInputStateCreateInfo vertexInput{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  vertexInput.vertexBindingDescriptionCount = 1;
  vertexInput.pVertexBindingDescriptions = &binding;
  // The prepass reads positions and UVs (alpha mask); the G-buffer pass everything.
  static const uint32_t depthAttributes[] = {0, 3, 4};
  std::vector<VkVertexInputAttributeDescription> used;
  if (gbuffer) used.assign(std::begin(attributes), std::end(attributes));
  else for (uint32_t a : depthAttributes) used.push_back(attributes[a]);
  vertexInput.vertexAttributeDescriptionCount = uint32_t(used.size());
  vertexInput.pVertexAttributeDescriptions = used.data();
  VkPipelineInputAssemblyStateCreateInfo assembly{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  assembly.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  VkPipelineViewportStateCreateInfo viewport{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  viewport.viewportCount = 1;
  viewport.scissorCount = 1;
  VkPipelineRasterizationStateCreateInfo raster{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  raster.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;  // glTF winding; the projection's y flip keeps it
  raster.lineWidth = 1;
  VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
  VkPipelineDepthStencilStateCreateInfo depth{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
  depth.depthTestEnable = VK_TRUE;
  depth.depthWriteEnable = pass == MeshPass::depth;
  depth.depthCompareOp = pass == MeshPass::gbuffer ? VK_COMPARE_OP_EQUAL : VK_COMPARE_OP_GREATER_OR_EQUAL;
  std::vector<VkFormat> colors;
  if (pass == MeshPass::gbuffer)
    colors = {kGBufferFormats[0], kGBufferFormats[1], kGBufferFormats[2], kGBufferFormats[3], kRasterDepthFormat};
  if (pass == MeshPass::forward) colors = {VK_FORMAT_R16G16B16A16_SFLOAT};
  std::vector<VkPipelineColorBlendAttachmentState> blends(colors.size());
  for (auto& b : blends) b.colorWriteMask = 0xf;
  if (pass == MeshPass::forward) {  // premultiplied alpha over the lit image
    blends[0].blendEnable = VK_TRUE;
    blends[0].srcColorBlendFactor = VK_BLEND_FACTOR_ONE;
    blends[0].dstColorBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
    blends[0].colorBlendOp = VK_BLEND_OP_ADD;
    blends[0].srcAlphaBlendFactor = VK_BLEND_FACTOR_ZERO;
    blends[0].dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
    blends[0].alphaBlendOp = VK_BLEND_OP_ADD;
  }
  VkPipelineColorBlendStateCreateInfo blend{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  blend.attachmentCount = uint32_t(blends.size());
  blend.pAttachments = blends.data();
  VkDynamicState dyn[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR, VK_DYNAMIC_STATE_CULL_MODE};
  VkPipelineDynamicStateCreateInfo dynamic{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
  dynamic.dynamicStateCount = 3;
  dynamic.pDynamicStates = dyn;
  VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
  rendering.colorAttachmentCount = uint32_t(colors.size());
  rendering.pColorAttachmentFormats = colors.data();
  rendering.depthAttachmentFormat = VK_FORMAT_D32_SFLOAT;
  VkGraphicsPipelineCreateInfo ci{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
  ci.pNext = &rendering;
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
  ci.layout = layout;
  VkPipeline p;
  VK_CHECK(vkCreateGraphicsPipelines(ctx.device, VK_NULL_HANDLE, 1, &ci, nullptr, &p));
  vkDestroyShaderModule(ctx.device, v, nullptr);
  vkDestroyShaderModule(ctx.device, f, nullptr);
  return p;
}

void setViewport(VkCommandBuffer cmd, VkExtent2D e) {
  VkViewport vp{0, 0, float(e.width), float(e.height), 0, 1};
  VkRect2D sc{{0, 0}, e};
  vkCmdSetViewport(cmd, 0, 1, &vp);
  vkCmdSetScissor(cmd, 0, 1, &sc);
}

void drawAll(VkCommandBuffer cmd, const MeshPipelines& p, const GpuMeshes* meshes, const Scene& scene, bool blended) {
  if (!meshes) return;
  std::vector<const MeshDraw*> draws;
  for (const MeshDraw& d : meshes->draws())
    if (d.blend == blended) draws.push_back(&d);
  if (blended) {  // back to front by the distance of each draw's origin
    auto distance = [&](const MeshDraw* d) { return glm::length(glm::vec3(meshPush(scene, *d).world[3])); };
    std::stable_sort(draws.begin(), draws.end(), [&](auto* a, auto* b) { return distance(a) > distance(b); });
  }
  for (const MeshDraw* dp : draws) {
    const MeshDraw& d = *dp;
    gpu::MeshPush push = meshPush(scene, d);
    vkCmdPushConstants(cmd, p.layout, VK_SHADER_STAGE_VERTEX_BIT, 0, sizeof push, &push);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p.layout, 0, 1, &meshes->materials()[d.material].set, 0, nullptr);
    vkCmdSetCullMode(cmd, d.doubleSided ? VK_CULL_MODE_NONE : VK_CULL_MODE_BACK_BIT);
    VkDeviceSize offset = 0;
    vkCmdBindVertexBuffers(cmd, 0, 1, &d.vertices.buffer, &offset);
    vkCmdBindIndexBuffer(cmd, d.indices.buffer, 0, VK_INDEX_TYPE_UINT32);
    vkCmdDrawIndexed(cmd, d.indexCount, 1, 0, 0, 0);
  }
}

}  // namespace

MeshPipelines createMeshPipelines(Context& ctx) {
  MeshPipelines p;
  const VkDescriptorType ubo = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, tex = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  std::vector<VkDescriptorSetLayoutBinding> b = {
      {MESH_BINDING_FRAME, ubo, 1, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
      {MESH_BINDING_MATERIAL, ubo, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr}};
  for (uint32_t t = MESH_BINDING_BASE_COLOR; t <= MESH_BINDING_EMISSIVE; ++t) b.push_back({t, tex, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr});
  VkDescriptorSetLayoutCreateInfo li{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  li.bindingCount = uint32_t(b.size());
  li.pBindings = b.data();
  VK_CHECK(vkCreateDescriptorSetLayout(ctx.device, &li, nullptr, &p.setLayout));
  VkPushConstantRange range{VK_SHADER_STAGE_VERTEX_BIT, 0, sizeof(gpu::MeshPush)};
  VkPipelineLayoutCreateInfo pi{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  pi.setLayoutCount = 1;
  pi.pSetLayouts = &p.setLayout;
  pi.pushConstantRangeCount = 1;
  pi.pPushConstantRanges = &range;
  VK_CHECK(vkCreatePipelineLayout(ctx.device, &pi, nullptr, &p.layout));
  p.depth = createMeshPipeline(ctx, p.layout, staticSpirv(StaticShader::mesh_depth_vert),
                               staticSpirv(StaticShader::mesh_depth_frag), MeshPass::depth);
  p.gbuffer = createMeshPipeline(ctx, p.layout, staticSpirv(StaticShader::mesh_gbuffer_vert),
                                 staticSpirv(StaticShader::mesh_gbuffer_frag), MeshPass::gbuffer);
  p.forward = createMeshPipeline(ctx, p.layout, staticSpirv(StaticShader::mesh_gbuffer_vert),
                                 staticSpirv(StaticShader::mesh_forward_frag), MeshPass::forward);
  return p;
}

void destroyMeshPipelines(Context& ctx, MeshPipelines& p) {
  if (p.depth) vkDestroyPipeline(ctx.device, p.depth, nullptr);
  if (p.gbuffer) vkDestroyPipeline(ctx.device, p.gbuffer, nullptr);
  if (p.forward) vkDestroyPipeline(ctx.device, p.forward, nullptr);
  if (p.layout) vkDestroyPipelineLayout(ctx.device, p.layout, nullptr);
  if (p.setLayout) vkDestroyDescriptorSetLayout(ctx.device, p.setLayout, nullptr);
  p = {};
}

void recordDepthPrepass(VkCommandBuffer cmd, const Targets& t, const MeshPipelines& p, const GpuMeshes* meshes,
                        const Scene& scene) {
  imageBarrier(cmd, t.depth, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
               VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, 0,
               VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
               VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);
  VkRenderingAttachmentInfo depth =  // cleared to 0: the far plane in reversed Z
      renderingAttachment(t.depth.view, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_ATTACHMENT_LOAD_OP_CLEAR);
  VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
  ri.renderArea = {{0, 0}, t.extent};
  ri.layerCount = 1;
  ri.pDepthAttachment = &depth;
  vkCmdBeginRendering(cmd, &ri);
  setViewport(cmd, t.extent);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p.depth);
  drawAll(cmd, p, meshes, scene, false);
  vkCmdEndRendering(cmd);
  imageBarrier(cmd, t.depth, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
               VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT, VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
               VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
               VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);
}

void recordMeshGBufferPass(VkCommandBuffer cmd, const Targets& t, const MeshPipelines& p, const GpuMeshes* meshes,
                           const Scene& scene) {
  const Image* colors[] = {&t.albedo, &t.normal, &t.emissive, &t.aux, &t.rasterDepth};
  for (const Image* c : colors)
    imageBarrier(cmd, *c, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                 VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, 0, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                 VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
  VkRenderingAttachmentInfo color[5];
  for (int i = 0; i < 5; ++i)  // cleared to zero: the sky layer, far raster depth
    color[i] = renderingAttachment(colors[i]->view, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_ATTACHMENT_LOAD_OP_CLEAR);
  VkRenderingAttachmentInfo depth =
      renderingAttachment(t.depth.view, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_ATTACHMENT_LOAD_OP_LOAD);
  VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
  ri.renderArea = {{0, 0}, t.extent};
  ri.layerCount = 1;
  ri.colorAttachmentCount = 5;
  ri.pColorAttachments = color;
  ri.pDepthAttachment = &depth;
  vkCmdBeginRendering(cmd, &ri);
  setViewport(cmd, t.extent);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p.gbuffer);
  drawAll(cmd, p, meshes, scene, false);
  vkCmdEndRendering(cmd);
  // The SDF pass keeps writing the G-buffer and samples the raster depth as its march bound.
  for (int i = 0; i < 4; ++i)
    imageBarrier(cmd, *colors[i], VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                 VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                 VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                 VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
  imageBarrier(cmd, t.rasterDepth, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
               VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
               VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
}

void recordForwardBlendPass(VkCommandBuffer cmd, const Targets& t, const MeshPipelines& p, const GpuMeshes* meshes,
                            const Scene& scene) {
  bool any = false;
  if (meshes)
    for (const MeshDraw& d : meshes->draws()) any |= d.blend;
  if (!any) return;
  // Depth: sampled so far; now a read-only attachment too (DEPTH_READ_ONLY_OPTIMAL allows both).
  imageBarrier(cmd, t.depth, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_OPTIMAL,
               VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
               VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
               VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT);
  imageBarrier(cmd, t.resolved, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
               VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
               VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
  VkRenderingAttachmentInfo color = renderingAttachment(t.resolved.view, VK_IMAGE_LAYOUT_GENERAL, VK_ATTACHMENT_LOAD_OP_LOAD);
  VkRenderingAttachmentInfo depth = renderingAttachment(t.depth.view, VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_OPTIMAL,
                                                        VK_ATTACHMENT_LOAD_OP_LOAD, VK_ATTACHMENT_STORE_OP_NONE);
  VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
  ri.renderArea = {{0, 0}, t.extent};
  ri.layerCount = 1;
  ri.colorAttachmentCount = 1;
  ri.pColorAttachments = &color;
  ri.pDepthAttachment = &depth;
  vkCmdBeginRendering(cmd, &ri);
  setViewport(cmd, t.extent);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p.forward);
  drawAll(cmd, p, meshes, scene, true);
  vkCmdEndRendering(cmd);
  imageBarrier(cmd, t.resolved, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_GENERAL,
               VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
               VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_READ_BIT);
  imageBarrier(cmd, t.depth, VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
               VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT, 0, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
               VK_ACCESS_2_SHADER_SAMPLED_READ_BIT | VK_ACCESS_2_TRANSFER_READ_BIT);
}

}  // namespace hybrid
