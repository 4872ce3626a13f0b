#include <glm/gtc/packing.hpp>
#include <algorithm>
#include <cstring>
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

// Every output image but the colour, at the output's size.
void allocateOutputs(FrameOutputs& out, VkExtent2D e) {
  out.depth = floatImage(e, 1);
  out.layer = floatImage(e, 1);
  out.steps = floatImage(e, 1);
  out.evals = floatImage(e, 1);
  out.normal = floatImage(e, 3);
  out.linear = floatImage(e, 3);
  out.transmittance = floatImage(e, 1);
  out.cloudReads = floatImage(e, 1);
  out.cloudVoxelReads = floatImage(e, 1);
}

}  // namespace

FrameOutputs Frame::readback() {
  Context& ctx = ctx_;
  VkExtent2D e = targets_.extent;
  size_t n = size_t(e.width) * e.height;
  FrameOutputs out;
  out.color = {int(e.width), int(e.height), download(ctx, targets_.ldr, VK_IMAGE_LAYOUT_GENERAL, 4)};
  if (!sampling_.reference()) {
    sampledOutputs(out);
    readTransmittance(out);
    return out;
  }

  const VkImageLayout ro = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
  std::vector<uint8_t> depthBytes = download(ctx, targets_.depth, ro, 4);
  std::vector<uint8_t> auxBytes = download(ctx, targets_.aux, ro, 16);
  std::vector<uint8_t> normalBytes = download(ctx, targets_.normal, ro, 8);
  std::vector<uint8_t> linearBytes = download(ctx, targets_.resolved, VK_IMAGE_LAYOUT_GENERAL, 8);
  const uint16_t* linear = reinterpret_cast<const uint16_t*>(linearBytes.data());
  const float* depth = reinterpret_cast<const float*>(depthBytes.data());
  const float* aux = reinterpret_cast<const float*>(auxBytes.data());
  const uint16_t* normal = reinterpret_cast<const uint16_t*>(normalBytes.data());

  allocateOutputs(out, e);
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
  readTransmittance(out);
  return out;
}

// The clouds pass's transmittance; 1 everywhere when the scene has no clouds (the pass did not run).
void Frame::readTransmittance(FrameOutputs& out) {
  std::fill(out.transmittance.pixels.begin(), out.transmittance.pixels.end(), 1.0f);
  if (!hasClouds()) return;
  std::vector<uint8_t> bytes = download(ctx_, targets_.transmittance, VK_IMAGE_LAYOUT_GENERAL, 4);
  std::memcpy(out.transmittance.pixels.data(), bytes.data(), bytes.size());
  bytes = download(ctx_, targets_.cloudReads, VK_IMAGE_LAYOUT_GENERAL, 16);
  std::vector<float> counts(bytes.size() / 4);  // (lookups, voxel reads, 0, 0)
  std::memcpy(counts.data(), bytes.data(), bytes.size());
  for (size_t k = 0; k < out.cloudReads.pixels.size() && 4 * k + 1 < counts.size(); ++k)
    out.cloudReads.pixels[k] = counts[4 * k], out.cloudVoxelReads.pixels[k] = counts[4 * k + 1];
}

// Below render scale 1: the geometry the temporal pass wrote for every output pixel, and the
// steps and evaluations of the sample of each pixel's block.
void Frame::sampledOutputs(FrameOutputs& out) {
  Context& ctx = ctx_;
  VkExtent2D e = targets_.extent, g = sampled_.extent;
  size_t n = size_t(e.width) * e.height;
  std::vector<uint8_t> geometryBytes = download(ctx, history_.geometry[lastWritten_], VK_IMAGE_LAYOUT_GENERAL, 8);
  std::vector<uint8_t> auxBytes = download(ctx, sampled_.aux, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, 16);
  const Image& linearImage = overHistory() ? targets_.resolved : history_.color[lastWritten_];
  std::vector<uint8_t> linearBytes = download(ctx, linearImage, VK_IMAGE_LAYOUT_GENERAL, 8);
  const uint32_t* geometry = reinterpret_cast<const uint32_t*>(geometryBytes.data());
  const float* aux = reinterpret_cast<const float*>(auxBytes.data());
  const uint16_t* linear = reinterpret_cast<const uint16_t*>(linearBytes.data());
  allocateOutputs(out, e);
  int k = sampling_.stride;
  for (size_t i = 0; i < n; ++i) {
    const uint32_t* t = &geometry[2 * i];  // (shaders/lib/packing.glsl's packGeometry)
    float depth;
    std::memcpy(&depth, &t[0], 4);
    out.depth.pixels[i] = depth;
    uint32_t layer = t[1] >> 24 & 3u;
    out.layer.pixels[i] = float(layer);
    glm::vec3 normal(0.0f);
    if (layer != 0) {  // octahedral, 12 bits a component
      glm::vec2 oct = glm::vec2(float(t[1] & 4095u), float(t[1] >> 12 & 4095u)) / 4095.0f * 2.0f - 1.0f;
      normal = glm::vec3(oct, 1.0f - std::abs(oct.x) - std::abs(oct.y));
      if (normal.z < 0)
        normal = glm::vec3((1.0f - std::abs(oct.y)) * (oct.x >= 0 ? 1.0f : -1.0f),
                           (1.0f - std::abs(oct.x)) * (oct.y >= 0 ? 1.0f : -1.0f), normal.z);
      normal = glm::normalize(normal);
    }
    int x = int(i % e.width), y = int(i / e.width);
    int sx = std::clamp((x - lastPhase_.x) / k, 0, int(g.width) - 1), sy = std::clamp((y - lastPhase_.y) / k, 0, int(g.height) - 1);
    size_t s = size_t(sy) * g.width + sx;
    out.steps.pixels[i] = aux[4 * s + 1];
    out.evals.pixels[i] = aux[4 * s + 2];
    for (int c = 0; c < 3; ++c) {
      out.normal.pixels[3 * i + c] = normal[c];
      out.linear.pixels[3 * i + c] = glm::unpackHalf1x16(linear[4 * i + c]);
    }
  }
}

}  // namespace hybrid
