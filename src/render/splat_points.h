#pragma once
// Splat mode's GPU data (DESIGN.md frame step 3): the sampler's two lists of cells, its counters
// and indirect dispatches, the points (kept while the camera and the scene stand) with the cell
// each was sampled in, the list of empty point slots, and the visibility buffer of the output's
// pixels. The points stay in their slots (`budget` of them) from one sampling to the next: a
// resampling frees the slots of those it does not keep and fills them first (gpu::SplatCounters).
// Past the slots, room for as many leaves: the sampler's cells that become points. In march mode,
// buffers of one element each (bound, unused).
#include <glm/glm.hpp>

#include "gpu/resources.h"
#include "shaders/shared/bindings.h"

namespace hybrid {

class SplatPoints {
 public:
  // `budget` points (0: march mode, the placeholders), for an output of `extent`.
  SplatPoints(Context& ctx, int budget, VkExtent2D extent);
  ~SplatPoints();
  SplatPoints(const SplatPoints&) = delete;
  SplatPoints& operator=(const SplatPoints&) = delete;

  int budget() const { return budget_; }
  VkExtent2D extent() const { return extent_; }
  int capacity() const { return capacity_; }  // split cells per level's list (their children: eight times as many)
  // What the last sampling left (host-visible: read after the frame's submission finished).
  const gpu::SplatCounters& counters() const { return *static_cast<const gpu::SplatCounters*>(counters_.mapped); }
  size_t points() const;      // the points in the slots
  size_t emptySlots() const;  // the slots up to the last one used that hold none
  int leafBase() const { return budget_; }  // the first leaf's place, past the slots

  const Buffer& cells() const { return cells_; }
  const Buffer& counterBuffer() const { return counters_; }
  const Buffer& keepParams() const { return keepParams_; }  // (gpu::SplatKeepParams)
  const Buffer& pointBuffer() const { return points_; }
  const Buffer& pointCells() const { return pointCells_; }
  const Buffer& freeSlots() const { return freeSlots_; }
  const Buffer& visibility() const { return visibility_; }

 private:
  Context& ctx_;
  int budget_ = 0, capacity_ = 0;
  VkExtent2D extent_;
  Buffer cells_, counters_, keepParams_, points_, pointCells_, freeSlots_, visibility_;
};

}  // namespace hybrid
