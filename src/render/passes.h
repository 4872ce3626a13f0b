#pragma once
// One function per pass, recorded by Frame in DESIGN.md's order. Each leaves its outputs ready for
// the next pass (the barriers sit at pass boundaries).
#include "gpu/pipelines.h"
#include "gpu/timestamps.h"
#include "render/cloud_volumes.h"
#include "render/gpu_scene.h"
#include "render/mesh_fields.h"
#include "render/mesh_points.h"
#include "render/splat_points.h"
#include "render/targets.h"

namespace hybrid {

// Static pipelines (resolve, tonemap) with their descriptor sets; scene pipelines' sets beside them.
struct PassResources {
  SceneLayouts sceneLayouts;
  PipelineLayout resolveLayout, tonemapLayout, temporalLayout;
  // The resolve per RESOLVE_* mode (every pixel, the lighting's blurred tiles, its plain ones), at
  // the output's pixels and on the sampled grid (packing for the temporal pass).
  VkPipeline resolve[RESOLVE_MODES] = {}, resolveSampled[RESOLVE_MODES] = {};
  VkPipeline tonemap = VK_NULL_HANDLE;
  // Per history mode (shaders/shared/bindings.h), surface-depth output, stride (2 or 4), motion mode,
  // tiles and whether the sky is a cubemap (SKY_CUBE), made on first use.
  VkPipeline temporal[HISTORY_MODES][2][2][MOTION_MODES][TILE_MODES][2] = {};
  // The temporal pass's tiles sorted into sky and surface (that moved or not, with a mesh or not),
  // [while a mesh instance moved].
  VkPipeline temporalTiles[2] = {};
  VkPipeline skyFill[2] = {};  // the lighting pass's sky pixels (the scene lighting layout; depth-tested), [a cubemap sky]
  // The lighting pass's tiles sorted into those with mesh fields and without, then listed as runs
  // (its layout too).
  VkPipeline lightingTiles[2] = {VK_NULL_HANDLE, VK_NULL_HANDLE};
  PipelineLayout historyDepthLayout;           // the output's depth from the temporal pass's geometry
  VkPipeline historyDepth = VK_NULL_HANDLE;
  VkDescriptorSet historyDepthSets[2] = {VK_NULL_HANDLE, VK_NULL_HANDLE};  // from geometry i
  PipelineLayout cloudsLayout;  // the clouds over the output's lit image, to its depth
  // At full resolution, in place; below clouds.scale 1, the grid, the composite and its fallback.
  // Per variant: + 1 with the light maps, + 2 with NanoVDB's grids (clouds.layout).
  VkPipeline clouds[4] = {}, cloudsGrid[4] = {}, cloudsComposite[4] = {}, cloudsFallback[4] = {};
  VkPipeline cloudsSky[4] = {};  // the clouds' sky map (clouds.sky_map), with the same layout and set
  VkDescriptorSet cloudsSets[2] = {VK_NULL_HANDLE, VK_NULL_HANDLE};  // set i writes clouds' grid i, reads the other
  // Splat mode (null without 64-bit buffer atomics): the splat into the visibility buffer, and the
  // sampler's dispatches between its levels, the points an edit's resampling keeps.
  PipelineLayout splatLayout, splatArgsLayout, splatKeepLayout;
  // (splatBehindMeshes: the splat tested against the raster depth, for a scene with meshes.)
  VkPipeline splat = VK_NULL_HANDLE, splatBehindMeshes = VK_NULL_HANDLE, splatArgs = VK_NULL_HANDLE, splatKeep = VK_NULL_HANDLE;
  VkPipeline splatListHoles = VK_NULL_HANDLE, splatMoveIntoHoles = VK_NULL_HANDLE;  // (splat_compact.comp.glsl)
  VkDescriptorSet splatSampleSet = VK_NULL_HANDLE, splatSet = VK_NULL_HANDLE, splatArgsSet = VK_NULL_HANDLE;
  VkDescriptorSet splatKeepSet = VK_NULL_HANDLE;
  // glTF point clouds (null without 64-bit buffer atomics): their splat and their resolve into the
  // mesh G-buffer (render/mesh_points.h).
  PipelineLayout meshPointsSplatLayout, meshPointsLayout;
  VkPipeline meshPointsSplat = VK_NULL_HANDLE, meshPoints = VK_NULL_HANDLE;
  VkDescriptorSet meshPointsSplatSet = VK_NULL_HANDLE, meshPointsSet = VK_NULL_HANDLE;
  PipelineLayout meshLightLayout;  // the mesh instances' light maps (shaders/mesh_light_map.comp.glsl)
  VkPipeline meshLightMap = VK_NULL_HANDLE;
  VkDescriptorSet meshLightSet = VK_NULL_HANDLE;
  PipelineLayout cloudLightLayout;  // the clouds' light maps (shaders/cloud_light_map.comp.glsl)
  VkPipeline cloudLightMap = VK_NULL_HANDLE;
  VkDescriptorSet cloudLightSet = VK_NULL_HANDLE;
  VkDescriptorPool pool = VK_NULL_HANDLE;
  VkDescriptorSet sdfSet = VK_NULL_HANDLE, lightingSet = VK_NULL_HANDLE, resolveSet = VK_NULL_HANDLE,
                  tonemapSet = VK_NULL_HANDLE;
  // Below render scale 1: lighting and resolve on the sampled grid's targets, and the temporal
  // pass, one set for each history image it writes.
  VkDescriptorSet sampledLightingSet = VK_NULL_HANDLE, sampledResolveSet = VK_NULL_HANDLE,
                  temporalSets[2] = {VK_NULL_HANDLE, VK_NULL_HANDLE},
                  historyTonemapSets[2] = {VK_NULL_HANDLE, VK_NULL_HANDLE};  // the tonemap straight from history i
};

// Reference: the SDF layer over the mesh G-buffer, by the depth test. Sampled (render scale below
// 1): one output pixel per block into the sampled grid's targets, the mesh's values where it wins.
void recordSdfPass(VkCommandBuffer cmd, const Targets& t, const ScenePipelines& scene, const PassResources& r);
void recordSampledSdfPass(VkCommandBuffer cmd, const Targets& output, const Targets& sampled,
                          const ScenePipelines& scene, const PassResources& r);
// The cone prepass, when the scene's pipelines have one: a safe start for the SDF pass's rays.
void recordConePass(VkCommandBuffer cmd, const Targets& t, const ScenePipelines& scene, const PassResources& r);
void gbufferToSampled(VkCommandBuffer cmd, const Targets& t);  // G-buffer and depth, from attachments to sampled
// With mesh fields, before the lighting: its tiles sorted into those some ray of which can reach a
// mesh's field and the rest, listed as rectangles for its two shaders (shaders/lighting_tiles.comp.glsl);
// and, for the resolve, into those with a pixel that marches a reflection ray and the rest.
void recordLightingTilesPass(VkCommandBuffer cmd, const Targets& t, const PassResources& r, VkDescriptorSet set);
// `glass`: the glass pass's rectangle, after the lighting (null: none). `variantTimes`: each
// variant's draw of the tiled lighting timed apart (bench --lighting-variants; null: not).
void recordLightingPass(VkCommandBuffer cmd, const Targets& t, const ScenePipelines& scene, const PassResources& r,
                        bool cubeSky, VkDescriptorSet set, const VkRect2D* glass = nullptr, Timestamps* variantTimes = nullptr);
// `pipelines`: resolve's or resolveSampled's. `tiled`: over the lighting's tiles as its tiles' pass
// sorted them for the resolve (t.resolveTiles), each list dispatched indirectly with its mode's
// pipeline; else every pixel with RESOLVE_ALL's.
void recordResolvePass(VkCommandBuffer cmd, const Targets& t, const VkPipeline pipelines[RESOLVE_MODES], const PassResources& r,
                       VkDescriptorSet set, bool tiled);
// Every output pixel from this frame's samples and the history (writes history `write`; with
// `forBlend`, then copies its colour to the output's resolved image for the blended meshes): one
// invocation per sample once converged (`tiles` null: `pipelines[0]` over `invocations`), else per
// block of stride x stride output pixels, the tiles of blocks sorted into those that see only the
// sky and those that see a surface, by whether something there moved and whether a mesh is there
// (`tiles`: the buffer, its `tileCount`, whether a mesh instance moved), each list dispatched
// indirectly with its pipeline (`pipelines[TILES_* mode - 1]`).
struct TemporalTiles {
  VkBuffer buffer;
  uint32_t tileCount;
  bool meshMoved;
};
void recordTemporalPass(VkCommandBuffer cmd, const Targets& output, const History& history, int write,
                        const VkPipeline pipelines[TEMPORAL_TILE_LISTS], const PassResources& r, bool forBlend, VkExtent2D invocations,
                        const TemporalTiles* tiles);
// Below render scale 1, when blended meshes follow: the output's depth from the temporal pass's
// geometry `written` (the depth buffer held the meshes only).
void recordHistoryDepthPass(VkCommandBuffer cmd, const Targets& t, int written, const PassResources& r);
// The clouds over the output's lit image (resolved), up to its depth; writes the transmittance.
// `stride` > 1: marched once per stride x stride block into the clouds' grid, then upsampled by depth.
struct CloudsDispatch {
  std::vector<glm::ivec4> pixels;  // the output pixels the volumes' boxes cover: disjoint rectangles (first, size)
  int stride = 1;                  // output pixels per cloud ray along each axis
  std::vector<glm::ivec4> grid;    // stride > 1: the grid pixels that cover each rectangle's
  glm::ivec4 gridBounds{0};        //   and all of them (first, size)
  int variant = 0;                 // the pipelines' (PassResources)
  uint64_t frame = 0;            // (the steps' jitter)
  bool reuse = false;            // the last frame's grid is this one's history (the camera only turned)
  glm::ivec4 previousGrid{0};    // the last frame's grid bounds: where its grid is this one's history
  int gridIndex = 0;             // the clouds' grid this frame writes (the other: the history)
};
void recordCloudsPass(VkCommandBuffer cmd, const Targets& t, const PassResources& r, const CloudsDispatch& dispatch);
// The clouds seen from the camera into their sky map, before the lighting pass reads it.
void recordCloudSkyPass(VkCommandBuffer cmd, const PassResources& r, int variant);
// The clouds' light maps that need building, before the lighting pass reads them.
void recordCloudLightMapPass(VkCommandBuffer cmd, const PassResources& r, const std::vector<CloudVolumes::LightMapBuild>& builds);
// The mesh instances' light maps that need building, before the lighting pass reads them.
void recordMeshLightMapPass(VkCommandBuffer cmd, const PassResources& r, const std::vector<MeshFields::LightMapBuild>& builds);
void recordTonemapPass(VkCommandBuffer cmd, const Targets& t, const PassResources& r, VkDescriptorSet set);
// Splat mode: the points sampled from the scene's surfaces into the points' next half, level by
// level from the `root` cell (centre, half size; render-origin relative): afresh, or keeping the
// last sampling's points where nothing changed for them (lib/splat_keep.glsl): after edits
// (the boxes of the nodes they touched) and a camera move (the camera they were sampled from); then,
// every frame, splatted into the visibility buffer that the SDF pass (SPLAT_MODE) resolves.
struct SplatDirtyBox {
  glm::vec3 min, max;
};
// The boxes the edits since the last sampling touched, at most SPLAT_DIRTY_BOXES: a box more is
// merged into the one whose union with it is smallest.
using SplatDirtyBoxes = std::vector<SplatDirtyBox>;
void addSplatDirtyBox(SplatDirtyBoxes& boxes, const SplatDirtyBox& box);
struct SplatKeep {
  SplatDirtyBoxes dirty;  // empty: no edit
  std::optional<gpu::FrameUniforms> lastCamera;  // none: the same camera
};
void recordSplatSamplePass(VkCommandBuffer cmd, const ScenePipelines& scene, const PassResources& r, const SplatPoints& points,
                           glm::vec4 root, float lod, const std::optional<SplatKeep>& keep);
void recordSplatPass(VkCommandBuffer cmd, const PassResources& r, const SplatPoints& points, bool meshes);
// Before such a sampling, the points past the new end moved into the empty slots below it (from the
// last sampling's counters, which the host reads: its submission finished).
void recordSplatCompactPass(VkCommandBuffer cmd, const PassResources& r, const SplatPoints& points);
// A visibility buffer (splat mode's, glTF points') emptied for a splat, after the last frame's
// resolve read it and before the splat's compute reads the raster depth.
void clearSplatVisibility(VkCommandBuffer cmd, const Buffer& visibility);
// glTF point clouds, after the mesh G-buffer pass: splatted, then resolved into the mesh G-buffer
// and raster depth (discs `pointSize` pixels across), which the SDF pass composites with.
void recordMeshPointsPass(VkCommandBuffer cmd, const Targets& t, const PassResources& r, const MeshPoints& points,
                          float pointSize);

// One global memory barrier: what `srcStage` did with `srcAccess` before what `dstStage` does after.
void memoryBarrier(VkCommandBuffer cmd, VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess,
                   VkPipelineStageFlags2 dstStage, VkAccessFlags2 dstAccess);
// Storage-image writes by `writer` made visible to the compute and transfer work after them.
void storageWriteBarrier(VkCommandBuffer cmd, VkPipelineStageFlags2 writer);
inline void computeBarrier(VkCommandBuffer cmd) { storageWriteBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT); }
inline void dispatchFullscreen(VkCommandBuffer cmd, VkExtent2D e) {
  vkCmdDispatch(cmd, (e.width + COMPUTE_GROUP_X - 1) / COMPUTE_GROUP_X, (e.height + COMPUTE_GROUP_Y - 1) / COMPUTE_GROUP_Y, 1);
}

}  // namespace hybrid
