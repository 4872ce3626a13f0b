#include "gpu/timestamps.h"

namespace hybrid {

void Timestamps::create(Context& ctx, uint32_t maxPasses) {
  max_ = maxPasses;
  VkQueryPoolCreateInfo ci{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
  ci.queryType = VK_QUERY_TYPE_TIMESTAMP;
  ci.queryCount = maxPasses * 2;
  VK_CHECK(vkCreateQueryPool(ctx.device, &ci, nullptr, &pool_));
  period_ = ctx.properties.limits.timestampPeriod;
}

void Timestamps::destroy(Context& ctx) {
  if (pool_) vkDestroyQueryPool(ctx.device, pool_, nullptr);
  pool_ = VK_NULL_HANDLE;
}

void Timestamps::reset(VkCommandBuffer cmd) {
  vkCmdResetQueryPool(cmd, pool_, 0, max_ * 2);
  names_.clear();
  open_.clear();
}

void Timestamps::begin(VkCommandBuffer cmd, const char* pass) {
  if (names_.size() >= max_) {
    open_.push_back(-1);
    return;
  }
  vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, pool_, uint32_t(names_.size() * 2));
  open_.push_back(int(names_.size()));
  names_.push_back(pass);
}

void Timestamps::end(VkCommandBuffer cmd) {
  if (open_.empty()) return;
  int pass = open_.back();
  open_.pop_back();
  if (pass >= 0) vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, pool_, uint32_t(pass * 2 + 1));
}

std::vector<std::pair<std::string, double>> Timestamps::read(Context& ctx) {
  std::vector<std::pair<std::string, double>> out;
  if (names_.empty()) return out;
  std::vector<uint64_t> ticks(names_.size() * 2);
  VK_CHECK(vkGetQueryPoolResults(ctx.device, pool_, 0, uint32_t(ticks.size()), ticks.size() * 8, ticks.data(), 8,
                                 VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
  for (size_t i = 0; i < names_.size(); ++i)
    out.push_back({names_[i], double(ticks[2 * i + 1] - ticks[2 * i]) * period_ * 1e-6});
  return out;
}

}  // namespace hybrid
