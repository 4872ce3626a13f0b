#include "render/mesh_passes.h"
#include "render/passes.h"

namespace hybrid {

void recordMeshPointsPass(VkCommandBuffer cmd, const Targets& t, const PassResources& r, const MeshPoints& points,
                          float pointSize) {
  clearSplatVisibility(cmd, points.visibility());
  int32_t count = int32_t(points.count());
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, r.meshPointsSplat);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, r.meshPointsSplatLayout.layout, 0, 1, &r.meshPointsSplatSet, 0,
                          nullptr);
  vkCmdPushConstants(cmd, r.meshPointsSplatLayout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof count, &count);
  vkCmdDispatch(cmd, (uint32_t(count) + SPLAT_GROUP - 1) / SPLAT_GROUP, 1, 1);
  // The resolve reads the visibility and writes the raster depth again, as an attachment.
  memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
  imageBarrier(cmd, t.rasterDepth, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
               VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
               VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
  const VkAttachmentLoadOp load = VK_ATTACHMENT_LOAD_OP_LOAD;
  const VkAttachmentLoadOp loads[5] = {load, load, load, load, load};
  beginMeshGBufferRendering(cmd, t, loads);
  struct {
    int32_t count;
    float size;
  } push{count, pointSize};
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, r.meshPoints);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, r.meshPointsLayout.layout, 0, 1, &r.meshPointsSet, 0, nullptr);
  vkCmdPushConstants(cmd, r.meshPointsLayout.layout, VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof push, &push);
  vkCmdDraw(cmd, 3, 1, 0, 0);
  vkCmdEndRendering(cmd);
  // As the G-buffer pass leaves them: the SDF pass adds to the G-buffer and samples the raster depth.
  for (const Image* c : {&t.albedo, &t.normal, &t.emissive, &t.aux})
    imageBarrier(cmd, *c, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                 VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                 VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                 VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
  imageBarrier(cmd, t.rasterDepth, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
               VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
               VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
}

}  // namespace hybrid
