#pragma once
// The Vulkan instance, device and queue: a discrete or integrated GPU when there is one, lavapipe
// otherwise; headless, or with the extensions a GLFW surface needs.
#include <vulkan/vulkan.h>

#include <atomic>
#include <string>
#include <vector>

#include "core/error.h"
#include "gpu/vk_check.h"

namespace hybrid {

struct ContextOptions {
  bool validation = false;  // Khronos validation layer; every message is counted (and printed)
  bool window = false;      // enable the surface and swapchain extensions
};

struct Context {
  VkInstance instance = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
  VkPhysicalDevice physical = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  VkQueue queue = VK_NULL_HANDLE;
  uint32_t queueFamily = 0;
  VkCommandPool commandPool = VK_NULL_HANDLE;
  VkPhysicalDeviceProperties properties{};
  VkPhysicalDeviceMemoryProperties memory{};
  std::string deviceName;
  bool validation = false;
  bool int64Atomics = false;  // shaderInt64 and shaderBufferInt64Atomics, enabled (splat mode needs them)
  // The lighting pass's tiles (lighting.tiles): points of LIGHTING_TILE pixels (enabled) and subgroup
  // arithmetic in compute shaders.
  bool lightingTiles = false;

  static Expected<Context*> create(const ContextOptions& options);
  ~Context();

  uint32_t memoryType(uint32_t bits, VkMemoryPropertyFlags flags) const;
  // Records with `record` into a one-time command buffer, submits and waits.
  template <class F>
  void submitNow(F&& record) {
    VkCommandBuffer cmd = beginOneTime();
    record(cmd);
    endOneTime(cmd);
  }
  VkCommandBuffer beginOneTime();
  void endOneTime(VkCommandBuffer cmd);

  // Validation messages seen so far (warnings and errors); tests assert this stays 0.
  static std::atomic<int> validationMessages;
};

// True when HYBRID_VALIDATION=1 is set (ctest sets it for every test).
bool validationRequestedByEnvironment();

}  // namespace hybrid
