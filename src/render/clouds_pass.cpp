#include "render/passes.h"

namespace hybrid {

void recordCloudsPass(VkCommandBuffer cmd, const Targets& t, const PassResources& r, const CloudsDispatch& d) {
  // Transmittance 1 where no cloud is drawn, and no lookups yet.
  VkImageSubresourceRange all{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  for (auto [image, value] : {std::pair{&t.transmittance, 1.0f}, std::pair{&t.cloudReads, 0.0f}}) {
    imageBarrier(cmd, *image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, 0,
                 VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
    VkClearColorValue clear{{value, value, value, value}};
    vkCmdClearColorImage(cmd, image->image, VK_IMAGE_LAYOUT_GENERAL, &clear, 1, &all);
  }
  // The lit image (written by compute, a copy, or the blended meshes as an attachment) is read and
  // written in place; the depth was last written as an attachment.
  memoryBarrier(cmd,
                VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT |
                    VK_PIPELINE_STAGE_2_TRANSFER_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT |
                    VK_ACCESS_2_TRANSFER_WRITE_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, r.cloudsLayout.layout, 0, 1, &r.cloudsSets[d.gridIndex], 0,
                          nullptr);
  auto run = [&](VkPipeline pipeline, glm::ivec2 first, glm::ivec2 size) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
    int32_t push[12] = {first.x, first.y, size.x, size.y, 0, d.stride, int32_t(d.frame), d.reuse ? 1 : 0,
                        d.previousGrid.x, d.previousGrid.y, d.previousGrid.z, d.previousGrid.w};
    vkCmdPushConstants(cmd, r.cloudsLayout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, push);
    vkCmdDispatch(cmd, (uint32_t(size.x) + COMPUTE_GROUP_X - 1) / COMPUTE_GROUP_X,
                  (uint32_t(size.y) + COMPUTE_GROUP_Y - 1) / COMPUTE_GROUP_Y, 1);
  };
  auto rect = [](const glm::ivec4& r) { return std::pair{glm::ivec2(r.x, r.y), glm::ivec2(r.z, r.w)}; };
  if (d.stride <= 1) {
    for (const glm::ivec4& p : d.pixels) run(r.clouds[d.variant], rect(p).first, rect(p).second);
    computeBarrier(cmd);
    return;
  }
  // (No fallback pixel listed yet: its dispatch of 0 x 1 x 1 groups, then the count 0.)
  const uint32_t reset[4] = {0, 1, 1, 0};
  vkCmdUpdateBuffer(cmd, t.cloudFallback.buffer, 0, sizeof reset, reset);
  memoryBarrier(cmd, VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
  for (const glm::ivec4& g : d.grid) run(r.cloudsGrid[d.variant], rect(g).first, rect(g).second);
  computeBarrier(cmd);  // (the composite reads the grid)
  for (const glm::ivec4& p : d.pixels) run(r.cloudsComposite[d.variant], rect(p).first, rect(p).second);
  memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, r.cloudsFallback[d.variant]);
  vkCmdDispatchIndirect(cmd, t.cloudFallback.buffer, 0);
  computeBarrier(cmd);
}

void recordCloudSkyPass(VkCommandBuffer cmd, const PassResources& r, int variant) {
  // (The last frame's lighting read the map: its reads before these writes.)
  memoryBarrier(cmd, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, 0, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, 0);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, r.cloudsSky[variant]);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, r.cloudsLayout.layout, 0, 1, &r.cloudsSets[0], 0, nullptr);
  dispatchFullscreen(cmd, {CLOUD_SKY_WIDTH, CLOUD_SKY_HEIGHT});
  memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
}

// Each map: its lattice marched toward the sun into the scratch buffer, then packed into the map.
// (A lattice point's march is at most the box's diagonal long, in steps of one voxel.)
void recordCloudLightMapPass(VkCommandBuffer cmd, const PassResources& r, const std::vector<CloudVolumes::LightMapBuild>& builds) {
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, r.cloudLightMap);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, r.cloudLightLayout.layout, 0, 1, &r.cloudLightSet, 0, nullptr);
  constexpr float kStepsPerVoxel = 1.0f;
  for (const CloudVolumes::LightMapBuild& b : builds)
    for (int phase = 0; phase < 2; ++phase) {
      struct {
        glm::vec4 toLight;
        glm::ivec4 which;
      } push{glm::vec4(b.toLight, kStepsPerVoxel), glm::ivec4(b.volume, b.firstTexel, phase, b.points)};
      vkCmdPushConstants(cmd, r.cloudLightLayout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
      vkCmdDispatch(cmd, (uint32_t(b.points) + 63) / 64, 1, 1);
      computeBarrier(cmd);  // (the packing reads the lattice; the next map's march rewrites it)
    }
  // The maps are read by the lighting pass (fragment) and the clouds pass (compute).
  memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                VK_ACCESS_2_SHADER_SAMPLED_READ_BIT | VK_ACCESS_2_SHADER_READ_BIT);
}

}  // namespace hybrid
