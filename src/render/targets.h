#pragma once
// The frame's render targets: reversed-Z depth, the G-buffer, HDR and reflection buffers, output.
#include "gpu/resources.h"

namespace hybrid {

struct Targets {
  VkExtent2D extent{};
  Image depth;       // D32_SFLOAT, reversed Z
  Image albedo;      // RGBA16F: rgb albedo, a metallic
  Image normal;      // RGBA16F: xyz normal, w roughness
  Image emissive;    // RGBA16F: rgb emissive, a fast-AO factor
  Image aux;         // RGBA32F: layer, steps, primitive evaluations (SDF pass), the SDF surface's top-level node (-1: none)
  Image rasterDepth; // R32F: the mesh depth, written by the G-buffer pass, sampled by the SDF pass
  Image hdr;         // RGBA16F: lit colour
  Image reflection;  // RGBA16F: reflected radiance
  Image resolved;    // RGBA16F: lit colour + resolved reflection (the sampled grid's: RGBA32UI, packed)
  Image ldr;         // RGBA8: tonemapped, sRGB-encoded
  Image coneStart;   // R32F, a texel per CONE_TILE^2 output pixels: where their rays may start
  Image transmittance;  // R32F: what the primary ray sees through the clouds (written by the clouds pass)
  // Below clouds.scale 1: the clouds per k x k block (RGBA16F light and transmittance, R32F view
  // depth), twice: one written each frame, the other the last frame's (temporal reuse); GENERAL.
  Image cloudGrid[2], cloudGridDepth[2];
  Buffer cloudFallback;  // the composite's pixels that march their own rays (shaders/lib/cloud_fallback.glsl)
  Image cloudReads;  // RGBA32F (xy): the clouds pass's density lookups per output pixel, and its voxel reads
  // The lighting pass's tiles: an indirect draw per variant of its shader and room to list every
  // tile for each (their points are a vertex buffer), and each tile's bounds
  // (shaders/lighting_tiles.comp.glsl).
  Buffer lightingTiles, lightingTileBounds;
  // The same tiles for the reflection resolve: two indirect dispatches (blurred tiles, plain ones),
  // then room to list every tile twice (mapped: Frame::resolveTiles reads the two counts).
  Buffer resolveTiles;
  VkSampler nearest = VK_NULL_HANDLE;
};

// What the temporal pass keeps across frames, at the output size: colour before blended meshes
// (RGBA16F) and geometry (RG32UI, shaders/lib/packing.glsl), twice: one is read
// while the other is written (once converged, one written in place).
struct History {
  Image color[2], geometry[2];
  Image surfaceDepth;  // R32F, reversed Z: what the geometry last written holds, for the clouds (one image)
  VkSampler linear = VK_NULL_HANDLE;  // reprojected colour is filtered
};
History createHistory(Context& ctx, VkExtent2D extent);
// The temporal pass's tiles for a sampled grid: how many (TEMPORAL_TILE x TEMPORAL_TILE blocks
// each, the grid's blocks and a row and a column more), and their buffer (an indirect dispatch
// command per list, then room to list every tile in each: shaders/temporal_tiles.comp.glsl).
uint32_t temporalTileCount(VkExtent2D grid);
Buffer createTemporalTiles(Context& ctx, VkExtent2D grid);
void destroyHistory(Context& ctx, History& h);
uint32_t lightingTileCount(VkExtent2D extent);  // LIGHTING_TILE x LIGHTING_TILE pixels each

constexpr VkFormat kRasterDepthFormat = VK_FORMAT_R32_SFLOAT;
constexpr VkFormat kConeStartFormat = VK_FORMAT_R32_SFLOAT;
constexpr VkFormat kGBufferFormats[] = {VK_FORMAT_R16G16B16A16_SFLOAT, VK_FORMAT_R16G16B16A16_SFLOAT,
                                        VK_FORMAT_R16G16B16A16_SFLOAT, VK_FORMAT_R32G32B32A32_SFLOAT};

// `packedResolved`: the sampled grid's, whose resolved pixels go packed to the temporal pass.
Targets createTargets(Context& ctx, VkExtent2D extent, bool packedResolved = false);
void destroyTargets(Context& ctx, Targets& t);

}  // namespace hybrid
