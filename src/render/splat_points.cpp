#include "render/splat_points.h"

#include <algorithm>

namespace hybrid {

SplatPoints::SplatPoints(Context& ctx, int budget, VkExtent2D extent) : ctx_(ctx), budget_(budget), extent_(extent) {
  const VkBufferUsageFlags storage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  // A level's list holds as many cells as there may be points, at least 64 k (the coarse levels),
  // as the records of the split cells of the level above, eight cells each.
  capacity_ = budget > 0 ? std::max(budget, 1 << 16) / 8 : 1;
  cells_ = createBuffer(ctx, 2 * size_t(capacity_) * sizeof(glm::vec4), storage, false);
  counters_ = createBuffer(ctx, sizeof(gpu::SplatCounters),
                          storage | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true);
  *static_cast<gpu::SplatCounters*>(counters_.mapped) = {};
  keepParams_ = createBuffer(ctx, sizeof(gpu::SplatKeepParams), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                             false);
  // (The SDF pass reads the points and the visibility as texel buffers: on llvmpipe a storage
  // buffer is read lane by lane, a texel fetch as a gather.)
  const VkBufferUsageFlags read = storage | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;
  const size_t slots = size_t(std::max(budget, 1)), slotsAndLeaves = 2 * slots;
  points_ = createBuffer(ctx, 2 * slotsAndLeaves * sizeof(glm::vec4), read, false);  // (two vec4 a point)
  points_.view = createBufferView(ctx, points_, VK_FORMAT_R32G32B32A32_SFLOAT);
  pointCells_ = createBuffer(ctx, slotsAndLeaves * sizeof(glm::vec4), storage, false);
  freeSlots_ = createBuffer(ctx, slots * sizeof(uint32_t), storage, false);
  size_t pixels = budget > 0 ? size_t(extent.width) * extent.height : 1;
  visibility_ = createBuffer(ctx, pixels * sizeof(uint64_t), read, false);
  visibility_.view = createBufferView(ctx, visibility_, VK_FORMAT_R32G32_UINT);
}

SplatPoints::~SplatPoints() {
  for (Buffer* b : {&cells_, &counters_, &keepParams_, &points_, &pointCells_, &freeSlots_, &visibility_}) destroyBuffer(ctx_, *b);
}

size_t SplatPoints::emptySlots() const {
  // (Those the keep pass listed that the sampling did not fill.)
  const gpu::SplatCounters& c = counters();
  return c.freeSlots > c.placed ? c.freeSlots - c.placed : 0;
}

size_t SplatPoints::points() const { return std::min<size_t>(counters().points, size_t(budget_)) - emptySlots(); }

}  // namespace hybrid
