#pragma once
// The mesh passes: the reversed-Z depth prepass, then the G-buffer pass with depth test EQUAL.
// Both clear what they own, so the frame starts here whether or not the scene has meshes.
#include "gpu/pipelines.h"
#include "render/gpu_meshes.h"
#include "render/targets.h"

namespace hybrid {

struct MeshPipelines {
  VkDescriptorSetLayout setLayout = VK_NULL_HANDLE;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  VkPipeline depth = VK_NULL_HANDLE, gbuffer = VK_NULL_HANDLE, forward = VK_NULL_HANDLE;
  VkPipeline depthLines = VK_NULL_HANDLE, gbufferLines = VK_NULL_HANDLE, forwardLines = VK_NULL_HANDLE;  // line lists
};

MeshPipelines createMeshPipelines(Context& ctx);
void destroyMeshPipelines(Context& ctx, MeshPipelines& p);

// `meshes` may be null (no meshes in the scene): the passes then only clear.
void recordDepthPrepass(VkCommandBuffer cmd, const Targets& t, const MeshPipelines& p, const GpuMeshes* meshes,
                        const Scene& scene);
// Rendering into the mesh G-buffer (albedo, normal, emissive, aux, raster depth: `loads` in that
// order) over the prepass's depth; the G-buffer pass and the glTF points' resolve draw there.
void beginMeshGBufferRendering(VkCommandBuffer cmd, const Targets& t, const VkAttachmentLoadOp loads[5]);
// `sampled`: below render scale 1 (the G-buffer is read only where a mesh is).
void recordMeshGBufferPass(VkCommandBuffer cmd, const Targets& t, const MeshPipelines& p, const GpuMeshes* meshes,
                           const Scene& scene, bool sampled);
// Alpha-blended surfaces, back to front, lit forward over the resolved image (depth read-only).
void recordForwardBlendPass(VkCommandBuffer cmd, const Targets& t, const MeshPipelines& p, const GpuMeshes* meshes,
                            const Scene& scene);

}  // namespace hybrid
