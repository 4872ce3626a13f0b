#include "render/passes.h"

namespace hybrid {

void recordResolvePass(VkCommandBuffer cmd, const Targets& t, const PassResources& r) {
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, r.resolve);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, r.resolveLayout.layout, 0, 1, &r.resolveSet, 0, nullptr);
  dispatchFullscreen(cmd, t.extent);
  computeBarrier(cmd);
}

}  // namespace hybrid
