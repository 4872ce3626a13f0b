#include "render/passes.h"

namespace hybrid {

void recordTonemapPass(VkCommandBuffer cmd, const Targets& t, const PassResources& r) {
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, r.tonemap);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, r.tonemapLayout.layout, 0, 1, &r.tonemapSet, 0, nullptr);
  dispatchFullscreen(cmd, t.extent);
  computeBarrier(cmd);
}

}  // namespace hybrid
