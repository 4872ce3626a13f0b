#include <cstddef>
#include <limits>

#include "render/passes.h"

namespace hybrid {

namespace {
// Levels of the sampler's subdivision: a root 2^23 times a point's cell is more than a view needs
// (a 400 m root down to 0.05 mm).
constexpr int kSplatLevels = 24;

struct SampleLevel {
  int32_t level, lastLevel, capacity, budget;
  float lod;
  int32_t leafBase;
};
constexpr int32_t kPlacePoints = -1;  // the sampler's level that makes the leaves points
}  // namespace

void recordSplatSamplePass(VkCommandBuffer cmd, const ScenePipelines& scene, const PassResources& r, const SplatPoints& points,
                           glm::vec4 root, float lod, const std::optional<SplatKeep>& keep) {
  // The root cell, one group for level 0, what is kept; when keeping, the slots in use set aside for
  // the keep pass, whose dispatch is the last splat's, else no points. (The last frame's splat read
  // the points.)
  memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                VK_ACCESS_2_SHADER_STORAGE_READ_BIT, VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                VK_ACCESS_2_TRANSFER_READ_BIT | VK_ACCESS_2_TRANSFER_WRITE_BIT);
  const VkBuffer counters = points.counterBuffer().buffer;
  if (keep) {
    VkBufferCopy previous{offsetof(gpu::SplatCounters, points), offsetof(gpu::SplatCounters, previousPoints), sizeof(uint32_t)};
    vkCmdCopyBuffer(cmd, counters, counters, 1, &previous);
    memoryBarrier(cmd, VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                  VK_ACCESS_2_TRANSFER_WRITE_BIT);
  }
  gpu::SplatCounters start{};
  start.cells[0] = 1;
  start.sampleDispatch = glm::uvec4(1, 1, 1, 0);
  gpu::SplatKeepParams kept{};
  if (keep) {
    // (No edit: a box no cell is near.)
    const float inf = std::numeric_limits<float>::infinity();
    for (size_t k = 0; k < SPLAT_DIRTY_BOXES; ++k) {
      bool used = k < keep->dirty.size();
      kept.dirtyMin[k] = used ? glm::vec4(keep->dirty[k].min, 1.0f) : glm::vec4(inf, inf, inf, 1.0f);
      kept.dirtyMax[k] = used ? glm::vec4(keep->dirty[k].max, 1.0f) : glm::vec4(inf, inf, inf, 1.0f);
    }
    kept.lastEye = glm::vec4(0.0f, 0.0f, 0.0f, -1.0f);
    if (const auto& c = keep->lastCamera) {
      kept.lastEye = c->cameraPosition, kept.lastRight = c->cameraRight, kept.lastUp = c->cameraUp;
      kept.lastForward = glm::vec4(glm::vec3(c->cameraForward), c->march.z);
    }
  }
  vkCmdUpdateBuffer(cmd, points.cells().buffer, 0, sizeof root, &root);
  vkCmdUpdateBuffer(cmd, points.keepParams().buffer, 0, sizeof kept, &kept);
  // (Everything but the splat's dispatch, which the keep pass reads, and, when keeping, the slots in
  // use and their count set aside.)
  auto clear = [&](size_t from, size_t to) {
    vkCmdUpdateBuffer(cmd, counters, from, to - from, reinterpret_cast<const char*>(&start) + from);
  };
  using C = gpu::SplatCounters;
  if (keep) {
    clear(0, offsetof(C, points));
    clear(offsetof(C, droppedCells), offsetof(C, previousPoints));
  } else {
    clear(0, offsetof(C, sampledCells));
  }
  clear(offsetof(C, sampledCells), offsetof(C, splatDispatch));
  clear(offsetof(C, leafDispatch), sizeof(C));
  const VkAccessFlags2 readWrite = VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
  memoryBarrier(cmd, VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT,
                readWrite | VK_ACCESS_2_UNIFORM_READ_BIT | VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT);
  if (keep) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, r.splatKeep);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, r.splatKeepLayout.layout, 0, 1, &r.splatKeepSet, 0, nullptr);
    vkCmdDispatchIndirect(cmd, counters, offsetof(gpu::SplatCounters, splatDispatch));
    memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, readWrite);
  }
  // The levels, then the leaves' points (which the last level's arguments sized), then the splat's
  // arguments from the points.
  for (int level = 0; level <= kSplatLevels; ++level) {
    SampleLevel push{level < kSplatLevels ? level : kPlacePoints,
                     kSplatLevels - 1,
                     points.capacity(),
                     points.budget(),
                     lod,
                     points.leafBase()};
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, scene.splatSample);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, r.sceneLayouts.splatSample.layout, 0, 1, &r.splatSampleSet, 0,
                            nullptr);
    vkCmdPushConstants(cmd, r.sceneLayouts.splatSample.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
    vkCmdDispatchIndirect(cmd, counters,
                          level < kSplatLevels ? offsetof(gpu::SplatCounters, sampleDispatch)
                                               : offsetof(gpu::SplatCounters, leafDispatch));
    memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, readWrite);
    int32_t args[2] = {level, points.budget()};
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, r.splatArgs);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, r.splatArgsLayout.layout, 0, 1, &r.splatArgsSet, 0, nullptr);
    vkCmdPushConstants(cmd, r.splatArgsLayout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof args, args);
    vkCmdDispatch(cmd, 1, 1, 1);
    memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT,
                  readWrite | VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT);
  }
}

void recordSplatCompactPass(VkCommandBuffer cmd, const PassResources& r, const SplatPoints& points) {
  const gpu::SplatCounters& c = points.counters();
  const uint32_t empty = uint32_t(points.emptySlots()), end = c.points - empty;
  const VkBuffer counters = points.counterBuffer().buffer;
  // (After the last frame's splat read the points and the counters.)
  memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                VK_ACCESS_2_TRANSFER_WRITE_BIT);
  const uint32_t zeros[2] = {0, 0};
  vkCmdUpdateBuffer(cmd, counters, offsetof(gpu::SplatCounters, holes), sizeof zeros, zeros);
  const VkAccessFlags2 readWrite = VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
  memoryBarrier(cmd, VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                readWrite);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, r.splatKeepLayout.layout, 0, 1, &r.splatKeepSet, 0, nullptr);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, r.splatListHoles);
  vkCmdDispatch(cmd, (empty + SPLAT_POINT_GROUP - 1) / SPLAT_POINT_GROUP, 1, 1);
  memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, readWrite);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, r.splatMoveIntoHoles);
  vkCmdDispatch(cmd, (c.points - end + SPLAT_POINT_GROUP - 1) / SPLAT_POINT_GROUP, 1, 1);
  // The slots in use end there. (The free list and its count are the sampling's to clear.)
  memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, readWrite, VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                VK_ACCESS_2_TRANSFER_WRITE_BIT | VK_ACCESS_2_TRANSFER_READ_BIT);
  vkCmdUpdateBuffer(cmd, counters, offsetof(gpu::SplatCounters, points), sizeof end, &end);
  memoryBarrier(cmd, VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                VK_PIPELINE_STAGE_2_TRANSFER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                VK_ACCESS_2_TRANSFER_READ_BIT | VK_ACCESS_2_TRANSFER_WRITE_BIT | readWrite);
}

void clearSplatVisibility(VkCommandBuffer cmd, const Buffer& visibility) {
  // Nothing yet at any pixel (all ones: the largest key); the last frame's resolve read it.
  memoryBarrier(cmd, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                VK_ACCESS_2_SHADER_SAMPLED_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_READ_BIT, VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                VK_ACCESS_2_TRANSFER_WRITE_BIT);
  vkCmdFillBuffer(cmd, visibility.buffer, 0, VK_WHOLE_SIZE, 0xffffffffu);
  // (And the raster depth, the mesh G-buffer pass's attachment, which the splat tests against.)
  memoryBarrier(cmd, VK_PIPELINE_STAGE_2_TRANSFER_BIT | VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                VK_ACCESS_2_TRANSFER_WRITE_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
}

void recordSplatPass(VkCommandBuffer cmd, const PassResources& r, const SplatPoints& points, bool meshes) {
  clearSplatVisibility(cmd, points.visibility());
  int32_t push[1] = {points.budget()};
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, meshes ? r.splatBehindMeshes : r.splat);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, r.splatLayout.layout, 0, 1, &r.splatSet, 0, nullptr);
  vkCmdPushConstants(cmd, r.splatLayout.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, push);
  vkCmdDispatchIndirect(cmd, points.counterBuffer().buffer, offsetof(gpu::SplatCounters, splatDispatch));
  // (The SDF pass reads the visibility and the points as texel buffers.)
  memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
}

void addSplatDirtyBox(SplatDirtyBoxes& boxes, const SplatDirtyBox& box) {
  auto merged = [&](const SplatDirtyBox& a) { return SplatDirtyBox{glm::min(a.min, box.min), glm::max(a.max, box.max)}; };
  auto volume = [](const SplatDirtyBox& b) {
    glm::vec3 e = b.max - b.min;
    return double(e.x) * e.y * e.z;
  };
  if (boxes.size() < SPLAT_DIRTY_BOXES) {
    boxes.push_back(box);
    return;
  }
  size_t best = 0;
  for (size_t k = 1; k < boxes.size(); ++k)
    if (volume(merged(boxes[k])) < volume(merged(boxes[best]))) best = k;
  boxes[best] = merged(boxes[best]);
}

}  // namespace hybrid
