#include "render/passes.h"

namespace hybrid {

void memoryBarrier(VkCommandBuffer cmd, VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
                   VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess) {
  VkMemoryBarrier2 b{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
  b.srcStageMask = srcStage;
  b.srcAccessMask = srcAccess;
  b.dstStageMask = dstStage;
  b.dstAccessMask = dstAccess;
  VkDependencyInfo di{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
  di.memoryBarrierCount = 1;
  di.pMemoryBarriers = &b;
  vkCmdPipelineBarrier2(cmd, &di);
}

void storageWriteBarrier(VkCommandBuffer cmd, VkPipelineStageFlags2 writer) {
  memoryBarrier(cmd, writer, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_TRANSFER_READ_BIT);
}

// Depth: sampled so far; now a read-only attachment too (DEPTH_READ_ONLY_OPTIMAL allows both), and
// what the lighting's tiles read.
static void depthToReadOnly(VkCommandBuffer cmd, const Targets& t) {
  imageBarrier(cmd, t.depth, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_OPTIMAL,
               VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, 0,
               VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT |
                   VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
               VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
}

void recordLightingTilesPass(VkCommandBuffer cmd, const Targets& t, const PassResources& r, VkDescriptorSet set) {
  // The draws' counts from zero; variant v's list starts after room for every tile in each before it.
  const uint32_t tiles = lightingTileCount(t.extent);
  uint32_t empty[4 * LIGHTING_VARIANTS];
  for (uint32_t v = 0; v < LIGHTING_VARIANTS; ++v) empty[4 * v] = 1, empty[4 * v + 1] = 0, empty[4 * v + 2] = 0, empty[4 * v + 3] = v * tiles;
  vkCmdUpdateBuffer(cmd, t.lightingTiles.buffer, 0, sizeof empty, empty);
  const uint32_t noResolveTiles[8] = {0, 1, 1, 0, 0, 1, 1, 0};
  vkCmdUpdateBuffer(cmd, t.resolveTiles.buffer, 0, sizeof noResolveTiles, noResolveTiles);
  vkCmdFillBuffer(cmd, t.lightingTileBounds.buffer, 0, VK_WHOLE_SIZE, 0);  // (nothing lit until a pixel says more)
  memoryBarrier(cmd, VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
  depthToReadOnly(cmd, t);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, r.sceneLayouts.lighting.layout, 0, 1, &set, 0, nullptr);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, r.lightingTiles[0]);
  uint32_t columns = (t.extent.width + LIGHTING_TILE - 1) / LIGHTING_TILE, rows = tiles / columns;
  vkCmdDispatch(cmd, columns, rows, 1);  // (a workgroup per tile, an invocation per pixel)
  computeBarrier(cmd);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, r.lightingTiles[1]);
  vkCmdDispatch(cmd, (columns + LIGHTING_TILE - 1) / LIGHTING_TILE, (rows + LIGHTING_TILE - 1) / LIGHTING_TILE, 1);  // (per tile)
  memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT | VK_PIPELINE_STAGE_2_VERTEX_ATTRIBUTE_INPUT_BIT |
                    VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT | VK_ACCESS_2_VERTEX_ATTRIBUTE_READ_BIT |
                    VK_ACCESS_2_SHADER_STORAGE_READ_BIT);  // (and the resolve's lists)
}

// The variants' names as bench lists them (LIGHTING_VARIANT_* bits; empty: a variant no tile can
// sort into, render/gpu_scene.cpp: one mesh or the maps alone without fields, the maps alone with
// reflections or one mesh).
static const char* const kLightingVariantNames[LIGHTING_VARIANTS] = {
    "lighting[neither]", "lighting[fields]", "lighting[reflections]", "lighting[fields+reflections]",
    "", "lighting[fields, one mesh]", "", "lighting[fields+reflections, one mesh]",
    "", "lighting[fields, maps only]", "", "", "", "", "", ""};

// Two fullscreen triangles that store to the images, against the depth (read-only): the sky's
// where nothing was hit, the lighting's everywhere else. (On llvmpipe the lighting shader's own
// test for the sky skipped no code: a sky pixel cost as much as a lit one.) Tiled (lighting.tiles),
// the lighting's triangle is the lists of tiles of recordLightingTilesPass instead, each drawn with
// its variant of the shader, a point per tile.
void recordLightingPass(VkCommandBuffer cmd, const Targets& t, const ScenePipelines& scene, const PassResources& r,
                        bool cubeSky, VkDescriptorSet set, const VkRect2D* glass, Timestamps* variantTimes) {
  const bool tiled = scene.tiled();
  for (const Image* i : {&t.hdr, &t.reflection, &t.resolved, &t.ldr})
    imageBarrier(cmd, *i, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, 0,
                 VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                 VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
  if (!tiled) depthToReadOnly(cmd, t);  // (else the tiles' pass did)
  VkRenderingAttachmentInfo depth = renderingAttachment(t.depth.view, VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_OPTIMAL,
                                                        VK_ATTACHMENT_LOAD_OP_LOAD, VK_ATTACHMENT_STORE_OP_NONE);
  VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
  ri.renderArea = {{0, 0}, t.extent};
  ri.layerCount = 1;
  ri.pDepthAttachment = &depth;
  vkCmdBeginRendering(cmd, &ri);
  setViewport(cmd, t.extent);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, r.sceneLayouts.lighting.layout, 0, 1, &set,
                          0, nullptr);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, r.skyFill[cubeSky]);
  vkCmdDraw(cmd, 3, 1, 0, 0);
  if (tiled) {
    VkDeviceSize points = 16 * LIGHTING_VARIANTS;
    vkCmdBindVertexBuffers(cmd, 0, 1, &t.lightingTiles.buffer, &points);
    for (int v = 0; v < LIGHTING_VARIANTS; ++v) {
      if (!scene.lightingTiles[v]) continue;  // (no tile can sort into it)
      // (Timed apart, the draws do not overlap as they otherwise may: a diagnostic of where the
      // time goes, not a figure of the pass.)
      if (variantTimes) variantTimes->begin(cmd, kLightingVariantNames[v]);
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, scene.lightingTiles[v]);
      vkCmdDrawIndirect(cmd, t.lightingTiles.buffer, 16 * v, 1, 16);
      if (variantTimes) variantTimes->end(cmd);
    }
  } else {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, scene.lighting);
    vkCmdDraw(cmd, 3, 1, 0, 0);
  }
  vkCmdEndRendering(cmd);
  if (glass && scene.glass) {
    // The glass pass reads and rewrites the lit colour of its rectangle's glass pixels.
    memoryBarrier(cmd, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
    vkCmdBeginRendering(cmd, &ri);
    setViewport(cmd, t.extent);
    vkCmdSetScissor(cmd, 0, 1, glass);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, scene.glass);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, r.sceneLayouts.lighting.layout, 0, 1, &set, 0, nullptr);
    vkCmdDraw(cmd, 3, 1, 0, 0);
    vkCmdEndRendering(cmd);
  }
  imageBarrier(cmd, t.depth, VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
               VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, 0,
               VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT | VK_ACCESS_2_TRANSFER_READ_BIT);
  storageWriteBarrier(cmd, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT);
}

// Each map: its lattice marched toward the light into the scratch buffer, then packed into the map.
void recordMeshLightMapPass(VkCommandBuffer cmd, const PassResources& r, const std::vector<MeshFields::LightMapBuild>& builds) {
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, r.meshLightMap);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, r.meshLightLayout.layout, 0, 1, &r.meshLightSet, 0, nullptr);
  for (const MeshFields::LightMapBuild& b : builds)
    for (int phase = 0; phase < 2; ++phase) {
      struct {
        glm::ivec4 which, phase;
      } push{glm::ivec4(b.instance, b.light, b.firstTexel, b.points), glm::ivec4(phase, 0, 0, 0)};
      vkCmdPushConstants(cmd, r.meshLightLayout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
      vkCmdDispatch(cmd, (uint32_t(b.points) + 63) / 64, 1, 1);
      computeBarrier(cmd);  // (the packing reads the lattice; the next map's march rewrites it)
    }
  memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
}

}  // namespace hybrid
