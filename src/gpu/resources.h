#pragma once
// Buffers and images: plain structs with one owner, destroyed explicitly.
#include <vulkan/vulkan.h>

#include "gpu/context.h"

namespace hybrid {

struct Buffer {
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkDeviceSize size = 0;
  void* mapped = nullptr;  // host-visible buffers stay mapped
  VkBufferView view = VK_NULL_HANDLE;  // texel buffers: a view of the whole buffer
};

Buffer createBuffer(Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, bool hostVisible);
// A host-visible uniform texel buffer of `format` texels, with its view. Shaders fetch texels with a
// per-pixel index as a gather (llvmpipe reads storage buffers lane by lane).
Buffer createTexelBuffer(Context& ctx, VkDeviceSize size, VkFormat format);
// A view of the whole of `buffer` as `format` texels (the buffer made with a texel-buffer usage).
VkBufferView createBufferView(Context& ctx, const Buffer& buffer, VkFormat format);
void destroyBuffer(Context& ctx, Buffer& buffer);

struct Image {
  VkImage image = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkImageView view = VK_NULL_HANDLE;
  VkFormat format = VK_FORMAT_UNDEFINED;
  VkExtent2D extent{};
  VkImageAspectFlags aspect = VK_IMAGE_ASPECT_COLOR_BIT;
};

// A 2D image (or, with `cube`, a cube of six layers) with `mipLevels` levels and a view of all.
Image createImage(Context& ctx, VkExtent2D extent, VkFormat format, VkImageUsageFlags usage, uint32_t mipLevels = 1,
                  bool cube = false);
void destroyImage(Context& ctx, Image& image);

// Buffers and images alive now (created, not yet destroyed): the soak test's device-memory check.
int liveDeviceAllocations();

// One image layout transition between the given stages: of every level and layer, or of `range`.
void imageBarrier(VkCommandBuffer cmd, const Image& image, VkImageLayout from, VkImageLayout to,
                  VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess, VkPipelineStageFlags2 dstStage,
                  VkAccessFlags2 dstAccess, const VkImageSubresourceRange* range = nullptr);

}  // namespace hybrid
