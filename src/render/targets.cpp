#include "render/targets.h"

#include "shaders/shared/bindings.h"

namespace hybrid {

static VkSampler createClampedSampler(Context& ctx, VkFilter filter) {
  VkSamplerCreateInfo si{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  si.magFilter = si.minFilter = filter;
  si.addressModeU = si.addressModeV = si.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  VkSampler s;
  VK_CHECK(vkCreateSampler(ctx.device, &si, nullptr, &s));
  return s;
}

Targets createTargets(Context& ctx, VkExtent2D e, bool packedResolved) {
  Targets t;
  t.extent = e;
  const VkImageUsageFlags gbuffer = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT |
                                    VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  const VkImageUsageFlags storage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  t.depth = createImage(ctx, e, VK_FORMAT_D32_SFLOAT,
                        VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
  t.albedo = createImage(ctx, e, kGBufferFormats[0], gbuffer);
  t.normal = createImage(ctx, e, kGBufferFormats[1], gbuffer);
  t.emissive = createImage(ctx, e, kGBufferFormats[2], gbuffer);
  t.aux = createImage(ctx, e, kGBufferFormats[3], gbuffer);
  t.rasterDepth = createImage(ctx, e, kRasterDepthFormat, gbuffer);
  t.hdr = createImage(ctx, e, VK_FORMAT_R16G16B16A16_SFLOAT, storage);
  t.reflection = createImage(ctx, e, VK_FORMAT_R16G16B16A16_SFLOAT, storage);
  t.resolved = packedResolved ? createImage(ctx, e, VK_FORMAT_R32G32B32A32_UINT, storage)
                              : createImage(ctx, e, VK_FORMAT_R16G16B16A16_SFLOAT,
                                            storage | VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT);
  t.ldr = createImage(ctx, e, VK_FORMAT_R8G8B8A8_UNORM, storage | VK_IMAGE_USAGE_SAMPLED_BIT);  // (the window samples it)
  t.coneStart = createImage(ctx, {(e.width + CONE_TILE - 1) / CONE_TILE, (e.height + CONE_TILE - 1) / CONE_TILE},
                            kConeStartFormat, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT);
  t.transmittance = createImage(ctx, e, VK_FORMAT_R32_SFLOAT, storage | VK_IMAGE_USAGE_TRANSFER_DST_BIT);
  // (A k x smaller corner of each used; written as storage, read through samplers.)
  for (int i = 0; i < 2; ++i) {
    const VkImageUsageFlags grid = storage | VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    t.cloudGrid[i] = createImage(ctx, e, VK_FORMAT_R16G16B16A16_SFLOAT, grid);
    t.cloudGridDepth[i] = createImage(ctx, e, VK_FORMAT_R32_SFLOAT, grid);
  }
  t.cloudFallback = createBuffer(ctx, 16 + 4 * VkDeviceSize(e.width) * e.height,
                                 VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT |
                                     VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                 false);
  // (Cleared once: a bilinear read of the history at its rectangle's edge weighs its neighbours by
  // 0, and 0 times a NaN left in fresh memory is NaN.)
  ctx.submitNow([&](VkCommandBuffer cmd) {
    VkImageSubresourceRange all{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    VkClearColorValue zero{};
    for (Image* i : {&t.cloudGrid[0], &t.cloudGridDepth[0], &t.cloudGrid[1], &t.cloudGridDepth[1]}) {
      imageBarrier(cmd, *i, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_NONE, 0,
                   VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
      vkCmdClearColorImage(cmd, i->image, VK_IMAGE_LAYOUT_GENERAL, &zero, 1, &all);
      imageBarrier(cmd, *i, VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                   VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                   VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
    }
  });
  t.cloudReads = createImage(ctx, e, VK_FORMAT_R32G32B32A32_SFLOAT, storage | VK_IMAGE_USAGE_TRANSFER_DST_BIT);
  VkDeviceSize tiles = lightingTileCount(e);
  t.lightingTileBounds = createBuffer(ctx, 4 * LIGHTING_TILE_BOUND_UINTS * tiles, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT, false);
  t.lightingTiles = createBuffer(ctx, 16 * LIGHTING_VARIANTS * (1 + tiles),
                                 VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT |
                                     VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                 true);  // (mapped: Frame::lightingTiles reads the two counts)
  t.resolveTiles = createBuffer(ctx, 32 + 4 * 2 * tiles,
                                 VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT |
                                     VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                 true);
  t.nearest = createClampedSampler(ctx, VK_FILTER_NEAREST);
  return t;
}

void destroyTargets(Context& ctx, Targets& t) {
  for (Image* i : {&t.depth, &t.albedo, &t.normal, &t.emissive, &t.aux, &t.rasterDepth, &t.hdr, &t.reflection, &t.resolved, &t.ldr,
                   &t.coneStart, &t.transmittance, &t.cloudGrid[0], &t.cloudGridDepth[0], &t.cloudGrid[1], &t.cloudGridDepth[1], &t.cloudReads})
    destroyImage(ctx, *i);
  destroyBuffer(ctx, t.cloudFallback);
  destroyBuffer(ctx, t.lightingTiles);
  destroyBuffer(ctx, t.lightingTileBounds);
  destroyBuffer(ctx, t.resolveTiles);
  if (t.nearest) vkDestroySampler(ctx.device, t.nearest, nullptr);
  t = {};
}

History createHistory(Context& ctx, VkExtent2D e) {
  History h;
  const VkImageUsageFlags usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  for (int i = 0; i < 2; ++i) {
    h.color[i] = createImage(ctx, e, VK_FORMAT_R16G16B16A16_SFLOAT, usage);
    h.geometry[i] = createImage(ctx, e, VK_FORMAT_R32G32_UINT, usage);
  }
  h.surfaceDepth = createImage(ctx, e, VK_FORMAT_R32_SFLOAT, usage);
  // Always GENERAL: written as storage, read as sampled, never in between.
  ctx.submitNow([&](VkCommandBuffer cmd) {
    for (Image* i : {&h.color[0], &h.color[1], &h.geometry[0], &h.geometry[1], &h.surfaceDepth})
      imageBarrier(cmd, *i, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_NONE, 0,
                   VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                   VK_ACCESS_2_SHADER_SAMPLED_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
  });
  h.linear = createClampedSampler(ctx, VK_FILTER_LINEAR);
  return h;
}

uint32_t lightingTileCount(VkExtent2D e) {
  return ((e.width + LIGHTING_TILE - 1) / LIGHTING_TILE) * ((e.height + LIGHTING_TILE - 1) / LIGHTING_TILE);
}

uint32_t temporalTileCount(VkExtent2D grid) {
  return ((grid.width + TEMPORAL_TILE) / TEMPORAL_TILE) * ((grid.height + TEMPORAL_TILE) / TEMPORAL_TILE);
}

Buffer createTemporalTiles(Context& ctx, VkExtent2D grid) {
  VkDeviceSize bytes = TEMPORAL_TILE_LISTS * (16 + sizeof(uint32_t) * VkDeviceSize(temporalTileCount(grid)));
  return createBuffer(ctx, bytes,
                      VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                      true);  // (mapped: Frame::temporalTiles reads the counts)
}

void destroyHistory(Context& ctx, History& h) {
  for (Image* i : {&h.color[0], &h.color[1], &h.geometry[0], &h.geometry[1], &h.surfaceDepth}) destroyImage(ctx, *i);
  if (h.linear) vkDestroySampler(ctx.device, h.linear, nullptr);
  h = {};
}

}  // namespace hybrid
