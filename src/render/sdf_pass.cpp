#include "render/passes.h"

namespace hybrid {

namespace {

// The fullscreen triangle into `t`'s G-buffer and depth, which are then left for sampling.
void drawSdf(VkCommandBuffer cmd, const Targets& t, const ScenePipelines& scene, const PassResources& r,
             VkAttachmentLoadOp load) {
  const Image* colors[] = {&t.albedo, &t.normal, &t.emissive, &t.aux};
  VkRenderingAttachmentInfo color[4];
  for (int i = 0; i < 4; ++i)
    color[i] = renderingAttachment(colors[i]->view, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, load);
  VkRenderingAttachmentInfo depth = renderingAttachment(t.depth.view, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, load);
  VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
  ri.renderArea = {{0, 0}, t.extent};
  ri.layerCount = 1;
  ri.colorAttachmentCount = 4;
  ri.pColorAttachments = color;
  ri.pDepthAttachment = &depth;
  vkCmdBeginRendering(cmd, &ri);
  setViewport(cmd, t.extent);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, scene.sdf);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, r.sceneLayouts.sdf.layout, 0, 1, &r.sdfSet, 0, nullptr);
  vkCmdDraw(cmd, 3, 1, 0, 0);
  vkCmdEndRendering(cmd);
  gbufferToSampled(cmd, t);
}

}  // namespace

void gbufferToSampled(VkCommandBuffer cmd, const Targets& t) {
  for (const Image* c : {&t.albedo, &t.normal, &t.emissive, &t.aux})
    imageBarrier(cmd, *c, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                 VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                 VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                 VK_ACCESS_2_SHADER_SAMPLED_READ_BIT | VK_ACCESS_2_TRANSFER_READ_BIT);
  imageBarrier(cmd, t.depth, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
               VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT, VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
               VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_TRANSFER_BIT,
               VK_ACCESS_2_SHADER_SAMPLED_READ_BIT | VK_ACCESS_2_TRANSFER_READ_BIT);
}

void recordSdfPass(VkCommandBuffer cmd, const Targets& t, const ScenePipelines& scene, const PassResources& r) {
  // The mesh passes cleared and wrote the G-buffer and depth; the SDF pass adds to them.
  drawSdf(cmd, t, scene, r, VK_ATTACHMENT_LOAD_OP_LOAD);
}

void recordSampledSdfPass(VkCommandBuffer cmd, const Targets& output, const Targets& sampled,
                          const ScenePipelines& scene, const PassResources& r) {
  // The mesh G-buffer is read at the sampled pixels; the sampled grid's targets are written whole.
  gbufferToSampled(cmd, output);
  for (const Image* c : {&sampled.albedo, &sampled.normal, &sampled.emissive, &sampled.aux})
    imageBarrier(cmd, *c, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                 VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, 0, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                 VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
  imageBarrier(cmd, sampled.depth, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
               VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, 0,
               VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
               VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);
  drawSdf(cmd, sampled, scene, r, VK_ATTACHMENT_LOAD_OP_CLEAR);
}

}  // namespace hybrid
