#include "render/passes.h"

namespace hybrid {

void recordCloudsPass(VkCommandBuffer cmd, const Targets& t, const PassResources& r,
                      const std::vector<CloudVolumes::Dispatch>& dispatches) {
  // Transmittance 1 where no volume is drawn; each volume's dispatch multiplies its own in.
  imageBarrier(cmd, t.transmittance, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, 0,
               VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
  VkClearColorValue one{{1.0f, 1.0f, 1.0f, 1.0f}};
  VkImageSubresourceRange all{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  vkCmdClearColorImage(cmd, t.transmittance.image, VK_IMAGE_LAYOUT_GENERAL, &one, 1, &all);
  // The lit image (written by compute, a copy, or the blended meshes as an attachment) is read and
  // written in place; the depth was last written as an attachment.
  VkMemoryBarrier2 b{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
  b.srcStageMask = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT |
                   VK_PIPELINE_STAGE_2_TRANSFER_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT;
  b.srcAccessMask = VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT |
                    VK_ACCESS_2_TRANSFER_WRITE_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  b.dstStageMask = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
  b.dstAccessMask = VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_SHADER_SAMPLED_READ_BIT;
  VkDependencyInfo di{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
  di.memoryBarrierCount = 1;
  di.pMemoryBarriers = &b;
  vkCmdPipelineBarrier2(cmd, &di);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, r.clouds);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, r.cloudsLayout.layout, 0, 1, &r.cloudsSet, 0, nullptr);
  for (const CloudVolumes::Dispatch& d : dispatches) {
    int32_t push[8] = {d.first.x, d.first.y, d.size.x, d.size.y, d.volume, 0, 0, 0};
    vkCmdPushConstants(cmd, r.cloudsLayout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, push);
    vkCmdDispatch(cmd, (uint32_t(d.size.x) + COMPUTE_GROUP_X - 1) / COMPUTE_GROUP_X,
                  (uint32_t(d.size.y) + COMPUTE_GROUP_Y - 1) / COMPUTE_GROUP_Y, 1);
    computeBarrier(cmd);  // (the next volume composites over this one's pixels)
  }
  computeBarrier(cmd);
}

}  // namespace hybrid
