#include "render/passes.h"

namespace hybrid {

void recordTonemapPass(VkCommandBuffer cmd, const Targets& t, const PassResources& r, VkDescriptorSet set) {
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, r.tonemap);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, r.tonemapLayout.layout, 0, 1, &set, 0, nullptr);
  dispatchFullscreen(cmd, t.extent);
  computeBarrier(cmd);
}

}  // namespace hybrid
