#include "render/sky_texture.h"

#include <cstring>

#include "core/image_io.h"

namespace hybrid {

std::string skyKey(const Sky& sky) {
  if (sky.type != Sky::Type::cubemap) return "";
  std::string key;
  for (const std::string& f : sky.faces) key += f + "\n";
  return key;
}

Expected<SkyTexture> loadSkyTexture(Context& ctx, const Scene& scene) {
  std::vector<Rgba8Image> faces(6);
  if (scene.sky.type == Sky::Type::cubemap) {
    for (int i = 0; i < 6; ++i) {
      auto img = readImage(scene.sky.faces[i]);
      std::string where = "/sky/faces/" + std::to_string(i);
      if (!img) return Error{scene.path, where, img.error().message()};
      if (img->width != img->height) return Error{scene.path, where, scene.sky.faces[i] + ": a cube face must be square"};
      if (i > 0 && img->width != faces[0].width)
        return Error{scene.path, where, scene.sky.faces[i] + ": every face must have the size of the first"};
      faces[i] = std::move(*img);
    }
  } else {
    for (auto& f : faces) f = {1, 1, {255, 255, 255, 255}};
  }
  uint32_t size = uint32_t(faces[0].width);
  SkyTexture sky;
  sky.key = skyKey(scene.sky);
  sky.image = createImage(ctx, {size, size}, VK_FORMAT_R8G8B8A8_SRGB,
                          VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT, 1, true);
  Image& img = sky.image;

  size_t faceBytes = size_t(size) * size * 4;
  Buffer staging = createBuffer(ctx, faceBytes * 6, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true);
  for (int i = 0; i < 6; ++i) std::memcpy(static_cast<uint8_t*>(staging.mapped) + faceBytes * i, faces[i].pixels.data(), faceBytes);
  ctx.submitNow([&](VkCommandBuffer cmd) {
    imageBarrier(cmd, img, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, 0,
                 VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 6};
    region.imageExtent = {size, size, 1};
    vkCmdCopyBufferToImage(cmd, staging.buffer, img.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
    imageBarrier(cmd, img, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                 VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                 VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
  });
  destroyBuffer(ctx, staging);

  VkSamplerCreateInfo si{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  si.magFilter = si.minFilter = VK_FILTER_LINEAR;
  si.addressModeU = si.addressModeV = si.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  VK_CHECK(vkCreateSampler(ctx.device, &si, nullptr, &sky.sampler));
  return sky;
}

void destroySkyTexture(Context& ctx, SkyTexture& sky) {
  destroyImage(ctx, sky.image);
  if (sky.sampler) vkDestroySampler(ctx.device, sky.sampler, nullptr);
  sky = {};
}

}  // namespace hybrid
