#include "render/mesh_passes.h"

#include <algorithm>

#include "render/static_shaders.h"

namespace hybrid {

namespace {

enum class MeshPass { depth, gbuffer, forward };

VkPipeline createMeshPipeline(Context& ctx, VkPipelineLayout layout, StaticSpirv vs, StaticSpirv fs, MeshPass pass,
                              bool lines) {
  GraphicsPipelineDesc d{layout, vs.code, vs.bytes, fs.code, fs.bytes};
  if (lines) d.topology = VK_PRIMITIVE_TOPOLOGY_LINE_LIST;
  d.bindings = {{0, sizeof(MeshVertex), VK_VERTEX_INPUT_RATE_VERTEX}};
  const VkVertexInputAttributeDescription attributes[] = {
      {0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(MeshVertex, position)},
      {1, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(MeshVertex, normal)},
      {2, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(MeshVertex, tangent)},
      {3, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(MeshVertex, uv0)},
      {4, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(MeshVertex, uv1)},
      {5, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(MeshVertex, color)}};
  // The prepass reads positions and UVs (alpha mask); the G-buffer and forward passes everything.
  if (pass == MeshPass::depth) d.attributes = {attributes[0], attributes[3], attributes[4]};
  else d.attributes.assign(std::begin(attributes), std::end(attributes));
  if (pass == MeshPass::gbuffer)
    d.colorFormats = {kGBufferFormats[0], kGBufferFormats[1], kGBufferFormats[2], kGBufferFormats[3], kRasterDepthFormat};
  if (pass == MeshPass::forward) d.colorFormats = {VK_FORMAT_R16G16B16A16_SFLOAT};
  d.depthFormat = VK_FORMAT_D32_SFLOAT;
  d.depthWrite = pass == MeshPass::depth;
  d.depthCompare = pass == MeshPass::gbuffer ? VK_COMPARE_OP_EQUAL : VK_COMPARE_OP_GREATER_OR_EQUAL;
  d.dynamicCull = true;  // per draw: double-sided materials draw both faces
  d.premultipliedBlend = pass == MeshPass::forward;  // over the lit image
  return createGraphicsPipeline(ctx, d);
}

// The draws of one kind (blended or not), each with the pipeline of its topology.
void drawAll(VkCommandBuffer cmd, const MeshPipelines& p, VkPipeline triangles, VkPipeline lines, const GpuMeshes* meshes,
             const Scene& scene, bool blended) {
  if (!meshes) return;
  std::vector<const MeshDraw*> draws;
  for (const MeshDraw& d : meshes->draws())
    if (d.blend == blended) draws.push_back(&d);
  if (blended) {  // back to front by the distance of each draw's origin
    auto distance = [&](const MeshDraw* d) { return glm::length(glm::vec3(meshPush(scene, *d).world[3])); };
    std::stable_sort(draws.begin(), draws.end(), [&](auto* a, auto* b) { return distance(a) > distance(b); });
  }
  VkPipeline bound = VK_NULL_HANDLE;
  for (const MeshDraw* dp : draws) {
    const MeshDraw& d = *dp;
    VkPipeline pipeline = d.lines ? lines : triangles;
    if (pipeline != bound) vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, bound = pipeline);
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
  for (bool lines : {false, true}) {
    (lines ? p.depthLines : p.depth) = createMeshPipeline(ctx, p.layout, staticSpirv(StaticShader::mesh_depth_vert),
                                                          staticSpirv(StaticShader::mesh_depth_frag), MeshPass::depth, lines);
    (lines ? p.gbufferLines : p.gbuffer) =
        createMeshPipeline(ctx, p.layout, staticSpirv(StaticShader::mesh_gbuffer_vert),
                           staticSpirv(StaticShader::mesh_gbuffer_frag), MeshPass::gbuffer, lines);
    (lines ? p.forwardLines : p.forward) =
        createMeshPipeline(ctx, p.layout, staticSpirv(StaticShader::mesh_gbuffer_vert),
                           staticSpirv(StaticShader::mesh_forward_frag), MeshPass::forward, lines);
  }
  return p;
}

void destroyMeshPipelines(Context& ctx, MeshPipelines& p) {
  for (VkPipeline pipeline : {p.depth, p.gbuffer, p.forward, p.depthLines, p.gbufferLines, p.forwardLines})
    if (pipeline) vkDestroyPipeline(ctx.device, pipeline, nullptr);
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
  drawAll(cmd, p, p.depth, p.depthLines, meshes, scene, false);
  vkCmdEndRendering(cmd);
  imageBarrier(cmd, t.depth, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
               VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT, VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
               VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
               VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);
}

void beginMeshGBufferRendering(VkCommandBuffer cmd, const Targets& t, const VkAttachmentLoadOp loads[5]) {
  const Image* colors[] = {&t.albedo, &t.normal, &t.emissive, &t.aux, &t.rasterDepth};
  VkRenderingAttachmentInfo color[5];
  for (int i = 0; i < 5; ++i) color[i] = renderingAttachment(colors[i]->view, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, loads[i]);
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
}

void recordMeshGBufferPass(VkCommandBuffer cmd, const Targets& t, const MeshPipelines& p, const GpuMeshes* meshes,
                           const Scene& scene, bool sampled) {
  // Below render scale 1 the SDF pass reads the mesh G-buffer only where the raster depth has a
  // mesh: with no mesh, only that depth needs clearing.
  bool none = sampled && (!meshes || meshes->draws().empty());
  const Image* colors[] = {&t.albedo, &t.normal, &t.emissive, &t.aux, &t.rasterDepth};
  for (const Image* c : colors)
    imageBarrier(cmd, *c, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                 VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, 0, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                 VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
  VkAttachmentLoadOp loads[5];
  for (int i = 0; i < 5; ++i)  // cleared to zero: the sky layer, far raster depth
    loads[i] = none && i < 4 ? VK_ATTACHMENT_LOAD_OP_DONT_CARE : VK_ATTACHMENT_LOAD_OP_CLEAR;
  beginMeshGBufferRendering(cmd, t, loads);
  drawAll(cmd, p, p.gbuffer, p.gbufferLines, meshes, scene, false);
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
  drawAll(cmd, p, p.forward, p.forwardLines, meshes, scene, true);
  vkCmdEndRendering(cmd);
  imageBarrier(cmd, t.resolved, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_GENERAL,
               VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
               VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_READ_BIT);
  imageBarrier(cmd, t.depth, VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
               VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT, 0, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
               VK_ACCESS_2_SHADER_SAMPLED_READ_BIT | VK_ACCESS_2_TRANSFER_READ_BIT);
}

}  // namespace hybrid
