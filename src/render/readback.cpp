#include <glm/gtc/packing.hpp>
#include <limits>

#include "render/frame.h"

namespace hybrid {

namespace {

// Copies one image (in `layout`) to a host buffer and returns its bytes.
std::vector<uint8_t> download(Context& ctx, const Image& img, VkImageLayout layout, size_t texelBytes) {
  size_t bytes = size_t(img.extent.width) * img.extent.height * texelBytes;
  Buffer staging = createBuffer(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
  ctx.submitNow([&](VkCommandBuffer cmd) {
    imageBarrier(cmd, img, layout, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                 VK_ACCESS_2_MEMORY_WRITE_BIT, VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
    VkBufferImageCopy region{};
    region.imageSubresource = {img.aspect, 0, 0, 1};
    region.imageExtent = {img.extent.width, img.extent.height, 1};
    vkCmdCopyImageToBuffer(cmd, img.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, staging.buffer, 1, &region);
    imageBarrier(cmd, img, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, layout, VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                 VK_ACCESS_2_TRANSFER_READ_BIT, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT);
  });
  std::vector<uint8_t> out(static_cast<uint8_t*>(staging.mapped), static_cast<uint8_t*>(staging.mapped) + bytes);
  destroyBuffer(ctx, staging);
  return out;
}

FloatImage floatImage(VkExtent2D e, int channels) {
  FloatImage f;
  f.width = int(e.width);
  f.height = int(e.height);
  f.channels = channels;
  f.pixels.resize(size_t(f.width) * f.height * channels);
  return f;
}

}  // namespace

FrameOutputs Frame::readback() {
  Context& ctx = ctx_;
  VkExtent2D e = targets_.extent;
  size_t n = size_t(e.width) * e.height;
  FrameOutputs out;
  out.color = {int(e.width), int(e.height), download(ctx, targets_.ldr, VK_IMAGE_LAYOUT_GENERAL, 4)};

  const VkImageLayout ro = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
  std::vector<uint8_t> depthBytes = download(ctx, targets_.depth, ro, 4);
  std::vector<uint8_t> auxBytes = download(ctx, targets_.aux, ro, 16);
  std::vector<uint8_t> normalBytes = download(ctx, targets_.normal, ro, 8);
  std::vector<uint8_t> linearBytes = download(ctx, targets_.resolved, VK_IMAGE_LAYOUT_GENERAL, 8);
  const uint16_t* linear = reinterpret_cast<const uint16_t*>(linearBytes.data());
  const float* depth = reinterpret_cast<const float*>(depthBytes.data());
  const float* aux = reinterpret_cast<const float*>(auxBytes.data());
  const uint16_t* normal = reinterpret_cast<const uint16_t*>(normalBytes.data());

  out.depth = floatImage(e, 1);
  out.layer = floatImage(e, 1);
  out.steps = floatImage(e, 1);
  out.evals = floatImage(e, 1);
  out.normal = floatImage(e, 3);
  out.linear = floatImage(e, 3);
  double nearZ = scene_.camera.near, farZ = scene_.camera.far;
  for (size_t i = 0; i < n; ++i) {
    out.layer.pixels[i] = aux[4 * i];
    out.steps.pixels[i] = aux[4 * i + 1];
    out.evals.pixels[i] = aux[4 * i + 2];
    // Linear view depth from reversed Z in double precision: nf / (d (f - n) + n).
    double d = depth[i];
    out.depth.pixels[i] = d <= 0 ? std::numeric_limits<float>::infinity()
                                 : float(nearZ * farZ / (d * (farZ - nearZ) + nearZ));
    for (int c = 0; c < 3; ++c) {
      out.normal.pixels[3 * i + c] = glm::unpackHalf1x16(normal[4 * i + c]);
      out.linear.pixels[3 * i + c] = glm::unpackHalf1x16(linear[4 * i + c]);
    }
  }
  return out;
}

}  // namespace hybrid
