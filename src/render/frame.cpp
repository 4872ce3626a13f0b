#include "render/frame.h"

#include <climits>
#include <cmath>
#include <cstring>
#include <functional>
#include <set>

#include <glm/gtc/matrix_transform.hpp>

#include "assets/vdb_import.h"
#include "compile/sdf_cull.h"
#include "compile/sdf_program.h"
#include "core/log.h"
#include "render/static_shaders.h"
#include "scene/camera.h"
#include "scene/scene_json.h"

namespace hybrid {

Expected<std::unique_ptr<Frame>> Frame::create(Context& ctx, VkExtent2D extent) {
  std::unique_ptr<Frame> f(new Frame(ctx));
  f->targets_ = createTargets(ctx, extent);
  PassResources& p = f->passes_;
  p.sceneLayouts = createSceneLayouts(ctx);
  const VkDescriptorType ubo = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, tex = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
                         img = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
  p.resolveLayout = createPipelineLayout(ctx,
                                         {{BINDING_FRAME, ubo}, {BINDING_DEPTH, tex}, {BINDING_GALBEDO, tex},
                                          {BINDING_GNORMAL, tex}, {BINDING_GAUX, tex}, {BINDING_GEMISSIVE, tex}, {BINDING_HDR, img},
                                          {BINDING_REFLECTION, img}, {BINDING_OUTPUT, img},
                                          {BINDING_RESOLVE_TILES, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}},
                                         VK_SHADER_STAGE_COMPUTE_BIT);
  p.tonemapLayout = createPipelineLayout(ctx, {{BINDING_FRAME, ubo}, {BINDING_HDR, img}, {BINDING_OUTPUT, img}},
                                         VK_SHADER_STAGE_COMPUTE_BIT);
  p.temporalLayout = createPipelineLayout(
      ctx,
      {{BINDING_FRAME, ubo}, {BINDING_SAMPLED_COLOR, img}, {BINDING_RASTER_DEPTH, tex}, {BINDING_GALBEDO, tex},
       {BINDING_GEMISSIVE, tex}, {BINDING_GAUX, tex}, {BINDING_HISTORY_COLOR, tex},
       {BINDING_HISTORY_GEOMETRY, tex}, {BINDING_OUTPUT, img}, {BINDING_GEOMETRY_OUT, img}, {BINDING_SURFACE_DEPTH_OUT, img},
       {BINDING_OBJECT_MOTION, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER}, {BINDING_SKY, tex},
       {BINDING_TEMPORAL_TILES, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}},
      VK_SHADER_STAGE_COMPUTE_BIT);
  StaticSpirv resolve = staticSpirv(StaticShader::resolve_comp), tonemap = staticSpirv(StaticShader::tonemap_comp),
              resolveSampled = staticSpirv(StaticShader::resolve_sampled_comp);
  for (int mode = 0; mode < RESOLVE_MODES; ++mode) {
    p.resolve[mode] = createComputePipeline(ctx, p.resolveLayout.layout, resolve.code, resolve.bytes, {mode});
    p.resolveSampled[mode] = createComputePipeline(ctx, p.resolveLayout.layout, resolveSampled.code, resolveSampled.bytes, {mode});
  }
  StaticSpirv temporalTiles = staticSpirv(StaticShader::temporal_tiles_comp);
  for (int meshMoved = 0; meshMoved < 2; ++meshMoved)
    p.temporalTiles[meshMoved] = createComputePipeline(ctx, p.temporalLayout.layout, temporalTiles.code, temporalTiles.bytes, {meshMoved});
  p.historyDepthLayout = createPipelineLayout(ctx, {{BINDING_FRAME, ubo}, {BINDING_HISTORY_GEOMETRY, tex}},
                                              VK_SHADER_STAGE_FRAGMENT_BIT);
  {
    StaticSpirv vs = staticSpirv(StaticShader::fullscreen_vert), fs = staticSpirv(StaticShader::history_depth_frag);
    GraphicsPipelineDesc d{p.historyDepthLayout.layout, vs.code, vs.bytes, fs.code, fs.bytes};
    d.depthFormat = VK_FORMAT_D32_SFLOAT;
    d.depthCompare = VK_COMPARE_OP_ALWAYS;
    p.historyDepth = createGraphicsPipeline(ctx, d);
  }
  {
    StaticSpirv vs = staticSpirv(StaticShader::fullscreen_vert), fs = staticSpirv(StaticShader::sky_fill_frag);
    GraphicsPipelineDesc d{p.sceneLayouts.lighting.layout, vs.code, vs.bytes, fs.code, fs.bytes};
    d.depthFormat = VK_FORMAT_D32_SFLOAT;
    d.depthWrite = false;
    d.depthCompare = VK_COMPARE_OP_EQUAL;  // the fullscreen triangle's depth 0 where the sky is (reversed Z)
    for (int cube = 0; cube < 2; ++cube) {
      d.fragmentSpecialization = {cube};  // SKY_CUBE
      p.skyFill[cube] = createGraphicsPipeline(ctx, d);
    }
    StaticSpirv tiles = staticSpirv(StaticShader::lighting_tiles_comp);
    for (int runs = 0; runs < 2; ++runs)
      p.lightingTiles[runs] = createComputePipeline(ctx, p.sceneLayouts.lighting.layout, tiles.code, tiles.bytes, {runs});
  }
  p.tonemap = createComputePipeline(ctx, p.tonemapLayout.layout, tonemap.code, tonemap.bytes);
  const VkDescriptorType texel = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, ssbo = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  p.cloudsLayout = createPipelineLayout(ctx,
                                        {{BINDING_FRAME, ubo}, {BINDING_DEPTH, tex}, {BINDING_HDR, img},
                                         {BINDING_TRANSMITTANCE, img}, {BINDING_CLOUD_RECORDS, texel},
                                         {BINDING_CLOUD_CELLS, texel}, {BINDING_CLOUD_BRICKS, texel},
                                         {BINDING_CLOUD_LIGHT_MAP, texel}, {BINDING_CLOUD_GRID, img},
                                         {BINDING_CLOUD_GRID_DEPTH, img}, {BINDING_CLOUD_READS, img},
                                         {BINDING_CLOUD_SKY, img}, {BINDING_CLOUD_GRID_SAMPLED, tex},
                                         {BINDING_CLOUD_GRID_DEPTH_SAMPLED, tex}, {BINDING_CLOUD_GRID_HISTORY, tex},
                                         {BINDING_CLOUD_GRID_DEPTH_HISTORY, tex}, {BINDING_CLOUD_FALLBACK, ssbo},
                                         {BINDING_CLOUD_NANOVDB, texel}},
                                        VK_SHADER_STAGE_COMPUTE_BIT, 48);
  p.cloudLightLayout = createPipelineLayout(ctx,
                                            {{BINDING_FRAME, ubo}, {BINDING_CLOUD_RECORDS, texel},
                                             {BINDING_CLOUD_CELLS, texel}, {BINDING_CLOUD_BRICKS, texel},
                                             {BINDING_CLOUD_LIGHT_MAP, texel}, {BINDING_CLOUD_LIGHT_SCRATCH, ssbo},
                                             {BINDING_CLOUD_LIGHT_OUT, ssbo}},
                                            VK_SHADER_STAGE_COMPUTE_BIT, 32);
  p.meshLightLayout = createPipelineLayout(ctx,
                                           {{BINDING_FRAME, ubo}, {BINDING_MESH_INSTANCES, texel},
                                            {BINDING_MESH_CELLS, texel}, {BINDING_MESH_BRICKS, texel},
                                            {BINDING_MESH_LIGHT_SCRATCH, ssbo}, {BINDING_MESH_LIGHT_OUT, ssbo}},
                                           VK_SHADER_STAGE_COMPUTE_BIT, 32);
  p.splatLayout = createPipelineLayout(ctx,
                                       {{BINDING_FRAME, ubo}, {BINDING_RASTER_DEPTH, tex}, {BINDING_SPLAT_COUNTERS, ssbo},
                                        {BINDING_SPLAT_POINTS, texel}, {BINDING_SPLAT_VISIBILITY, ssbo}},
                                       VK_SHADER_STAGE_COMPUTE_BIT, 4);
  p.splatArgsLayout = createPipelineLayout(ctx, {{BINDING_SPLAT_COUNTERS, ssbo}}, VK_SHADER_STAGE_COMPUTE_BIT, 8);
  p.splatKeepLayout = createPipelineLayout(
      ctx,
      {{BINDING_FRAME, ubo}, {BINDING_SPLAT_COUNTERS, ssbo}, {BINDING_SPLAT_KEEP, ubo}, {BINDING_SPLAT_POINTS, ssbo},
       {BINDING_SPLAT_POINT_CELLS, ssbo}, {BINDING_SPLAT_FREE_SLOTS, ssbo}, {BINDING_SPLAT_CELLS, ssbo}},
      VK_SHADER_STAGE_COMPUTE_BIT, 0);  // (and the compaction's: the cells' room holds its list)
  p.meshPointsSplatLayout = createPipelineLayout(
      ctx, {{BINDING_FRAME, ubo}, {BINDING_RASTER_DEPTH, tex}, {BINDING_MESH_POINTS, texel}, {BINDING_MESH_POINT_VISIBILITY, ssbo}},
      VK_SHADER_STAGE_COMPUTE_BIT, 4);
  p.meshPointsLayout = createPipelineLayout(
      ctx, {{BINDING_FRAME, ubo}, {BINDING_MESH_POINTS, texel}, {BINDING_MESH_POINT_VISIBILITY, texel}},
      VK_SHADER_STAGE_FRAGMENT_BIT, 8);
  if (ctx.int64Atomics) {  // (glTF points' splat is a 64-bit atomicMin too)
    StaticSpirv splat = staticSpirv(StaticShader::mesh_points_splat_comp);
    p.meshPointsSplat = createComputePipeline(ctx, p.meshPointsSplatLayout.layout, splat.code, splat.bytes);
    StaticSpirv vs = staticSpirv(StaticShader::fullscreen_vert), fs = staticSpirv(StaticShader::mesh_points_frag);
    GraphicsPipelineDesc d{p.meshPointsLayout.layout, vs.code, vs.bytes, fs.code, fs.bytes};
    d.colorFormats.assign(std::begin(kGBufferFormats), std::end(kGBufferFormats));
    d.colorFormats.push_back(kRasterDepthFormat);
    d.depthFormat = VK_FORMAT_D32_SFLOAT;
    p.meshPoints = createGraphicsPipeline(ctx, d);
  }
  if (ctx.int64Atomics) {  // (the splat's atomicMin is 64-bit)
    StaticSpirv splat = staticSpirv(StaticShader::splat_comp), args = staticSpirv(StaticShader::splat_args_comp);
    StaticSpirv keep = staticSpirv(StaticShader::splat_keep_comp), compact = staticSpirv(StaticShader::splat_compact_comp);
    p.splat = createComputePipeline(ctx, p.splatLayout.layout, splat.code, splat.bytes, {0});
    p.splatBehindMeshes = createComputePipeline(ctx, p.splatLayout.layout, splat.code, splat.bytes, {1});
    p.splatArgs = createComputePipeline(ctx, p.splatArgsLayout.layout, args.code, args.bytes);
    p.splatKeep = createComputePipeline(ctx, p.splatKeepLayout.layout, keep.code, keep.bytes);
    p.splatListHoles = createComputePipeline(ctx, p.splatKeepLayout.layout, compact.code, compact.bytes, {1});
    p.splatMoveIntoHoles = createComputePipeline(ctx, p.splatKeepLayout.layout, compact.code, compact.bytes, {0});
  }
  std::vector<Binding> all = p.sceneLayouts.lighting.bindings;
  for (auto* l : {&p.sceneLayouts.sdf, &p.resolveLayout, &p.tonemapLayout, &p.temporalLayout, &p.historyDepthLayout,
                  &p.cloudsLayout, &p.cloudLightLayout, &p.meshLightLayout, &p.sceneLayouts.splatSample, &p.splatLayout, &p.splatArgsLayout,
                  &p.splatKeepLayout, &p.meshPointsSplatLayout, &p.meshPointsLayout})
    all.insert(all.end(), l->bindings.begin(), l->bindings.end());
  p.pool = createDescriptorPool(ctx, all, 22);  // (the sets allocated below)
  p.sdfSet = allocateSet(ctx, p.pool, p.sceneLayouts.sdf.setLayout);
  p.lightingSet = allocateSet(ctx, p.pool, p.sceneLayouts.lighting.setLayout);
  p.resolveSet = allocateSet(ctx, p.pool, p.resolveLayout.setLayout);
  p.tonemapSet = allocateSet(ctx, p.pool, p.tonemapLayout.setLayout);
  p.sampledLightingSet = allocateSet(ctx, p.pool, p.sceneLayouts.lighting.setLayout);
  p.sampledResolveSet = allocateSet(ctx, p.pool, p.resolveLayout.setLayout);
  for (VkDescriptorSet& set : p.temporalSets) set = allocateSet(ctx, p.pool, p.temporalLayout.setLayout);
  for (VkDescriptorSet& set : p.historyTonemapSets) set = allocateSet(ctx, p.pool, p.tonemapLayout.setLayout);
  for (VkDescriptorSet& set : p.historyDepthSets) set = allocateSet(ctx, p.pool, p.historyDepthLayout.setLayout);
  for (VkDescriptorSet& set : p.cloudsSets) set = allocateSet(ctx, p.pool, p.cloudsLayout.setLayout);
  p.cloudLightSet = allocateSet(ctx, p.pool, p.cloudLightLayout.setLayout);
  p.meshLightSet = allocateSet(ctx, p.pool, p.meshLightLayout.setLayout);
  p.splatSampleSet = allocateSet(ctx, p.pool, p.sceneLayouts.splatSample.setLayout);
  p.splatSet = allocateSet(ctx, p.pool, p.splatLayout.setLayout);
  p.splatArgsSet = allocateSet(ctx, p.pool, p.splatArgsLayout.setLayout);
  p.splatKeepSet = allocateSet(ctx, p.pool, p.splatKeepLayout.setLayout);
  p.meshPointsSplatSet = allocateSet(ctx, p.pool, p.meshPointsSplatLayout.setLayout);
  p.meshPointsSet = allocateSet(ctx, p.pool, p.meshPointsLayout.setLayout);
  f->splat_ = std::make_unique<SplatPoints>(ctx, 0, extent);
  f->meshPoints_ = std::make_unique<MeshPoints>(ctx);
  f->meshPoints_->write(Scene{}, nullptr, glm::dvec3(0.0), extent);  // (placeholders to bind)
  f->noClouds_ = CloudVolumes::empty(ctx);
  f->cloudSky_ = createImage(ctx, {CLOUD_SKY_WIDTH, CLOUD_SKY_HEIGHT}, VK_FORMAT_R16G16B16A16_SFLOAT,
                             VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT);
  ctx.submitNow([&](VkCommandBuffer cmd) {
    imageBarrier(cmd, f->cloudSky_, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_NONE, 0,
                 VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
  });
  f->sampled_ = createTargets(ctx, {1, 1}, true);  // (sized when a scene asks for a render scale below 1)
  f->history_ = createHistory(ctx, {1, 1});
  f->frameUniforms_ = createBuffer(ctx, sizeof(gpu::FrameUniforms), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, true);
  f->temporalTiles_ = createTemporalTiles(ctx, {1, 1});
  f->meshPipelines_ = createMeshPipelines(ctx);
  f->noMeshFields_ = createEmptyMeshFields(ctx);
  f->timestamps_.create(ctx, 16 + LIGHTING_VARIANTS);
  return f;
}

Frame::~Frame() {
  waitPending();
  vkDeviceWaitIdle(ctx_.device);
  for (auto* p : {&live_, &baked_})
    if (*p) destroyScenePipelines(ctx_, **p);
  timestamps_.destroy(ctx_);
  destroyBuffer(ctx_, frameUniforms_);
  destroyBuffer(ctx_, sceneParams_);
  destroyBuffer(ctx_, cullParams_);
  destroyBuffer(ctx_, objectMotion_);
  destroyBuffer(ctx_, temporalTiles_);
  for (VkPipeline pipeline : passes_.temporalTiles) vkDestroyPipeline(ctx_.device, pipeline, nullptr);
  destroyBuffer(ctx_, cullLists_);
  destroySkyTexture(ctx_, sky_);
  meshes_.reset();
  destroyEmptyMeshFields(ctx_, noMeshFields_);
  destroyMeshPipelines(ctx_, meshPipelines_);
  vkDestroyDescriptorPool(ctx_.device, passes_.pool, nullptr);
  for (int mode = 0; mode < RESOLVE_MODES; ++mode) {
    vkDestroyPipeline(ctx_.device, passes_.resolve[mode], nullptr);
    vkDestroyPipeline(ctx_.device, passes_.resolveSampled[mode], nullptr);
  }
  vkDestroyPipeline(ctx_.device, passes_.tonemap, nullptr);
  VkPipeline* temporal = &passes_.temporal[0][0][0][0][0][0];  // (every variant, made or not)
  for (size_t i = 0; i < sizeof passes_.temporal / sizeof(VkPipeline); ++i)
    if (temporal[i]) vkDestroyPipeline(ctx_.device, temporal[i], nullptr);
  vkDestroyPipeline(ctx_.device, passes_.historyDepth, nullptr);
  for (VkPipeline pipeline : passes_.skyFill) vkDestroyPipeline(ctx_.device, pipeline, nullptr);
  for (VkPipeline pipeline : passes_.lightingTiles) vkDestroyPipeline(ctx_.device, pipeline, nullptr);
  destroyPipelineLayout(ctx_, passes_.historyDepthLayout);
  for (int v = 0; v < 4; ++v)
    for (VkPipeline pipeline : {passes_.clouds[v], passes_.cloudsGrid[v], passes_.cloudsComposite[v], passes_.cloudsSky[v],
                                passes_.cloudsFallback[v]})
      if (pipeline) vkDestroyPipeline(ctx_.device, pipeline, nullptr);
  destroyPipelineLayout(ctx_, passes_.cloudsLayout);
  if (passes_.cloudLightMap) vkDestroyPipeline(ctx_.device, passes_.cloudLightMap, nullptr);
  destroyPipelineLayout(ctx_, passes_.cloudLightLayout);
  if (passes_.meshLightMap) vkDestroyPipeline(ctx_.device, passes_.meshLightMap, nullptr);
  destroyPipelineLayout(ctx_, passes_.meshLightLayout);
  for (VkPipeline pipeline : {passes_.splat, passes_.splatBehindMeshes, passes_.splatArgs, passes_.splatKeep, passes_.splatListHoles, passes_.splatMoveIntoHoles, passes_.meshPointsSplat, passes_.meshPoints})
    if (pipeline) vkDestroyPipeline(ctx_.device, pipeline, nullptr);
  destroyPipelineLayout(ctx_, passes_.splatLayout);
  destroyPipelineLayout(ctx_, passes_.splatArgsLayout);
  destroyPipelineLayout(ctx_, passes_.splatKeepLayout);
  destroyPipelineLayout(ctx_, passes_.meshPointsSplatLayout);
  destroyPipelineLayout(ctx_, passes_.meshPointsLayout);
  meshPoints_.reset();
  splat_.reset();
  clouds_.reset();
  noClouds_.reset();
  destroyImage(ctx_, cloudSky_);
  destroyPipelineLayout(ctx_, passes_.resolveLayout);
  destroyPipelineLayout(ctx_, passes_.tonemapLayout);
  destroyPipelineLayout(ctx_, passes_.temporalLayout);
  destroySceneLayouts(ctx_, passes_.sceneLayouts);
  destroyTargets(ctx_, targets_);
  destroyTargets(ctx_, sampled_);
  destroyHistory(ctx_, history_);
}

// Loads the cubemap when the scene names other faces than the loaded ones (I/O errors are the
// scene's errors), before any pipeline that samples it draws.
Status Frame::prepareSky(const Scene& scene) {
  if (sky_.image.image && sky_.key == skyKey(scene.sky)) return std::nullopt;
  auto sky = loadSkyTexture(ctx_, scene);
  if (!sky) return sky.error();
  vkDeviceWaitIdle(ctx_.device);
  destroySkyTexture(ctx_, sky_);
  sky_ = std::move(*sky);
  if (sceneParams_.buffer) writeDescriptors();
  return std::nullopt;
}

// Imports and uploads the scene's glTF files, and the mesh fields, when they change (transforms
// are per frame).
Status Frame::prepareMeshes(const Scene& scene, const SdfProgram& program) {
  std::string key = GpuMeshes::key(scene, program);
  if (key == meshKey_) return std::nullopt;
  vkDeviceWaitIdle(ctx_.device);
  meshes_.reset();
  meshKey_ = "\x01";
  if (!scene.meshes.empty() || !program.meshFields.empty()) {
    auto meshes = GpuMeshes::create(ctx_, scene, program, frameUniforms_.buffer, meshPipelines_.setLayout, models_);
    if (!meshes) return meshes.error();
    meshes_ = std::move(*meshes);
  }
  meshKey_ = key;
  // The mesh passes draw these meshes from now on, also while a structural change compiles (the
  // frame's scene is replaced only when it is done): they index the scene's instances.
  scene_.meshes = scene.meshes;
  // Only the files this scene uses stay imported (a textured model is tens of MiB).
  std::set<std::string> files;
  for (const MeshInstance& m : scene.meshes) files.insert(m.file);
  std::function<void(const SdfNode&)> shapes = [&](const SdfNode& n) {
    if (n.kind == NodeKind::mesh) files.insert(n.file);
    for (const SdfNode& c : n.children) shapes(c);
  };
  for (const SdfNode& n : scene.sdf) shapes(n);
  models_.keepOnly(files);
  if (sceneParams_.buffer) writeDescriptors();  // the lighting pass's mesh fields changed
  return std::nullopt;
}

// Reads the scene's volumes when their files or grids change (a missing or corrupt .vdb file, or a
// grid it lacks, is the scene's error), else places them again (values, the render origin).
Status Frame::prepareVolumes(const Scene& scene) {
  std::string key = scene.settings.cloudLayout + "\n";  // (NanoVDB's grids are built only when drawn)
  for (const VolumeInstance& v : scene.volumes) key += v.file + "\n" + v.grid + "\n";
  if (key == volumeKey_) {
    if (clouds_) clouds_->writeRecords(scene);
    if (clouds_ && !clouds_->lightMapsFit(scene)) {  // (another sun, lattice or configuration)
      waitPending();
      vkDeviceWaitIdle(ctx_.device);
      clouds_->allocateLightMaps(scene);
      if (sceneParams_.buffer) writeDescriptors();
    }
    return std::nullopt;
  }
  std::unique_ptr<CloudVolumes> clouds;
  if (!scene.volumes.empty()) {
    auto loaded = CloudVolumes::create(ctx_, scene);
    if (!loaded) return loaded.error();
    clouds = std::move(*loaded);
    clouds->allocateLightMaps(scene);
  }
  vkDeviceWaitIdle(ctx_.device);
  clouds_ = std::move(clouds);
  volumeKey_ = key;
  if (sceneParams_.buffer) writeDescriptors();
  return std::nullopt;
}

// The values of a scene whose program (and generated map) are built: parameters, the culling grid,
// mesh instances, the frame uniforms. (One build of the program per change: the caller's.)
Status Frame::uploadValues(const Scene& scene, const SdfProgram& builtProgram, const GeneratedMap& map) {
  const SdfProgram* program = &builtProgram;
  if (Status e = prepareSky(scene)) return e;
  if (Status e = prepareMeshes(scene, *program)) return e;
  if (Status e = prepareVolumes(scene)) return e;
  size_t bytes = std::max<size_t>(1, program->params.size()) * sizeof(glm::vec4);
  // Baked shaders hold the values as constants: only the live variant reads the uniform buffer.
  if (bytes > ctx_.properties.limits.maxUniformBufferRange) {
    if (bakedFresh_) bytes = sizeof(glm::vec4);
    else
      return Error{scene.path, "/sdf", "the scene needs " + std::to_string(bytes) + " bytes of parameters to edit live; this device allows " +
                                           std::to_string(ctx_.properties.limits.maxUniformBufferRange)};
  }
  if (sceneParams_.size < bytes) {
    vkDeviceWaitIdle(ctx_.device);
    destroyBuffer(ctx_, sceneParams_);
    sceneParams_ = createBuffer(ctx_, bytes, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, true);
    if (cullParams_.buffer) writeDescriptors();
  }
  if (!program->params.empty())  // (the window's first scene, the sky alone, has none)
    std::memcpy(sceneParams_.mapped, program->params.data(), std::min(bytes, program->params.size() * sizeof(glm::vec4)));
  // Each object's world-from-local, in double (T R S of the scene's own values): the top-level
  // nodes, then the mesh instances; its move since the last frame is written with each frame.
  // (3 texels per object.)
  auto trs = [](glm::dvec3 position, glm::vec3 rotationDeg, float scale) {
    return glm::translate(glm::dmat4(1.0), position) * glm::dmat4(glm::dmat3(rotationFromDegrees(rotationDeg))) *
           glm::scale(glm::dmat4(1.0), glm::dvec3(double(scale)));
  };
  rootWorld_.clear();
  for (const SdfNode& n : scene.sdf) rootWorld_.push_back(trs(n.position, n.rotationDeg, n.scale));
  for (const MeshInstance& m : scene.meshes) rootWorld_.push_back(trs(m.position, m.rotationDeg, m.scale));
  std::vector<glm::vec4> rows(3 * std::max<size_t>(rootWorld_.size(), 1), glm::vec4(0.0f));
  bool grown = upload(objectMotion_, rows.data(), rows.size() * sizeof(glm::vec4), VK_FORMAT_R32G32B32A32_SFLOAT);
  sceneExtent_ = sceneExtent(*program);
  glassSpheres_.clear();  // where the glass pass draws (relative to the render origin, as the program)
  for (int k : map.transmissiveRoots) {
    const Bound& b = program->bounds[program->roots[k]];
    glassSpheres_.emplace_back(b.centre, b.radius);
  }
  // The culling grid follows the values (a moved root changes cells); its code, the structure.
  const std::string& culling = scene.settings.sdfCulling;
  glm::vec3 eye(scene.camera.position - renderOrigin(scene.camera));
  CullGrid grid = buildCullGrid(*program, map, culling == "all", &eye);
  std::vector<glm::vec4> params = cullParamTexels(grid, program->params);
  grown = upload(cullParams_, params.data(), params.size() * sizeof(glm::vec4), VK_FORMAT_R32G32B32A32_SFLOAT) || grown;
  grown = upload(cullLists_, grid.lists.data(), grid.lists.size() * sizeof(uint32_t), VK_FORMAT_R32_UINT) || grown;
  grown = placeMeshPoints(scene) || grown;
  if (grown) writeDescriptors();
  if (MeshFields* fields = meshes_ ? meshes_->fields() : nullptr) {
    fields->writeInstances(scene);
    if (!fields->lightMapsFit(scene)) {  // (other lights or configuration)
      waitPending();
      vkDeviceWaitIdle(ctx_.device);
      fields->allocateLightMaps(scene);
      writeDescriptors();
    }
  }
  scene_ = scene;
  prepareSampling();
  uniforms_ = frameUniforms(scene_, targets_.extent);
  valuesChanged_ = true;  // what the history holds may have moved
  noteSplatEdit(*program, map);  // and the surfaces the points were sampled on
  return std::nullopt;
}

// Splat mode's points after new values: sampled afresh (at the finest level of detail the budget
// allows) when more than top-level nodes' values changed, else again only near the nodes that did.
void Frame::noteSplatEdit(const SdfProgram& program, const GeneratedMap& map) {
  SplatSource source = splatSource(program, map, scene_.settings);
  SplatEdit edit = splatEdit(splatSource_, source);
  splatSource_ = std::move(source);
  if (edit.fresh || splatStale_) {
    splatStale_ = true;
    splatDirty_.clear();
    splatLodScale_ = 1;
    return;
  }
  for (const SplatDirtyBox& box : edit.boxes) addSplatDirtyBox(splatDirty_, box);
}

// glTF points placed again (values, the render origin, the output's size); on a device without
// 64-bit atomics, left out. True when the descriptors must be written again.
bool Frame::placeMeshPoints(const Scene& scene) {
  const GpuMeshes* withPoints = meshes_ && meshes_->points() > 0 ? meshes_.get() : nullptr;
  if (withPoints && !passes_.meshPoints) {
    if (!meshPointsWarned_)  // (once: values upload on every edit)
      HYBRID_WARN("%s: glTF points need 64-bit buffer atomics, which this Vulkan device lacks: not drawn", scene.path.c_str());
    meshPointsWarned_ = true;
    withPoints = nullptr;
  }
  return meshPoints_->write(scene, withPoints, renderOrigin(scene.camera), targets_.extent);
}

// The sampled grid's targets and the history follow the render scale and the output size.
void Frame::prepareSampling() {
  Sampling sampling = samplingOf(scene_.settings);
  VkExtent2D e = targets_.extent, grid = {1, 1}, history = {1, 1};
  if (!sampling.reference()) {
    uint32_t k = uint32_t(sampling.stride);
    grid = {(e.width + k - 1) / k, (e.height + k - 1) / k};
    history = e;
  }
  if (sampling.stride != sampling_.stride || sampling.temporal != sampling_.temporal) historyValid_ = false;
  sampling_ = sampling;
  // Splat mode's buffers follow its budget and the output's size (placeholders in march mode).
  int budget = scene_.settings.mode == "splat" ? scene_.settings.splatBudget : 0;
  if (!splat_ || splat_->budget() != budget || splat_->extent().width != e.width || splat_->extent().height != e.height) {
    vkDeviceWaitIdle(ctx_.device);
    splat_ = std::make_unique<SplatPoints>(ctx_, budget, e);
    splatStale_ = true;
    if (sceneParams_.buffer) writeDescriptors();
  }
  if (grid.width == sampled_.extent.width && grid.height == sampled_.extent.height &&
      history.width == history_.color[0].extent.width && history.height == history_.color[0].extent.height)
    return;
  vkDeviceWaitIdle(ctx_.device);
  destroyTargets(ctx_, sampled_);
  destroyHistory(ctx_, history_);
  sampled_ = createTargets(ctx_, grid, true);
  history_ = createHistory(ctx_, history);
  destroyBuffer(ctx_, temporalTiles_);
  temporalTiles_ = createTemporalTiles(ctx_, grid);
  historyValid_ = false;
  if (sceneParams_.buffer) writeDescriptors();
}

// Copies into a host-visible texel buffer, replacing it when too small; true when replaced (the
// descriptors must be written again).
bool Frame::upload(Buffer& buffer, const void* data, size_t bytes, VkFormat format) {
  bool grown = buffer.size < std::max<size_t>(bytes, 16);
  if (grown) {
    vkDeviceWaitIdle(ctx_.device);
    destroyBuffer(ctx_, buffer);
    buffer = createTexelBuffer(ctx_, std::max<size_t>(bytes, 16), format);
  }
  if (bytes) std::memcpy(buffer.mapped, data, bytes);
  return grown;
}

const ScenePipelines* Frame::active() const { return bakedFresh_ && baked_ ? baked_.get() : live_ ? live_.get() : baked_.get(); }

void Frame::replace(std::unique_ptr<ScenePipelines>& slot, std::unique_ptr<ScenePipelines> pipelines) {
  if (slot) {
    vkDeviceWaitIdle(ctx_.device);  // the old pipelines may still be in flight
    destroyScenePipelines(ctx_, *slot);
  }
  slot = std::move(pipelines);
}

void Frame::waitPending() {
  if (!pending_) return;
  auto stale = pending_->result.get();
  if (stale) destroyScenePipelines(ctx_, **stale);
  pending_.reset();
}

Status Frame::setScene(const Scene& given, bool bake) {
  waitPending();
  if (Status e = modeSupported(given)) return e;
  auto resolved = meshOperands_.resolve(given, &models_);  // mesh shapes get their fields
  if (!resolved) return resolved.error();
  const Scene& scene = *resolved;
  auto program = buildSdfProgram(scene, renderOrigin(scene.camera));
  if (!program) return program.error();
  if (Status e = prepareSky(scene)) return e;
  if (Status e = prepareMeshes(scene, *program)) return e;  // (the shaders are compiled for its instances)
  auto sources = generateSceneShaders(scene, *program, bake, meshInstanceCount());
  if (!sources) return sources.error();
  auto& slot = bake ? baked_ : live_;
  if (!slot || slot->structureKey != sources->key()) {
    auto built = buildScenePipelines(ctx_, scene, *sources, passes_.sceneLayouts);
    if (!built) return built.error();
    lastCompileMs_ = (*built)->compileMs;
    replace(slot, std::move(*built));
  }
  bakedFresh_ = bake;
  ++edit_;
  if (!bake) liveKey_ = sources->key();
  // (The live key, whichever variant was built: requestScene compares the next scene's with it.)
  auto live = bake ? generateSceneShaders(scene, *program, false, meshInstanceCount()) : sources;
  if (!live) return live.error();
  staticKey_ = staticValuesKey(live->key(), *program);
  shaderInputs_ = shaderInputsKey(scene, *program, sources->map);
  dynamicOnly_ = false;
  return uploadValues(scene, *program, sources->map);
}

void Frame::startBuild(const Scene& scene, SceneShaderSources sources, bool baked) {
  waitPending();  // one build at a time; the newest request wins
  Context* ctx = &ctx_;
  const SceneLayouts* layouts = &passes_.sceneLayouts;
  std::string key = sources.key();
  pending_ = Pending{std::async(std::launch::async,
                                [ctx, layouts, scene, src = std::move(sources)] {
                                  return buildScenePipelines(*ctx, scene, src, *layouts);
                                }),
                     scene, baked, edit_, key};
}

// What the shaders' text is made of, without making it: the scene but its SDF tree and its camera,
// the generated map, the mesh shapes' fields, the instances and the values but the dynamic nodes'
// (generateSceneShaders and staticValuesKey take nothing else). Equal keys, equal static keys.
std::string Frame::shaderInputsKey(const Scene& scene, const SdfProgram& program, const GeneratedMap& map) const {
  Scene rest = scene;
  rest.sdf.clear();
  rest.camera = Camera{};
  std::string key = sceneToJson(rest) + map.glsl;
  auto add = [&](const void* p, size_t n) { key.append(static_cast<const char*>(p), n); };
  int counts[2] = {map.paramCount, meshInstanceCount()};
  add(counts, sizeof counts);
  for (const auto& f : program.meshFields) add(&f, sizeof f);  // (the pointer: a field is made once per file)
  std::vector<glm::vec4> values = program.staticParams();
  add(values.data(), values.size() * sizeof(glm::vec4));
  return key;
}

// What the baked variant's text depends on: the structure and every value but the dynamic nodes'.
std::string Frame::staticValuesKey(const std::string& liveKey, const SdfProgram& program) {
  std::vector<glm::vec4> values = program.staticParams();
  return liveKey + std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(glm::vec4));
}

Status Frame::requestScene(const Scene& given) {
  if (Status e = modeSupported(given)) return e;
  auto resolved = meshOperands_.resolve(given, &models_);
  if (!resolved) return resolved.error();
  const Scene& scene = *resolved;
  auto program = buildSdfProgram(scene, renderOrigin(scene.camera));
  if (!program) return program.error();
  if (skyKey(scene.sky) != sky_.key) {  // a new cubemap: check it loads before anything compiles
    auto sky = loadSkyTexture(ctx_, scene);
    if (!sky) return sky.error();
    destroySkyTexture(ctx_, *sky);
  }
  if (Status e = prepareMeshes(scene, *program)) return e;
  // The game's frames move dynamic nodes only: when what the shaders' text is made of is as it was
  // and the pipelines drawing are for it, the values alone, without making the text to compare it
  // (0.4 ms a frame of the CPU that also runs the shaders).
  GeneratedMap map = generateMap(*program, minCulledRoots(scene.settings.sdfCulling));
  std::string inputs = shaderInputsKey(scene, *program, map);
  if (inputs == shaderInputs_ && (bakedFresh_ || (live_ && live_->structureKey == liveKey_))) {
    dynamicOnly_ = true;
    return uploadValues(scene, *program, map);
  }
  auto sources = generateSceneShaders(scene, *program, false, meshInstanceCount());
  if (!sources) return sources.error();
  // Only dynamic nodes moved (the game's frames): the baked pipelines read them from the buffer
  // too, so they stay fresh, and settling is not put off.
  std::string staticKey = staticValuesKey(sources->key(), *program);
  dynamicOnly_ = staticKey == staticKey_;
  if (dynamicOnly_ && (bakedFresh_ || (live_ && live_->structureKey == liveKey_))) {
    shaderInputs_ = std::move(inputs);  // (the same text: the next such frame takes the way above)
    return uploadValues(scene, *program, sources->map);
  }
  staticKey_ = std::move(staticKey);
  shaderInputs_ = std::move(inputs);
  ++edit_;
  bakedFresh_ = false;
  liveKey_ = sources->key();
  // Same structure as the live pipelines: just the values. A build still running finishes on its
  // own and is kept only if it still fits (poll).
  if (live_ && live_->structureKey == liveKey_) return uploadValues(scene, *program, sources->map);
  if (pending_ && !pending_->baked && pending_->key == liveKey_) {  // already compiling this one
    pending_->scene = scene;
    pending_->edit = edit_;
    return std::nullopt;
  }
  startBuild(scene, std::move(*sources), false);
  return std::nullopt;
}

void Frame::settle() {
  if (bakedFresh_ || pending_ || !live_) return;
  auto program = buildSdfProgram(scene_, renderOrigin(scene_.camera));
  if (!program) return;
  auto sources = generateSceneShaders(scene_, *program, true, meshInstanceCount());
  if (!sources) return;
  if (baked_ && baked_->structureKey == sources->key()) {
    bakedFresh_ = true;
    return;
  }
  startBuild(scene_, std::move(*sources), true);
}

std::optional<Error> Frame::poll() {
  if (!pending_ || pending_->result.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return std::nullopt;
  Pending p = std::move(*pending_);
  pending_.reset();
  auto built = p.result.get();
  if (!built) {
    // Forget the failed scene's keys: requested again, it is compiled again (and its error said
    // again), not taken for the drawing pipelines' scene with new values.
    staticKey_.clear(), liveKey_.clear(), shaderInputs_.clear();
    return built.error();
  }
  lastCompileMs_ = (*built)->compileMs;
  if (p.baked) {
    replace(baked_, std::move(*built));
    bakedFresh_ = p.edit == edit_;
    return std::nullopt;
  }
  if ((*built)->structureKey != liveKey_) {  // the scene moved on to another structure meanwhile
    destroyScenePipelines(ctx_, **built);
    return std::nullopt;
  }
  replace(live_, std::move(*built));
  // The values of the scene it was built for (or of the latest edit since, of the same structure).
  const Scene& scene = p.edit == edit_ ? p.scene : scene_;
  auto program = buildSdfProgram(scene, renderOrigin(scene.camera));
  if (!program) return program.error();
  return uploadValues(scene, *program, generateMap(*program, minCulledRoots(scene.settings.sdfCulling)));
}

void Frame::writeDescriptors() {
  const Targets& t = targets_;
  const MeshFields* fields = meshes_ ? meshes_->fields() : nullptr;
  VkImageLayout ro = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
  DescriptorWrites()
      .buffer(BINDING_FRAME, frameUniforms_.buffer, frameUniforms_.size)
      .buffer(BINDING_SCENE, sceneParams_.buffer, sceneParams_.size)
      .texelBuffer(BINDING_CULL_PARAMS, cullParams_.view)
      .texelBuffer(BINDING_CULL_LISTS, cullLists_.view)
      .sampled(BINDING_RASTER_DEPTH, t.rasterDepth.view, t.nearest, ro)
      .sampled(BINDING_GALBEDO, t.albedo.view, t.nearest, ro)  // the mesh G-buffer, read below render scale 1
      .sampled(BINDING_GNORMAL, t.normal.view, t.nearest, ro)
      .sampled(BINDING_GEMISSIVE, t.emissive.view, t.nearest, ro)
      .sampled(BINDING_GAUX, t.aux.view, t.nearest, ro)
      .sampled(BINDING_CONE_START, t.coneStart.view, t.nearest, ro)
      .texelBuffer(BINDING_MESH_INSTANCES, fields ? fields->instancesView() : noMeshFields_.instances.view)
      .texelBuffer(BINDING_MESH_CELLS, fields ? fields->cellsView() : noMeshFields_.cells.view)
      .texelBuffer(BINDING_MESH_BRICKS, fields ? fields->bricksView() : noMeshFields_.bricks.view)
      .texelBuffer(BINDING_SPLAT_POINTS, splat_->pointBuffer().view)
      .texelBuffer(BINDING_SPLAT_VISIBILITY, splat_->visibility().view)
      .apply(ctx_, passes_.sdfSet);
  DescriptorWrites()
      .buffer(BINDING_FRAME, frameUniforms_.buffer, frameUniforms_.size)
      .buffer(BINDING_SCENE, sceneParams_.buffer, sceneParams_.size)
      .texelBuffer(BINDING_CULL_PARAMS, cullParams_.view)
      .texelBuffer(BINDING_CULL_LISTS, cullLists_.view)
      .texelBuffer(BINDING_MESH_INSTANCES, fields ? fields->instancesView() : noMeshFields_.instances.view)
      .texelBuffer(BINDING_MESH_CELLS, fields ? fields->cellsView() : noMeshFields_.cells.view)
      .texelBuffer(BINDING_MESH_BRICKS, fields ? fields->bricksView() : noMeshFields_.bricks.view)
      .storageBuffer(BINDING_SPLAT_CELLS, splat_->cells().buffer)
      .storageBuffer(BINDING_SPLAT_COUNTERS, splat_->counterBuffer().buffer)
      .buffer(BINDING_SPLAT_KEEP, splat_->keepParams().buffer, sizeof(gpu::SplatKeepParams))
      .storageBuffer(BINDING_SPLAT_POINTS, splat_->pointBuffer().buffer)
      .storageBuffer(BINDING_SPLAT_POINT_CELLS, splat_->pointCells().buffer)
      .storageBuffer(BINDING_SPLAT_FREE_SLOTS, splat_->freeSlots().buffer)
      .apply(ctx_, passes_.splatSampleSet);
  DescriptorWrites()
      .buffer(BINDING_FRAME, frameUniforms_.buffer, frameUniforms_.size)
      .storageBuffer(BINDING_SPLAT_COUNTERS, splat_->counterBuffer().buffer)
      .buffer(BINDING_SPLAT_KEEP, splat_->keepParams().buffer, sizeof(gpu::SplatKeepParams))
      .storageBuffer(BINDING_SPLAT_POINTS, splat_->pointBuffer().buffer)
      .storageBuffer(BINDING_SPLAT_POINT_CELLS, splat_->pointCells().buffer)
      .storageBuffer(BINDING_SPLAT_FREE_SLOTS, splat_->freeSlots().buffer)
      .storageBuffer(BINDING_SPLAT_CELLS, splat_->cells().buffer)
      .apply(ctx_, passes_.splatKeepSet);
  DescriptorWrites()
      .buffer(BINDING_FRAME, frameUniforms_.buffer, frameUniforms_.size)
      .sampled(BINDING_RASTER_DEPTH, t.rasterDepth.view, t.nearest, ro)
      .texelBuffer(BINDING_MESH_POINTS, meshPoints_->records().view)
      .storageBuffer(BINDING_MESH_POINT_VISIBILITY, meshPoints_->visibility().buffer)
      .apply(ctx_, passes_.meshPointsSplatSet);
  DescriptorWrites()
      .buffer(BINDING_FRAME, frameUniforms_.buffer, frameUniforms_.size)
      .texelBuffer(BINDING_MESH_POINTS, meshPoints_->records().view)
      .texelBuffer(BINDING_MESH_POINT_VISIBILITY, meshPoints_->visibility().view)
      .apply(ctx_, passes_.meshPointsSet);
  DescriptorWrites()
      .buffer(BINDING_FRAME, frameUniforms_.buffer, frameUniforms_.size)
      .sampled(BINDING_RASTER_DEPTH, t.rasterDepth.view, t.nearest, ro)
      .storageBuffer(BINDING_SPLAT_COUNTERS, splat_->counterBuffer().buffer)
      .texelBuffer(BINDING_SPLAT_POINTS, splat_->pointBuffer().view)
      .storageBuffer(BINDING_SPLAT_VISIBILITY, splat_->visibility().buffer)
      .apply(ctx_, passes_.splatSet);
  DescriptorWrites().storageBuffer(BINDING_SPLAT_COUNTERS, splat_->counterBuffer().buffer).apply(ctx_, passes_.splatArgsSet);
  // The lighting and resolve passes, on the output's targets or the sampled grid's.
  const CloudVolumes* clouds = clouds_ ? clouds_.get() : noClouds_.get();
  for (const Targets* g : {&targets_, &sampled_}) {
    DescriptorWrites()
        .buffer(BINDING_FRAME, frameUniforms_.buffer, frameUniforms_.size)
        .buffer(BINDING_SCENE, sceneParams_.buffer, sceneParams_.size)
        .texelBuffer(BINDING_CULL_PARAMS, cullParams_.view)
        .texelBuffer(BINDING_CULL_LISTS, cullLists_.view)
        .sampled(BINDING_DEPTH, g->depth.view, t.nearest, VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_OPTIMAL)  // (and its depth test's)
        .sampled(BINDING_GALBEDO, g->albedo.view, t.nearest, ro)
        .sampled(BINDING_GNORMAL, g->normal.view, t.nearest, ro)
        .sampled(BINDING_GEMISSIVE, g->emissive.view, t.nearest, ro)
        .sampled(BINDING_GAUX, g->aux.view, t.nearest, ro)
        .storage(BINDING_HDR, g->hdr.view)
        .storage(BINDING_REFLECTION, g->reflection.view)
        .sampled(BINDING_SKY, sky_.image.view, sky_.sampler, ro)
        .texelBuffer(BINDING_MESH_INSTANCES, fields ? fields->instancesView() : noMeshFields_.instances.view)
        .texelBuffer(BINDING_MESH_CELLS, fields ? fields->cellsView() : noMeshFields_.cells.view)
        .texelBuffer(BINDING_MESH_BRICKS, fields ? fields->bricksView() : noMeshFields_.bricks.view)
        .texelBuffer(BINDING_CLOUD_RECORDS, clouds->recordsView())  // (shadows of the clouds on surfaces)
        .texelBuffer(BINDING_CLOUD_CELLS, clouds->cellsView())
        .texelBuffer(BINDING_CLOUD_BRICKS, clouds->bricksView())
        .texelBuffer(BINDING_CLOUD_LIGHT_MAP, clouds->lightMapView())
        .texelBuffer(BINDING_MESH_LIGHT_MAP, fields ? fields->lightMapView() : noMeshFields_.lightMap.view)
        .sampled(BINDING_CLOUD_SKY, cloudSky_.view, history_.linear, VK_IMAGE_LAYOUT_GENERAL)
        .storageBuffer(BINDING_LIGHTING_TILES, g->lightingTiles.buffer)
        .storageBuffer(BINDING_LIGHTING_TILE_BOUNDS, g->lightingTileBounds.buffer)
        .storageBuffer(BINDING_RESOLVE_TILES, g->resolveTiles.buffer)
        .apply(ctx_, g == &targets_ ? passes_.lightingSet : passes_.sampledLightingSet);
    DescriptorWrites()
        .buffer(BINDING_FRAME, frameUniforms_.buffer, frameUniforms_.size)
        .sampled(BINDING_DEPTH, g->depth.view, t.nearest, ro)
        .sampled(BINDING_GALBEDO, g->albedo.view, t.nearest, ro)
        .sampled(BINDING_GNORMAL, g->normal.view, t.nearest, ro)
        .sampled(BINDING_GAUX, g->aux.view, t.nearest, ro)
        .sampled(BINDING_GEMISSIVE, g->emissive.view, t.nearest, ro)
        .storage(BINDING_HDR, g->hdr.view)
        .storage(BINDING_REFLECTION, g->reflection.view)
        .storage(BINDING_OUTPUT, g->resolved.view)
        .storageBuffer(BINDING_RESOLVE_TILES, g->resolveTiles.buffer)
        .apply(ctx_, g == &targets_ ? passes_.resolveSet : passes_.sampledResolveSet);
  }
  // Temporal set i writes history i and reads the other.
  const VkImageLayout general = VK_IMAGE_LAYOUT_GENERAL;
  for (int i = 0; i < 2; ++i)
    DescriptorWrites()
        .buffer(BINDING_FRAME, frameUniforms_.buffer, frameUniforms_.size)
        .storage(BINDING_SAMPLED_COLOR, sampled_.resolved.view)
        .sampled(BINDING_RASTER_DEPTH, t.rasterDepth.view, t.nearest, ro)
        .sampled(BINDING_GALBEDO, t.albedo.view, t.nearest, ro)
        .sampled(BINDING_GEMISSIVE, t.emissive.view, t.nearest, ro)
        .sampled(BINDING_GAUX, t.aux.view, t.nearest, ro)
        .sampled(BINDING_HISTORY_COLOR, history_.color[1 - i].view, history_.linear, general)
        .sampled(BINDING_HISTORY_GEOMETRY, history_.geometry[1 - i].view, t.nearest, general)
        .storage(BINDING_OUTPUT, history_.color[i].view)
        .storage(BINDING_GEOMETRY_OUT, history_.geometry[i].view)
        .storage(BINDING_SURFACE_DEPTH_OUT, history_.surfaceDepth.view)
        .texelBuffer(BINDING_OBJECT_MOTION, objectMotion_.view)
        .sampled(BINDING_SKY, sky_.image.view, sky_.sampler, ro)
        .storageBuffer(BINDING_TEMPORAL_TILES, temporalTiles_.buffer)
        .apply(ctx_, passes_.temporalSets[i]);
  for (int i = 0; i < 2; ++i)
    DescriptorWrites()
        .buffer(BINDING_FRAME, frameUniforms_.buffer, frameUniforms_.size)
        .storage(BINDING_HDR, history_.color[i].view)
        .storage(BINDING_OUTPUT, t.ldr.view)
        .apply(ctx_, passes_.historyTonemapSets[i]);
  for (int i = 0; i < 2; ++i)
    DescriptorWrites()
        .buffer(BINDING_FRAME, frameUniforms_.buffer, frameUniforms_.size)
        .sampled(BINDING_HISTORY_GEOMETRY, history_.geometry[i].view, t.nearest, general)
        .apply(ctx_, passes_.historyDepthSets[i]);
  DescriptorWrites()
      .buffer(BINDING_FRAME, frameUniforms_.buffer, frameUniforms_.size)
      .storage(BINDING_HDR, t.resolved.view)
      .storage(BINDING_OUTPUT, t.ldr.view)
      .apply(ctx_, passes_.tonemapSet);
  // Clouds set i writes grid i and reads the other as its history. They march to the surfaces'
  // depth: below render scale 1 the temporal pass's (the depth buffer holds the meshes' only).
  bool sampled = !sampling_.reference();
  for (int i = 0; i < 2; ++i)
    DescriptorWrites()
        .buffer(BINDING_FRAME, frameUniforms_.buffer, frameUniforms_.size)
        .sampled(BINDING_DEPTH, sampled ? history_.surfaceDepth.view : t.depth.view, t.nearest, sampled ? general : ro)
        .storage(BINDING_HDR, t.resolved.view)
        .storage(BINDING_TRANSMITTANCE, t.transmittance.view)
        .texelBuffer(BINDING_CLOUD_RECORDS, clouds->recordsView())
        .texelBuffer(BINDING_CLOUD_CELLS, clouds->cellsView())
        .texelBuffer(BINDING_CLOUD_BRICKS, clouds->bricksView())
        .texelBuffer(BINDING_CLOUD_LIGHT_MAP, clouds->lightMapView())
        .storage(BINDING_CLOUD_GRID, t.cloudGrid[i].view)
        .storage(BINDING_CLOUD_GRID_DEPTH, t.cloudGridDepth[i].view)
        .storage(BINDING_CLOUD_READS, t.cloudReads.view)
        .storage(BINDING_CLOUD_SKY, cloudSky_.view)
        .sampled(BINDING_CLOUD_GRID_SAMPLED, t.cloudGrid[i].view, history_.linear, VK_IMAGE_LAYOUT_GENERAL)
        .sampled(BINDING_CLOUD_GRID_DEPTH_SAMPLED, t.cloudGridDepth[i].view, t.nearest, VK_IMAGE_LAYOUT_GENERAL)
        .sampled(BINDING_CLOUD_GRID_HISTORY, t.cloudGrid[1 - i].view, history_.linear, VK_IMAGE_LAYOUT_GENERAL)
        .sampled(BINDING_CLOUD_GRID_DEPTH_HISTORY, t.cloudGridDepth[1 - i].view, t.nearest, VK_IMAGE_LAYOUT_GENERAL)
        .storageBuffer(BINDING_CLOUD_FALLBACK, t.cloudFallback.buffer)
        .texelBuffer(BINDING_CLOUD_NANOVDB, clouds->nanoView())
        .apply(ctx_, passes_.cloudsSets[i]);
  DescriptorWrites()
      .buffer(BINDING_FRAME, frameUniforms_.buffer, frameUniforms_.size)
      .texelBuffer(BINDING_CLOUD_RECORDS, clouds->recordsView())
      .texelBuffer(BINDING_CLOUD_CELLS, clouds->cellsView())
      .texelBuffer(BINDING_CLOUD_BRICKS, clouds->bricksView())
      .texelBuffer(BINDING_CLOUD_LIGHT_MAP, clouds->lightMapView())
      .storageBuffer(BINDING_CLOUD_LIGHT_SCRATCH, clouds->lightScratchBuffer())
      .storageBuffer(BINDING_CLOUD_LIGHT_OUT, clouds->lightMapBuffer())
      .apply(ctx_, passes_.cloudLightSet);
  if (fields)
    DescriptorWrites()
        .buffer(BINDING_FRAME, frameUniforms_.buffer, frameUniforms_.size)
        .texelBuffer(BINDING_MESH_INSTANCES, fields->instancesView())
        .texelBuffer(BINDING_MESH_CELLS, fields->cellsView())
        .texelBuffer(BINDING_MESH_BRICKS, fields->bricksView())
        .storageBuffer(BINDING_MESH_LIGHT_SCRATCH, fields->lightScratchBuffer())
        .storageBuffer(BINDING_MESH_LIGHT_OUT, fields->lightMapBuffer())
        .apply(ctx_, passes_.meshLightSet);
}

void Frame::resize(VkExtent2D extent) {
  vkDeviceWaitIdle(ctx_.device);
  destroyTargets(ctx_, targets_);
  targets_ = createTargets(ctx_, extent);
  historyValid_ = false;
  prepareSampling();
  placeMeshPoints(scene_);
  if (sceneParams_.buffer) writeDescriptors();
  setCamera(scene_.camera);
}

// The glass pass's pixels (of a pass `extent` wide, the sampled grid below render scale 1): the
// screen rectangle of the transmissive nodes' bounding spheres, from their cubes' corners; the whole
// pass when the camera is inside one, or one is unbounded or crosses the near plane. None on screen:
// no pass (on llvmpipe a pixel without glass would still run the refraction's code, masked).
std::optional<VkRect2D> Frame::glassRect(VkExtent2D extent) const {
  if (glassSpheres_.empty()) return std::nullopt;
  CameraBasis b = cameraBasis(scene_.camera, int(targets_.extent.width), int(targets_.extent.height));
  glm::dvec3 eye = scene_.camera.position - renderOrigin(scene_.camera);
  glm::dvec2 lo(1e30), hi(-1e30);
  bool whole = false;
  for (const glm::vec4& s : glassSpheres_) {
    glm::dvec3 c = glm::dvec3(glm::vec3(s)) - eye;
    if (s.w < 0 || glm::length(c) <= 1.01 * s.w) {
      whole = true;
      break;
    }
    if (glm::dot(c, b.forward) + s.w < b.near) continue;  // wholly behind the camera
    for (int corner = 0; corner < 8 && !whole; ++corner) {
      glm::dvec3 q = c + glm::dvec3(corner & 1 ? s.w : -s.w, corner & 2 ? s.w : -s.w, corner & 4 ? s.w : -s.w);
      double z = glm::dot(q, b.forward);
      if (z < b.near) {
        whole = true;
        break;
      }
      glm::dvec2 ndc(glm::dot(q, b.right) / (z * b.tanHalfFov * b.aspect), glm::dot(q, b.up) / (z * b.tanHalfFov));
      glm::dvec2 px((ndc.x + 1) * 0.5 * targets_.extent.width, (1 - ndc.y) * 0.5 * targets_.extent.height);
      lo = glm::min(lo, px), hi = glm::max(hi, px);
    }
  }
  if (whole) return VkRect2D{{0, 0}, extent};
  // Output pixels to this pass's (the sampled grid's), a pixel of margin.
  double scale = double(extent.width) / targets_.extent.width;
  int x0 = std::max(0, int(std::floor(lo.x * scale)) - 1), y0 = std::max(0, int(std::floor(lo.y * scale)) - 1);
  int x1 = std::min(int(extent.width), int(std::ceil(hi.x * scale)) + 1), y1 = std::min(int(extent.height), int(std::ceil(hi.y * scale)) + 1);
  if (x1 <= x0 || y1 <= y0) return std::nullopt;
  return VkRect2D{{x0, y0}, {uint32_t(x1 - x0), uint32_t(y1 - y0)}};
}

void Frame::setCamera(const Camera& camera) {
  if (renderOrigin(camera) != renderOrigin(scene_.camera) && live_) {
    // Moved into another render-origin cell: the values are relative to the new one.
    Scene moved = scene_;
    moved.camera = camera;
    if (Status e = requestScene(moved)) HYBRID_WARN("%s", e->message().c_str());
  }
  scene_.camera = camera;
  uniforms_ = frameUniforms(scene_, targets_.extent);
}

// The per-frame part of the uniforms: this frame's phase of the sampled grid, the last frame's
// camera, and what the history may be used for.
void Frame::updateSampling() {
  int k = sampling_.stride;
  gpu::FrameUniforms& u = uniforms_;
  glm::ivec2 phase = sampling_.temporal ? samplePhase(int(frameIndex_ % uint64_t(k * k)), k) : glm::ivec2(0);
  phase_ = phase;
  VkExtent2D grid = sampled_.extent;
  if (sampling_.reference()) grid = targets_.extent;
  bool still = historyValid_ && sameCamera(prevCamera_, scene_.camera) && !valuesChanged_;
  // The clouds' grid of the last frame is this one's history while the camera only turns (clouds
  // stand far off: a turn moves them on screen by their direction alone) and nothing changed.
  cloudReuse_ = sampling_.temporal && historyValid_ && !valuesChanged_ && prevCamera_.position == scene_.camera.position &&
                prevCamera_.fovYDeg == scene_.camera.fovYDeg && cloudGridStride_ == sampling_.cloudStride;
  if (hasClouds()) {
    std::string shows = cloudSkyKey();
    cloudSkyStale_ = !cloudSkyEye_ || shows != cloudSkyShows_ ||
                     glm::length(scene_.camera.position - *cloudSkyEye_) > 0.03 * cloudSkyRadius_;
    if (cloudSkyStale_) {
      CloudVolumes::SkyMapView sky = clouds_->skyMapView(scene_);
      cloudSkyEye_ = scene_.camera.position, cloudSkyBounds_ = sky.bounds, cloudSkyRadius_ = sky.radius;
      cloudSkyShows_ = std::move(shows);
    }
  }
  if (!still) epoch_ = epoch_ % (1u << 20) + 1, framesInEpoch_ = 0;  // (exact in a float; never 0, the reconstructed pixels' mark)
  u.sampledSize = glm::vec4(float(grid.width), float(grid.height), float(epoch_), 0.0f);
  historyMode_ = HISTORY_NONE;
  if (sampling_.temporal && historyValid_)
    historyMode_ = !still ? HISTORY_REPROJECT : framesInEpoch_ >= k * k ? HISTORY_CONVERGED : HISTORY_STILL;
  if (historyMode_ == HISTORY_CONVERGED) historyIndex_ = lastWritten_;  // (updated in place)
  ++framesInEpoch_;
  u.sampling = glm::vec4(float(k), float(phase.x), float(phase.y), 0.0f);
  const MeshFields* fields = meshes_ ? meshes_->fields() : nullptr;
  u.meshFields = fields ? fields->header() : glm::vec4(0.0f);
  u.meshFields.w = float(std::min(sampling_.reflectionMeshSteps, scene_.settings.reflectionMaxSteps));
  u.sceneSphere = sceneExtent_.bounded ? sceneExtent_.sphere : glm::vec4(0.0f, 0.0f, 0.0f, -1.0f);
  Bound glass;
  for (size_t i = 0; i < glassSpheres_.size(); ++i) {
    Bound b{glm::vec3(glassSpheres_[i]), glassSpheres_[i].w};
    glass = i == 0 ? b : enclose(glass, b);
  }
  u.glassSphere = glm::vec4(glass.centre, glass.radius);
  for (int i = 0; i < SceneExtent::kMaxPlanes; ++i) u.scenePlanes[i] = sceneExtent_.planes[i];
  if (hasClouds()) {
    u.cloudAmbient.w = float(cloudSkyRadius_);
    u.cloudSky = glm::vec4(cloudSkyBounds_);
    u.cloudSkyEye = glm::vec4(glm::vec3(*cloudSkyEye_ - renderOrigin(scene_.camera)), 0.0f);
  }
  writeObjectMotion();
  u.prevViewProjRel = historyValid_ ? glm::mat4(previousViewProjection(prevCamera_, scene_.camera, int(targets_.extent.width), int(targets_.extent.height)))
                                    : glm::mat4(1.0f);
  std::memcpy(frameUniforms_.mapped, &u, sizeof u);
  valuesChanged_ = false;
}

void Frame::record(VkCommandBuffer cmd) {
  const ScenePipelines* scene = active();
  HYBRID_CHECK(scene != nullptr, "Frame::record before a scene was set");
  updateSampling();
  timestamps_.reset(cmd);
  // 1. Depth prepass: meshes into reversed-Z depth (clears it either way).
  timestamps_.begin(cmd, "prepass");
  recordDepthPrepass(cmd, targets_, meshPipelines_, meshes_.get(), scene_);
  timestamps_.end(cmd);
  // 2. Mesh G-buffer, depth test EQUAL (clears the G-buffer either way).
  timestamps_.begin(cmd, "gbuffer");
  recordMeshGBufferPass(cmd, targets_, meshPipelines_, meshes_.get(), scene_, !sampling_.reference());
  timestamps_.end(cmd);
  if (meshPoints_->count() > 0 && passes_.meshPoints) {  // glTF point clouds, into the mesh G-buffer
    timestamps_.begin(cmd, "mesh_points");
    recordMeshPointsPass(cmd, targets_, passes_, *meshPoints_, scene_.settings.meshPointSize);
    timestamps_.end(cmd);
  }
  bool sampled = !sampling_.reference();
  const Targets& shaded = sampled ? sampled_ : targets_;  // where the SDF, lighting and resolve passes draw
  // 3. SDF pass: sphere-trace every pixel (below render scale 1, one pixel per block) up to the
  //    raster depth, from where the cone prepass found no surface, write G-buffer and depth.
  if (scene->cone) {
    timestamps_.begin(cmd, "cone");
    recordConePass(cmd, targets_, *scene, passes_);
    timestamps_.end(cmd);
  }
  // 3 in splat mode: the points sampled again when the camera or the scene changed, then splatted
  //    into the visibility buffer, which the SDF pass resolves.
  if (scene->splatSample) {
    // Afresh when the projection, the render origin, the root cell or the level of detail changed;
    // else keeping what a camera move and the edits since left as it was.
    glm::vec4 root = splatRoot();
    const Camera &now = scene_.camera, &then = splatCamera_;
    bool sameProjection = now.fovYDeg == then.fovYDeg && now.near == then.near && now.far == then.far;
    bool fresh = splatOverflowed() || splatStale_ || !sameProjection || renderOrigin(now) != renderOrigin(then) ||
                 root != splatSampledRoot_;
    bool moved = !sameCamera(then, now);
    if (fresh || moved || !splatDirty_.empty()) {
      std::optional<SplatKeep> keep;  // (splat.keep false: afresh, the baseline)
      if (!fresh && scene_.settings.splatKeep) keep = SplatKeep{splatDirty_, moved ? std::optional(splatUniforms_) : std::nullopt};
      // When a quarter of the slots up to the last one used is empty (the splat reads them all), the
      // points past the new end first moved into the empty slots below it.
      if (keep && 4 * splat_->emptySlots() > splat_->counters().points) {
        timestamps_.begin(cmd, "splat_compact");
        recordSplatCompactPass(cmd, passes_, *splat_);
        timestamps_.end(cmd);
      }
      timestamps_.begin(cmd, "splat_sample");
      recordSplatSamplePass(cmd, *scene, passes_, *splat_, root, scene_.settings.splatLod * splatLodScale_, keep);
      timestamps_.end(cmd);
      splatStale_ = false;
      splatSampled_ = true;
      splatDirty_.clear();
      splatSampledRoot_ = root;
      splatUniforms_ = uniforms_;
      splatCamera_ = scene_.camera;
      ++splatSamplings_;
    }
    timestamps_.begin(cmd, "splat");
    recordSplatPass(cmd, passes_, *splat_, !scene_.meshes.empty());
    timestamps_.end(cmd);
  }
  timestamps_.begin(cmd, "sdf");
  if (sampled) recordSampledSdfPass(cmd, targets_, sampled_, *scene, passes_);
  else recordSdfPass(cmd, targets_, *scene, passes_);
  timestamps_.end(cmd);
  if (hasClouds()) prepareCloudPipelines();
  // The clouds' light maps that a sun or a cloud's turn made stale, before anything reads them.
  if (hasClouds() && sampling_.cloudLightMap) {
    std::vector<CloudVolumes::LightMapBuild> builds = clouds_->staleLightMaps(scene_);
    if (!builds.empty()) {
      timestamps_.begin(cmd, "cloud_light_maps");
      recordCloudLightMapPass(cmd, passes_, builds);
      cloudLightMapsBuilt_ += int(builds.size());
      timestamps_.end(cmd);
    }
  }
  if (hasClouds() && sampling_.cloudSkyMap && cloudSkyStale_) {  // (the clouds that reflection rays leaving the scene see)
    timestamps_.begin(cmd, "cloud_sky");
    recordCloudSkyPass(cmd, passes_, cloudVariant());
    ++cloudSkyMapsDrawn_;
    timestamps_.end(cmd);
  }
  // The mesh instances' light maps that a light's or an instance's move made stale.
  if (MeshFields* fields = meshes_ && sampling_.meshLightMap ? meshes_->fields() : nullptr) {
    std::vector<MeshFields::LightMapBuild> builds = fields->staleLightMaps(scene_);
    if (!builds.empty()) {
      if (!passes_.meshLightMap) {
        StaticSpirv lightMap = staticSpirv(StaticShader::mesh_light_map_comp);
        passes_.meshLightMap = createComputePipeline(ctx_, passes_.meshLightLayout.layout, lightMap.code, lightMap.bytes);
      }
      timestamps_.begin(cmd, "mesh_light_maps");
      recordMeshLightMapPass(cmd, passes_, builds);
      meshLightMapsBuilt_ += int(builds.size());
      timestamps_.end(cmd);
    }
  }
  // 4. Lighting: direct light, soft shadows, AO and reflection rays against the scene.
  VkDescriptorSet lightingSet = sampled ? passes_.sampledLightingSet : passes_.lightingSet;
  tiledLighting_ = scene->tiled() ? &shaded : nullptr;
  if (scene->tiled()) {
    timestamps_.begin(cmd, "lighting_tiles");
    recordLightingTilesPass(cmd, shaded, passes_, lightingSet);
    timestamps_.end(cmd);
  }
  timestamps_.begin(cmd, "lighting");
  std::optional<VkRect2D> glass = scene->glass ? glassRect(shaded.extent) : std::nullopt;
  recordLightingPass(cmd, shaded, *scene, passes_, cubeSky(), lightingSet, glass ? &*glass : nullptr,
                     timeLightingVariants_ ? &timestamps_ : nullptr);
  timestamps_.end(cmd);
  // 5. Reflection resolve: blur by roughness, weight by the environment BRDF.
  timestamps_.begin(cmd, "resolve");
  // (Over the lighting's tiles where they split by reflection rays: then some tiles march none.)
  tiledResolve_ = scene->tiled() && (lightingSplit(scene_).split & LIGHTING_VARIANT_REFLECTIONS) ? &shaded : nullptr;
  if (sampled) recordResolvePass(cmd, shaded, passes_.resolveSampled, passes_, passes_.sampledResolveSet, tiledResolve_);
  else recordResolvePass(cmd, shaded, passes_.resolve, passes_, passes_.resolveSet, tiledResolve_);
  timestamps_.end(cmd);
  // 5a. Below render scale 1: every output pixel from this frame's samples and the history.
  temporalTiled_ = sampled && historyMode_ != HISTORY_CONVERGED;
  if (sampled) {
    timestamps_.begin(cmd, "temporal");
    // (Converged: one invocation per sample; else one per block of stride x stride output pixels,
    // a row and a column more than the samples for the blocks before the phase's first, in tiles.)
    bool converged = historyMode_ == HISTORY_CONVERGED;
    auto variant = [&](int tiles, int motion) { return temporalPipeline(historyMode_, hasClouds(), sampling_.stride, motion, tiles); };
    // (Per tile list: the sky's, then the surface's by TILES_STILL_BIT and TILES_NO_MESH_BIT.)
    VkPipeline pipelines[TEMPORAL_TILE_LISTS] = {};
    if (converged) pipelines[0] = variant(TILES_ALL, motionMode_);
    for (int list = 0; !converged && list < TEMPORAL_TILE_LISTS; ++list) {
      int tiles = list + 1;
      bool still = tiles == TILES_SKY || ((tiles - TILES_SURFACE) & TILES_STILL_BIT);
      pipelines[list] = variant(tiles, still ? MOTION_NONE : motionMode_);
    }
    TemporalTiles tiles{temporalTiles_.buffer, temporalTileCount(sampled_.extent), meshMoved_};
    recordTemporalPass(cmd, targets_, history_, historyIndex_, pipelines, passes_, overHistory(), sampled_.extent,
                       converged ? nullptr : &tiles);
    if (blends()) recordHistoryDepthPass(cmd, targets_, historyIndex_, passes_);
    timestamps_.end(cmd);
  }
  // 5b. Alpha-blended mesh surfaces, lit forward, back to front.
  timestamps_.begin(cmd, "blend");
  recordForwardBlendPass(cmd, targets_, meshPipelines_, meshes_.get(), scene_);
  timestamps_.end(cmd);
  // 6. Clouds: each volume marched from the camera to the scene's depth, over the lit image.
  if (hasClouds()) {
    timestamps_.begin(cmd, "clouds");
    recordCloudsPass(cmd, targets_, passes_, cloudsDispatch());
    timestamps_.end(cmd);
  }
  // 7. Tonemap into the 8-bit output.
  timestamps_.begin(cmd, "tonemap");
  bool fromHistory = sampled && !overHistory();  // (nothing drawn over the history: no copy of it)
  recordTonemapPass(cmd, targets_, passes_, fromHistory ? passes_.historyTonemapSets[historyIndex_] : passes_.tonemapSet);
  timestamps_.end(cmd);
  finishFrame();
}

void Frame::renderOnce() {
  ctx_.submitNow([&](VkCommandBuffer cmd) { record(cmd); });
  // (A sampling that overflowed splat.budget drew holes: again at the coarser level of detail.)
  for (int again = 0; again < 3 && splatSampled_ && splat_->counters().droppedPoints > 0; ++again)
    ctx_.submitNow([&](VkCommandBuffer cmd) { record(cmd); });
}

bool Frame::splatOverflowed() {
  if (!splatSampled_) return false;
  splatSampled_ = false;
  const gpu::SplatCounters& c = splat_->counters();
  if (c.droppedPoints == 0 || splat_->budget() == 0) return false;  // (0: march mode's placeholders)
  // Points go as the inverse square of the cell size: a coarser level by the root of the excess.
  // (Every point tried, those kept and those beyond the budget; or, where the leaves did not fit,
  // the kept and the leaves, most of which become points.)
  double tried = double(c.keptPoints) + double(std::max(c.placed, c.leaves));
  splatLodScale_ *= float(std::sqrt(tried / double(splat_->budget())) * 1.05);
  return true;
}

// One variant per history mode, surface-depth output, stride (2 or 4: render scale 0.5 or 0.25),
// motion mode, tiles and the scene's kind of sky, made when first needed (most runs need a few).
VkPipeline Frame::temporalPipeline(int mode, bool surfaceDepth, int stride, int motion, int tiles) {
  VkPipeline& p = passes_.temporal[mode][surfaceDepth][stride == 4][motion][tiles][cubeSky()];
  if (!p) {
    StaticSpirv temporal = staticSpirv(StaticShader::temporal_comp);
    p = createComputePipeline(ctx_, passes_.temporalLayout.layout, temporal.code, temporal.bytes,
                              {mode, surfaceDepth ? 1 : 0, stride, motion, tiles, cubeSky() ? 1 : 0});
  }
  return p;
}

size_t Frame::meshLightMapBytes() const {
  return meshes_ && meshes_->fields() ? meshes_->fields()->lightMapBytes() : 0;
}

std::array<uint32_t, LIGHTING_VARIANTS> Frame::lightingTiles() const {
  std::array<uint32_t, LIGHTING_VARIANTS> counts{};
  const uint32_t* draws = tiledLighting_ ? static_cast<const uint32_t*>(tiledLighting_->lightingTiles.mapped) : nullptr;
  for (int v = 0; draws && v < LIGHTING_VARIANTS; ++v) counts[v] = draws[4 * v + 1];  // (the draws' instance counts)
  return counts;
}

std::array<uint32_t, 2> Frame::resolveTiles() const {
  const uint32_t* dispatches = tiledResolve_ ? static_cast<const uint32_t*>(tiledResolve_->resolveTiles.mapped) : nullptr;
  return dispatches ? std::array<uint32_t, 2>{dispatches[0], dispatches[4]} : std::array<uint32_t, 2>{};
}

std::array<uint32_t, TEMPORAL_TILE_LISTS> Frame::temporalTiles() const {
  std::array<uint32_t, TEMPORAL_TILE_LISTS> counts{};
  const uint32_t* dispatches = temporalTiled_ ? static_cast<const uint32_t*>(temporalTiles_.mapped) : nullptr;
  for (int list = 0; dispatches && list < TEMPORAL_TILE_LISTS; ++list) counts[list] = dispatches[4 * list];
  return counts;
}

int Frame::meshInstanceCount() const {
  return meshes_ && meshes_->fields() ? int(meshes_->fields()->instanceCount()) : 0;
}

bool Frame::hasClouds() const { return clouds_ && clouds_->count() > 0; }

// What the clouds' sky map shows, besides the eye: the volumes as placed, the lights, the sky and
// the clouds' settings (bytes compared, not read).
std::string Frame::cloudSkyKey() const {
  std::string key;
  auto add = [&](const auto& value) { key.append(reinterpret_cast<const char*>(&value), sizeof value); };
  for (const VolumeInstance& v : scene_.volumes) {
    key += v.file + '\n' + v.grid + '\n';
    add(v.position), add(v.rotationDeg), add(v.scale), add(v.density), add(v.albedo), add(v.phaseG);
  }
  for (const Light& l : scene_.lights) add(l.type), add(l.direction), add(l.position), add(l.color), add(l.intensity), add(l.radius);
  const Sky& sky = scene_.sky;
  add(sky.type), add(sky.zenith), add(sky.horizon), add(sky.ground), add(sky.intensity);
  const RenderSettings& s = scene_.settings;
  key += s.cloudLayout;
  add(s.cloudSteps), add(s.cloudMinTransmittance), add(s.cloudLightSteps), add(s.cloudSkipEmpty), add(s.cloudLightMapVoxels), add(s.cloudLightMap.size());
  add(sampling_.cloudSteps), add(sampling_.cloudLightMap);
  add(renderOrigin(scene_.camera));
  return key;
}

// The clouds' pipelines that this configuration draws with, each made when a frame first needs it
// (most frames never do, and NanoVDB's take seconds to compile on llvmpipe).
void Frame::prepareCloudPipelines() {
  PassResources& p = passes_;
  int v = cloudVariant();
  bool nano = v >> 1;
  auto make = [&](StaticShader bricks, StaticShader nanovdb, VkPipeline& out) {
    if (out) return;
    StaticSpirv spirv = staticSpirv(nano ? nanovdb : bricks);
    out = createComputePipeline(ctx_, p.cloudsLayout.layout, spirv.code, spirv.bytes, {v & 1});
  };
  using S = StaticShader;
  if (sampling_.cloudStride <= 1) make(S::clouds_comp, S::clouds_comp_nanovdb, p.clouds[v]);
  else {
    make(S::clouds_grid_comp, S::clouds_grid_comp_nanovdb, p.cloudsGrid[v]);
    make(S::clouds_composite_comp, S::clouds_composite_comp_nanovdb, p.cloudsComposite[v]);
    make(S::clouds_fallback_comp, S::clouds_fallback_comp_nanovdb, p.cloudsFallback[v]);
  }
  if (sampling_.cloudSkyMap) make(S::clouds_sky_comp, S::clouds_sky_comp_nanovdb, p.cloudsSky[v]);
  if (!p.cloudLightMap && sampling_.cloudLightMap) {
    StaticSpirv lightMap = staticSpirv(StaticShader::cloud_light_map_comp);
    p.cloudLightMap = createComputePipeline(ctx_, p.cloudLightLayout.layout, lightMap.code, lightMap.bytes);
  }
}

// The clouds pass's pixels (the volumes' rectangles, cut into disjoint ones: each pixel's ray
// marches every volume once), its grid's, and its history.
CloudsDispatch Frame::cloudsDispatch() {
  CloudsDispatch d;
  for (const CloudVolumes::Dispatch& v : clouds_->dispatches(scene_, targets_.extent)) {
    std::vector<glm::ivec4> pieces = {glm::ivec4(v.first, v.first + v.size)};  // (first, end) while cutting
    for (const glm::ivec4& o : d.pixels) {
      std::vector<glm::ivec4> left;
      for (glm::ivec4 p : pieces) {
        glm::ivec4 cut(glm::max(glm::ivec2(p), glm::ivec2(o)), glm::min(glm::ivec2(p.z, p.w), glm::ivec2(o.z, o.w)));
        if (cut.x >= cut.z || cut.y >= cut.w) {
          left.push_back(p);
          continue;
        }
        // What lies outside the cut: above, below, then left and right of it.
        if (p.y < cut.y) left.push_back({p.x, p.y, p.z, cut.y});
        if (cut.w < p.w) left.push_back({p.x, cut.w, p.z, p.w});
        if (p.x < cut.x) left.push_back({p.x, cut.y, cut.x, cut.w});
        if (cut.z < p.z) left.push_back({cut.z, cut.y, p.z, cut.w});
      }
      pieces = left;
    }
    d.pixels.insert(d.pixels.end(), pieces.begin(), pieces.end());
  }
  int k = d.stride = sampling_.cloudStride;
  glm::ivec2 gridSize = (glm::ivec2(int(targets_.extent.width), int(targets_.extent.height)) + k - 1) / k;
  glm::ivec2 low(INT_MAX), high(-1);
  for (glm::ivec4& p : d.pixels) {
    if (k > 1) {  // the blocks its pixels and their bilinear neighbours touch
      glm::ivec2 first = glm::max(glm::ivec2(p) / k - 1, glm::ivec2(0)), end = glm::min(glm::ivec2(p.z - 1, p.w - 1) / k + 1, gridSize - 1);
      d.grid.push_back(glm::ivec4(first, end - first + 1));
      low = glm::min(low, first), high = glm::max(high, end);
    }
    p = glm::ivec4(p.x, p.y, p.z - p.x, p.w - p.y);  // (first, size)
  }
  if (!d.grid.empty()) d.gridBounds = glm::ivec4(low, high - low + 1);
  d.variant = cloudVariant();
  d.frame = frameIndex_;
  d.reuse = cloudReuse_;
  d.previousGrid = cloudPreviousGrid_;
  d.gridIndex = cloudGridIndex_ = 1 - cloudGridIndex_;  // (the last frame's grid is the other)
  cloudPreviousGrid_ = d.gridBounds, cloudGridStride_ = k;
  return d;
}
bool Frame::overHistory() const { return blends() || hasClouds(); }

// Splat mode needs the splat pipeline, made only where the device has 64-bit buffer atomics.
Status Frame::modeSupported(const Scene& scene) const {
  if (scene.settings.mode == "splat" && !passes_.splat)
    return Error{scene.path, "/settings/mode", "splat mode needs 64-bit buffer atomics, which this Vulkan device lacks"};
  // (The points' slots and as many leaves, two vec4 each, are one storage buffer.)
  size_t bytes = 4 * size_t(scene.settings.splatBudget) * sizeof(glm::vec4);
  if (scene.settings.mode == "splat" && bytes > ctx_.properties.limits.maxStorageBufferRange)
    return Error{scene.path, "/settings/splat.budget",
                 "splat.budget " + std::to_string(scene.settings.splatBudget) + " needs " + std::to_string(bytes) +
                     " bytes of points; this Vulkan device allows " + std::to_string(ctx_.properties.limits.maxStorageBufferRange) +
                     " (at most " + std::to_string(ctx_.properties.limits.maxStorageBufferRange / (4 * sizeof(glm::vec4))) + ")"};
  return std::nullopt;
}

// The sampler's root cell: the cube around the sphere of the bounded top-level nodes when nothing
// else is at the top; else (planes, unbounded nodes) the cube of the march's reach around the camera.
glm::vec4 Frame::splatRoot() const {
  // Rounded, so that edits within the scene and camera moves keep it (and the cells, and the points
  // they did not touch): its size to the power of two R above the radius of what it must hold, its
  // centre to a lattice of R / 2, then moved off that lattice by a fixed fraction of R, so that
  // no cell's face lies on a round coordinate: a floor at y = 0 on cell faces had both cells'
  // points on it, 17 % more points on the default scene. The cube holds the sphere by R / 4 to spare.
  auto rounded = [](glm::vec4 sphere) {
    float r = std::exp2(std::ceil(std::log2(std::max(sphere.w, 1e-6f)))), step = 0.5f * r;
    glm::vec3 off = glm::vec3(0.0731f, 0.0317f, 0.0573f) * r;
    return glm::vec4(glm::round(glm::vec3(sphere) / step) * step + off, 1.5f * r);
  };
  bool planes = false;
  for (const glm::vec4& p : sceneExtent_.planes) planes |= glm::dot(glm::vec3(p), glm::vec3(p)) > 0.0f;
  if (sceneExtent_.bounded && !planes && sceneExtent_.sphere.w > 0.0f) return rounded(sceneExtent_.sphere);
  glm::vec3 eye(scene_.camera.position - renderOrigin(scene_.camera));
  return rounded(glm::vec4(eye, uniforms_.march.z));
}

bool Frame::blends() const {
  if (meshes_)
    for (const MeshDraw& d : meshes_->draws())
      if (d.blend) return true;
  return false;
}

// Each object's move since the last frame (a top-level node's, a mesh instance's): the map from
// where a point on it is now to where it was, in this frame's render-origin coordinates (composed
// in double; the identity for one that stood, for a new structure, and with
// temporal.object_motion off).
void Frame::writeObjectMotion() {
  glm::dmat4 toWorld = glm::translate(glm::dmat4(1.0), renderOrigin(scene_.camera)), fromWorld = glm::inverse(toWorld);
  bool known = scene_.settings.objectMotion && rootWorldLastFrame_.size() == rootWorld_.size();
  auto* rows = static_cast<glm::vec4*>(objectMotion_.mapped);
  int moved = 0;
  meshMoved_ = false;
  for (size_t k = 0; k < rootWorld_.size() && 3 * (k + 1) * sizeof(glm::vec4) <= objectMotion_.size; ++k) {
    bool moves = known && rootWorldLastFrame_[k] != rootWorld_[k];
    meshMoved_ = meshMoved_ || (moves && k >= scene_.sdf.size());  // (the mesh instances come after the nodes)
    glm::dmat4 move = moves ? fromWorld * rootWorldLastFrame_[k] * glm::inverse(rootWorld_[k]) * toWorld : glm::dmat4(1.0);
    for (int r = 0; r < 3; ++r) rows[3 * k + r] = glm::vec4(glm::dvec4(move[0][r], move[1][r], move[2][r], move[3][r]));
    moved += moves;
  }
  motionMode_ = moved == 0 ? MOTION_NONE : MOTION_ANY;
}

void Frame::finishFrame() {
  rootWorldLastFrame_ = rootWorld_;
  lastWritten_ = historyIndex_;
  lastPhase_ = phase_;
  if (sampling_.reference()) return;
  historyIndex_ = 1 - historyIndex_;
  prevCamera_ = scene_.camera;
  historyValid_ = true;
  ++frameIndex_;
}

}  // namespace hybrid
