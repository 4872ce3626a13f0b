#pragma once
// The window's swapchain: FIFO presentation, recreated on resize or when out of date.
#include <vulkan/vulkan.h>

#include <vector>

#include "gpu/context.h"

namespace hybrid {

struct Swapchain {
  VkSurfaceKHR surface = VK_NULL_HANDLE;
  VkSwapchainKHR swapchain = VK_NULL_HANDLE;
  VkFormat format = VK_FORMAT_B8G8R8A8_UNORM;
  VkExtent2D extent{};
  std::vector<VkImage> images;
  std::vector<VkImageView> views;
  uint32_t minImageCount = 2;
  bool readable = false;  // its images can be copied from (what the window shows, for --window-out)
};

// Creates (or re-creates, reusing `sc.surface`) the swapchain at the surface's current size.
void createSwapchain(Context& ctx, Swapchain& sc, VkExtent2D fallback);
void destroySwapchainImages(Context& ctx, Swapchain& sc);  // views and swapchain, not the surface

}  // namespace hybrid
