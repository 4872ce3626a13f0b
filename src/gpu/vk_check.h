#pragma once
#include <vulkan/vulkan.h>

namespace hybrid {
const char* vkResultName(VkResult result);
[[noreturn]] void vkFailed(const char* file, int line, const char* call, VkResult result);
}  // namespace hybrid

// Every Vulkan call is checked in every build: file:line, the call, the result name, abort.
#define VK_CHECK(call)                                                       \
  do {                                                                       \
    VkResult vk_check_result_ = (call);                                      \
    if (vk_check_result_ < 0) ::hybrid::vkFailed(__FILE__, __LINE__, #call, vk_check_result_); \
  } while (0)
