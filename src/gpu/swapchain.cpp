#include "gpu/swapchain.h"

#include <algorithm>

#include "core/log.h"

namespace hybrid {

void createSwapchain(Context& ctx, Swapchain& sc, VkExtent2D fallback) {
  VkBool32 supported = VK_FALSE;
  VK_CHECK(vkGetPhysicalDeviceSurfaceSupportKHR(ctx.physical, ctx.queueFamily, sc.surface, &supported));
  HYBRID_CHECK(supported, "the graphics queue cannot present to this window");
  VkSurfaceCapabilitiesKHR caps;
  VK_CHECK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(ctx.physical, sc.surface, &caps));
  uint32_t count = 0;
  vkGetPhysicalDeviceSurfaceFormatsKHR(ctx.physical, sc.surface, &count, nullptr);
  std::vector<VkSurfaceFormatKHR> formats(count);
  vkGetPhysicalDeviceSurfaceFormatsKHR(ctx.physical, sc.surface, &count, formats.data());
  // The output image is already sRGB-encoded, so the swapchain must be UNORM (a blit copies it).
  VkSurfaceFormatKHR chosen = formats[0];
  for (auto f : formats)
    if (f.format == VK_FORMAT_B8G8R8A8_UNORM || f.format == VK_FORMAT_R8G8B8A8_UNORM) chosen = f;
  sc.format = chosen.format;
  sc.extent = caps.currentExtent.width != UINT32_MAX ? caps.currentExtent : fallback;
  sc.minImageCount = std::max(2u, caps.minImageCount);
  if (caps.maxImageCount) sc.minImageCount = std::min(sc.minImageCount, caps.maxImageCount);

  VkSwapchainKHR old = sc.swapchain;
  VkSwapchainCreateInfoKHR ci{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
  ci.surface = sc.surface;
  ci.minImageCount = sc.minImageCount;
  ci.imageFormat = chosen.format;
  ci.imageColorSpace = chosen.colorSpace;
  ci.imageExtent = sc.extent;
  ci.imageArrayLayers = 1;
  ci.imageUsage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
  sc.readable = caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT;  // (for a copy of what the window shows)
  if (sc.readable) ci.imageUsage |= VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  ci.preTransform = caps.currentTransform;
  ci.compositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
  ci.presentMode = VK_PRESENT_MODE_FIFO_KHR;  // always supported
  ci.clipped = VK_TRUE;
  ci.oldSwapchain = old;
  VK_CHECK(vkCreateSwapchainKHR(ctx.device, &ci, nullptr, &sc.swapchain));
  for (VkImageView v : sc.views) vkDestroyImageView(ctx.device, v, nullptr);
  if (old) vkDestroySwapchainKHR(ctx.device, old, nullptr);

  vkGetSwapchainImagesKHR(ctx.device, sc.swapchain, &count, nullptr);
  sc.images.resize(count);
  vkGetSwapchainImagesKHR(ctx.device, sc.swapchain, &count, sc.images.data());
  sc.views.resize(count);
  for (uint32_t i = 0; i < count; ++i) {
    VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vi.image = sc.images[i];
    vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vi.format = sc.format;
    vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    VK_CHECK(vkCreateImageView(ctx.device, &vi, nullptr, &sc.views[i]));
  }
}

void destroySwapchainImages(Context& ctx, Swapchain& sc) {
  for (VkImageView v : sc.views) vkDestroyImageView(ctx.device, v, nullptr);
  sc.views.clear();
  if (sc.swapchain) vkDestroySwapchainKHR(ctx.device, sc.swapchain, nullptr);
  sc.swapchain = VK_NULL_HANDLE;
}

}  // namespace hybrid
