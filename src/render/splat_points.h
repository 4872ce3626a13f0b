#pragma once
// Splat mode's GPU data (DESIGN.md frame step 3): the sampler's two lists of cells, its counters
// and indirect dispatches, the points (kept while the camera and the scene stand) with the cell
// each was sampled in, and the visibility buffer of the output's pixels. The points are held twice,
// in two halves that sampling takes in turn: a resampling after an edit copies the points it keeps
// from the last half into the next and adds the new ones there. In march mode, buffers of one
// element each (bound, unused).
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
  size_t points() const { return std::min<size_t>(counters().points, size_t(budget_)); }
  // The half that holds the current points (first point's index), and the one a sampling fills next.
  int pointBase() const { return half_ * budget_; }
  int nextPointBase() const { return (1 - half_) * budget_; }
  void flip() { half_ = 1 - half_; }  // a sampling was recorded into the next half

  const Buffer& cells() const { return cells_; }
  const Buffer& counterBuffer() const { return counters_; }
  const Buffer& keepParams() const { return keepParams_; }  // (gpu::SplatKeepParams)
  const Buffer& pointBuffer() const { return points_; }
  const Buffer& pointCells() const { return pointCells_; }
  const Buffer& visibility() const { return visibility_; }

 private:
  Context& ctx_;
  int budget_ = 0, capacity_ = 0;
  int half_ = 0;
  VkExtent2D extent_;
  Buffer cells_, counters_, keepParams_, points_, pointCells_, visibility_;
};

}  // namespace hybrid
