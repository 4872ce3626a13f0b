#include "render/passes.h"

namespace hybrid {

// (A tile is a workgroup: the full dispatch's groups are the same tiles.)
static_assert(LIGHTING_TILE == COMPUTE_GROUP_X && LIGHTING_TILE == COMPUTE_GROUP_Y);

void recordResolvePass(VkCommandBuffer cmd, const Targets& t, const VkPipeline pipelines[RESOLVE_MODES], const PassResources& r,
                       VkDescriptorSet set, bool tiled) {
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, r.resolveLayout.layout, 0, 1, &set, 0, nullptr);
  if (tiled) {
    for (int mode : {RESOLVE_BLURRED, RESOLVE_PLAIN}) {
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipelines[mode]);
      vkCmdDispatchIndirect(cmd, t.resolveTiles.buffer, VkDeviceSize(mode == RESOLVE_BLURRED ? 0 : 16));
    }
  } else {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipelines[RESOLVE_ALL]);
    dispatchFullscreen(cmd, t.extent);
  }
  computeBarrier(cmd);
}

}  // namespace hybrid
