#pragma once
// One function per pass, recorded by Frame in DESIGN.md's order. Each leaves its outputs ready for
// the next pass (the barriers sit at pass boundaries).
#include "gpu/pipelines.h"
#include "gpu/timestamps.h"
#include "render/gpu_scene.h"
#include "render/targets.h"

namespace hybrid {

// Static pipelines (resolve, tonemap) with their descriptor sets; scene pipelines' sets beside them.
struct PassResources {
  SceneLayouts sceneLayouts;
  PipelineLayout resolveLayout, tonemapLayout;
  VkPipeline resolve = VK_NULL_HANDLE, tonemap = VK_NULL_HANDLE;
  VkDescriptorPool pool = VK_NULL_HANDLE;
  VkDescriptorSet sdfSet = VK_NULL_HANDLE, lightingSet = VK_NULL_HANDLE, resolveSet = VK_NULL_HANDLE,
                  tonemapSet = VK_NULL_HANDLE;
};

void recordSdfPass(VkCommandBuffer cmd, const Targets& t, const ScenePipelines& scene, const PassResources& r);
void recordLightingPass(VkCommandBuffer cmd, const Targets& t, const ScenePipelines& scene, const PassResources& r);
void recordResolvePass(VkCommandBuffer cmd, const Targets& t, const PassResources& r);
void recordTonemapPass(VkCommandBuffer cmd, const Targets& t, const PassResources& r);

// Storage-image writes by `writer` made visible to the compute and transfer work after them.
void storageWriteBarrier(VkCommandBuffer cmd, VkPipelineStageFlags2 writer);
inline void computeBarrier(VkCommandBuffer cmd) { storageWriteBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT); }
inline void dispatchFullscreen(VkCommandBuffer cmd, VkExtent2D e) {
  vkCmdDispatch(cmd, (e.width + COMPUTE_GROUP_X - 1) / COMPUTE_GROUP_X, (e.height + COMPUTE_GROUP_Y - 1) / COMPUTE_GROUP_Y, 1);
}

}  // namespace hybrid
