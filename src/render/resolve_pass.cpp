#include "render/passes.h"

namespace hybrid {

void recordResolvePass(VkCommandBuffer cmd, const Targets& t, VkPipeline pipeline, const PassResources& r,
                       VkDescriptorSet set) {
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, r.resolveLayout.layout, 0, 1, &set, 0, nullptr);
  dispatchFullscreen(cmd, t.extent);
  computeBarrier(cmd);
}

}  // namespace hybrid
