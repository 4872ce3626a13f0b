#pragma once
// GPU pass timings from timestamp queries: one pair per named pass (a pass may hold others).
#include <vulkan/vulkan.h>

#include <string>
#include <vector>

#include "gpu/context.h"

namespace hybrid {

class Timestamps {
 public:
  void create(Context& ctx, uint32_t maxPasses);
  void destroy(Context& ctx);
  void reset(VkCommandBuffer cmd);
  void begin(VkCommandBuffer cmd, const char* pass);
  void end(VkCommandBuffer cmd);
  // After the submission finished: milliseconds per pass, in recording order.
  std::vector<std::pair<std::string, double>> read(Context& ctx);

 private:
  VkQueryPool pool_ = VK_NULL_HANDLE;
  uint32_t max_ = 0;
  std::vector<std::string> names_;
  std::vector<int> open_;  // the passes begun and not ended, innermost last (-1: past max_, not timed)
  double period_ = 1;
};

}  // namespace hybrid
