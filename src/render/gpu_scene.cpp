#include "render/gpu_scene.h"

#include <cmath>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <sstream>

#include "core/file_io.h"
#include "core/log.h"
#include "gpu/shader_compiler.h"
#include "gpu/shader_sources.h"
#include "render/static_shaders.h"
#include "scene/camera.h"

namespace hybrid {

namespace {

std::string entrySource(const char* path) {
  for (const EmbeddedSource& s : embeddedShaderSources())
    if (std::string(s.path) == path) return s.text;
  return "";
}

// Structural settings become #defines: variants are generated code, not branches on uniforms.
std::string preamble(const Scene& scene, const GeneratedMap& map, const SdfProgram& program, bool bake,
                     const char* pass, bool brickFields) {
  const RenderSettings& s = scene.settings;
  std::ostringstream out;
  out << "#version 460\n" << pass;
  if (!s.debugDefine.empty()) out << "#define " << s.debugDefine << "\n";  // (debug.define: an experiment's switch)
  if (s.sdfMethod == "plain") out << "#define MARCH_PLAIN\n";
  if (s.mode == "splat") out << "#define SPLAT_MODE\n";
  if (s.mode == "splat" && s.splatStyle == "brush") out << "#define SPLAT_BRUSH\n";
  if (!samplingOf(s).reference()) out << "#define SAMPLED_PIXELS\n";
  if (samplingOf(s).conePrepass) out << "#define CONE_START\n";
  if (s.lighting == "phong") out << "#define LIGHTING_PHONG\n";
  if (s.shadows) out << "#define SHADOWS\n";
  if (s.reflections) out << "#define REFLECTIONS\n";
  if (s.ao == "normal") out << "#define AO_NORMAL\n";
  if (s.ao == "fast") out << "#define AO_FAST\n";
  if (scene.sky.type == Sky::Type::cubemap) out << "#define SKY_CUBEMAP\n";
  out << "#include \"shared/bindings.h\"\n"
      << "layout(set = 0, binding = BINDING_FRAME, std140) uniform FrameBlock { FrameUniforms frame; };\n"
      ;
  if (bake) {
    // The values as constants: LLVM folds identity transforms, unit scales and the like away.
    // Dynamic nodes' slots stay in the uniform buffer (PD[]); their constants are zeros, so moving
    // them leaves this text, and the pipelines, as they are.
    if (program.anyDynamic())
      out << "layout(set = 0, binding = BINDING_SCENE, std140) uniform SceneBlock { vec4 PD[" << map.paramCount << "]; };\n";
    std::vector<glm::vec4> constants = program.staticParams();
    out << "const vec4 P[" << map.paramCount << "] = vec4[](\n";
    for (int i = 0; i < map.paramCount; ++i) {
      glm::vec4 v = i < int(constants.size()) ? constants[i] : glm::vec4(0);
      char buf[160];
      std::snprintf(buf, sizeof buf, "%s  vec4(%.9g, %.9g, %.9g, %.9g)", i ? ",\n" : "", v.x, v.y, v.z, v.w);
      out << buf;
    }
    out << ");\n";
    // Materials are looked up by a computed index: from an array of their own, since a dynamic
    // index into P[] would make the compiler keep all of it in memory (minutes to compile, slow).
    out << "const vec4 MATERIALS[" << std::max(1, 3 * program.materialCount) << "] = vec4[](\n";
    for (int i = 0; i < std::max(1, 3 * program.materialCount); ++i) {
      glm::vec4 v = i < 3 * program.materialCount ? program.params[program.materialBase + i] : glm::vec4(0);
      char buf[160];
      std::snprintf(buf, sizeof buf, "%s  vec4(%.9g, %.9g, %.9g, %.9g)", i ? ",\n" : "", v.x, v.y, v.z, v.w);
      out << buf;
    }
    out << ");\n#define MATERIAL(i) MATERIALS[i]\n";
  } else {
    out << "layout(set = 0, binding = BINDING_SCENE, std140) uniform SceneBlock { vec4 P[" << map.paramCount << "]; };\n"
        << "#define MATERIAL(i) P[MATERIAL_BASE + (i)]\n#define PD P\n";
  }
  out << "#include \"shared/sdf_shapes.h\"\n";
  if (!map.culled.empty()) out << "#include \"lib/cull_grid.glsl\"\n";
  if (brickFields) out << "#include \"lib/brick_field.glsl\"\n";  // mesh shapes, the lighting's mesh fields
  out << map.glsl;
  return out.str();
}

// A custom function's compile error, named by its node's JSON path and its own line. (The program
// is built again for its nodes' paths: only when a compile failed.)
Error describe(const Scene& scene, const GeneratedMap& map, const Error& e, const std::vector<ShaderError>& errors) {
  auto built = buildSdfProgram(scene, renderOrigin(scene.camera));
  if (!built) return built.error();
  const SdfProgram& program = *built;
  for (const ShaderError& se : errors) {
    int k = se.sourceString - GeneratedMap::kCustomSourceBase;
    if (k >= 0 && k < int(map.customNodes.size()))
      return Error{scene.path, program.nodes[map.customNodes[k]].source->path + "/glsl",
                   "line " + std::to_string(se.line) + ": " + se.message};
  }
  // Not the user's code: a bug in the generator. Still one line, with glslang's first complaint.
  std::string first = errors.empty() ? e.what.substr(0, e.what.find('\n'))
                                     : "line " + std::to_string(errors[0].line) + ": " + errors[0].message;
  return Error{scene.path, "generated shader", first};
}

}  // namespace

Expected<SceneShaderSources> generateSceneShaders(const Scene& scene, const SdfProgram& program, bool bake,
                                                  int meshInstances) {
  SceneShaderSources out;
  out.map = generateMap(program, minCulledRoots(scene.settings.sdfCulling));
  // The SDF pass counts primitive evaluations (the evals AOV); the lighting pass does not.
  const char* counting = "int sdfEvals = 0;\n#define SDF_COUNT_EVAL ++sdfEvals\n";
  bool meshShapes = !program.meshFields.empty();
  auto frag = expandIncludes(preamble(scene, out.map, program, bake, counting, meshShapes) + entrySource("sdf.frag.glsl"));
  if (!frag) return frag.error();
  // The lighting pass's rays see the meshes too, through their distance fields (render/mesh_fields.h).
  bool meshFields = !scene.meshes.empty() && scene.settings.meshFields;
  // (Their shadows from the instances' light maps when the configuration builds them.)
  bool lightMaps = samplingOf(scene.settings).meshLightMap && scene.settings.shadows;
  std::string fields = meshFields ? "#define MESH_FIELDS\n#define MESH_INSTANCES " + std::to_string(meshInstances) +
                                       (lightMaps ? "\n#define MESH_LIGHT_MAPS" : "") + "\n#include \"lib/mesh_field.glsl\"\n"
                                 : "";
  // Surfaces under clouds: the shadow rays toward a directional light take the clouds' transmittance.
  // (From the clouds' light maps when the configuration builds them.)
  std::string clouds = scene.volumes.empty() ? ""
                                             : "#define CLOUD_VOLUMES " + std::to_string(scene.volumes.size()) +
                                                   "\nconst bool CLOUD_LIGHT_MAP = " +
                                                   (samplingOf(scene.settings).cloudLightMap ? "true" : "false") +
                                                   ";\n#include \"lib/clouds.glsl\"\n" +
                                                   "layout(set = 0, binding = BINDING_CLOUD_SKY) uniform sampler2D cloudSky;\n" +
                                                   (samplingOf(scene.settings).cloudSkyMap ? "#define CLOUD_SKY_MAP\n" : "");
  // The lighting with or without the fields and the reflection rays' march (LIGHTING_VARIANT_*
  // bits; without the march, reflections see the sky as a ray that leaves).
  // One mesh: its fields' loops run over the one instance the tile's rays can reach (the tile's
  // point says which), not over every instance.
  std::string oneField = meshFields ? "#define MESH_FIELDS\n#define MESH_INSTANCES 1\n#define MESH_ONE_INSTANCE\n" +
                                          std::string(lightMaps ? "#define MESH_LIGHT_MAPS\n" : "") +
                                          "#include \"lib/mesh_field.glsl\"\n"
                                    : "";
  auto lighting = [&](int variant) {
    bool withFields = meshFields && (variant & LIGHTING_VARIANT_FIELDS);
    bool skyOnly = scene.settings.reflections && !(variant & LIGHTING_VARIANT_REFLECTIONS);
    return expandIncludes(preamble(scene, out.map, program, bake, "", meshShapes || withFields) +
                          (variant & LIGHTING_VARIANT_MAPS_ONLY ? "#define MESH_SHADOW_MAPS_ONLY\n" : "") +
                          (withFields ? (variant & LIGHTING_VARIANT_ONE_MESH ? oneField : fields) : "") +
                          (skyOnly ? "#undef REFLECTIONS\n#define REFLECTION_SKY\n" : "") + clouds +
                          entrySource("lighting.frag.glsl"));
  };
  LightingSplit split = lightingSplit(scene);
  auto light = lighting(split.full);
  if (!light) return light.error();
  out.sdfFragment = *frag;
  out.lighting = *light;
  // Tiled: each variant a tile can sort into (those bits the tiles do not split by are the full one's).
  for (int v = 0; split.split && v < LIGHTING_VARIANTS; ++v) {
    if ((v & ~split.split) != (split.full & ~split.split)) continue;
    if ((v & (LIGHTING_VARIANT_ONE_MESH | LIGHTING_VARIANT_MAPS_ONLY)) && !(v & LIGHTING_VARIANT_FIELDS)) continue;  // (of no field)
    if ((v & LIGHTING_VARIANT_MAPS_ONLY) && (v & (LIGHTING_VARIANT_REFLECTIONS | LIGHTING_VARIANT_ONE_MESH))) continue;
    auto variant = v == split.full ? light : lighting(v);
    if (!variant) return variant.error();
    out.lightingTiles[v] = *variant;
  }
  if (!out.map.transmissiveRoots.empty()) {  // glass: its pass, over the glass's screen rectangle
    auto glass = expandIncludes(preamble(scene, out.map, program, bake, "#define GLASS_PASS\n", meshShapes || meshFields) +
                                fields + clouds + entrySource("lighting.frag.glsl"));
    if (!glass) return glass.error();
    out.glass = *glass;
  }
  if (samplingOf(scene.settings).conePrepass) {
    auto cone = expandIncludes(preamble(scene, out.map, program, bake, "", meshShapes) + entrySource("cone.frag.glsl"));
    if (!cone) return cone.error();
    out.cone = *cone;
  }
  if (scene.settings.mode == "splat") {
    const char* subgroups = "#extension GL_KHR_shader_subgroup_arithmetic : require\n#extension GL_KHR_shader_subgroup_ballot : require\n";
    auto sample = expandIncludes(preamble(scene, out.map, program, bake, subgroups, meshShapes) + entrySource("splat_sample.comp.glsl"));
    if (!sample) return sample.error();
    out.splatSample = *sample;
  }
  return out;
}

SceneLayouts createSceneLayouts(Context& ctx) {
  const VkDescriptorType ubo = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, tex = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
                         img = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, texel = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER,
                         ssbo = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, utexel = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
  SceneLayouts l;
  l.sdf = createPipelineLayout(ctx,
                               {{BINDING_FRAME, ubo}, {BINDING_SCENE, ubo}, {BINDING_RASTER_DEPTH, tex},
                                {BINDING_GALBEDO, tex}, {BINDING_GNORMAL, tex}, {BINDING_GEMISSIVE, tex}, {BINDING_GAUX, tex},
                                {BINDING_CONE_START, tex},
                                {BINDING_CULL_PARAMS, texel}, {BINDING_CULL_LISTS, texel},
                                {BINDING_MESH_INSTANCES, texel}, {BINDING_MESH_CELLS, texel}, {BINDING_MESH_BRICKS, texel},
                                {BINDING_SPLAT_POINTS, texel}, {BINDING_SPLAT_VISIBILITY, utexel}},
                               VK_SHADER_STAGE_FRAGMENT_BIT);
  l.splatSample = createPipelineLayout(ctx,
                                       {{BINDING_FRAME, ubo}, {BINDING_SCENE, ubo}, {BINDING_CULL_PARAMS, texel},
                                        {BINDING_CULL_LISTS, texel}, {BINDING_MESH_INSTANCES, texel},
                                        {BINDING_MESH_CELLS, texel}, {BINDING_MESH_BRICKS, texel},
                                        {BINDING_SPLAT_CELLS, ssbo}, {BINDING_SPLAT_COUNTERS, ssbo}, {BINDING_SPLAT_KEEP, ubo},
                                        {BINDING_SPLAT_POINTS, ssbo}, {BINDING_SPLAT_POINT_CELLS, ssbo},
                                        {BINDING_SPLAT_FREE_SLOTS, ssbo}},
                                       VK_SHADER_STAGE_COMPUTE_BIT, 6 * 4);
  l.lighting = createPipelineLayout(ctx,
                                    {{BINDING_FRAME, ubo}, {BINDING_SCENE, ubo}, {BINDING_CULL_PARAMS, texel},
                                     {BINDING_CULL_LISTS, texel}, {BINDING_DEPTH, tex},
                                     {BINDING_GALBEDO, tex}, {BINDING_GNORMAL, tex}, {BINDING_GEMISSIVE, tex},
                                     {BINDING_GAUX, tex}, {BINDING_HDR, img}, {BINDING_REFLECTION, img},
                                     {BINDING_SKY, tex}, {BINDING_MESH_INSTANCES, texel}, {BINDING_MESH_CELLS, texel},
                                     {BINDING_MESH_BRICKS, texel}, {BINDING_CLOUD_RECORDS, texel},
                                     {BINDING_CLOUD_CELLS, texel}, {BINDING_CLOUD_BRICKS, texel},
                                     {BINDING_CLOUD_LIGHT_MAP, texel}, {BINDING_CLOUD_SKY, tex},
                                     {BINDING_MESH_LIGHT_MAP, texel},
                                     {BINDING_LIGHTING_TILES, ssbo}, {BINDING_LIGHTING_TILE_BOUNDS, ssbo},
                                     {BINDING_RESOLVE_TILES, ssbo}},
                                    VK_SHADER_STAGE_FRAGMENT_BIT | VK_SHADER_STAGE_COMPUTE_BIT);  // (compute: its tiles)
  return l;
}

void destroySceneLayouts(Context& ctx, SceneLayouts& l) {
  destroyPipelineLayout(ctx, l.sdf);
  destroyPipelineLayout(ctx, l.lighting);
  destroyPipelineLayout(ctx, l.splatSample);
}

Expected<std::unique_ptr<ScenePipelines>> buildScenePipelines(Context& ctx, const Scene& scene,
                                                              const SceneShaderSources& sources,
                                                              const SceneLayouts& layouts) {
  auto start = std::chrono::steady_clock::now();
  // A developer's look at what the scene compiled to (HYBRID_DUMP_SHADERS=DIR).
  if (const char* dir = std::getenv("HYBRID_DUMP_SHADERS")) {
    for (auto [name, text] : {std::pair{"/sdf.frag", &sources.sdfFragment}, {"/lighting.frag", &sources.lighting},
                              {"/cone.frag", &sources.cone}, {"/splat_sample.comp", &sources.splatSample}})
      if (Status e = writeFileAtomic(dir + std::string(name), text->data(), text->size()))
        HYBRID_WARN("%s", e->message().c_str());
  }
  std::vector<ShaderError> errors;
  auto frag = compileGlsl(ShaderStage::fragment, sources.sdfFragment, "sdf.frag", &errors);
  if (!frag) return describe(scene, sources.map, frag.error(), errors);
  auto light = compileGlsl(ShaderStage::fragment, sources.lighting, "lighting.frag", &errors);
  if (!light) return describe(scene, sources.map, light.error(), errors);
  // (Tiled only where the device can sort the tiles and draw them as points.)
  std::optional<CompiledShader> variants[LIGHTING_VARIANTS];
  for (int v = 0; ctx.lightingTiles && v < LIGHTING_VARIANTS; ++v) {
    if (sources.lightingTiles[v].empty()) continue;
    auto c = compileGlsl(ShaderStage::fragment, sources.lightingTiles[v], "lighting.frag", &errors);
    if (!c) return describe(scene, sources.map, c.error(), errors);
    variants[v] = std::move(*c);
  }

  auto p = std::make_unique<ScenePipelines>();
  p->structureKey = sources.key();
  StaticSpirv vs = staticSpirv(StaticShader::fullscreen_vert);
  GraphicsPipelineDesc desc{layouts.sdf.layout, vs.code, vs.bytes, frag->spirv.data(), frag->spirv.size() * 4};
  desc.colorFormats.assign(std::begin(kGBufferFormats), std::end(kGBufferFormats));
  desc.depthFormat = VK_FORMAT_D32_SFLOAT;
  p->sdf = createGraphicsPipeline(ctx, desc);
  // A fragment shader with no attachments that stores to images: a compute shader would do, but
  // llvmpipe builds compute shaders as coroutines, and LLVM's coroutine frame takes minutes for
  // a scene of a few dozen shapes with reflections (seconds as a fragment shader).
  // Depth-tested to the pixels where something was hit (the sky's: render/lighting_pass.cpp).
  GraphicsPipelineDesc lit{layouts.lighting.layout, vs.code, vs.bytes, light->spirv.data(), light->spirv.size() * 4};
  lit.depthFormat = VK_FORMAT_D32_SFLOAT;
  lit.depthWrite = false;
  lit.depthCompare = VK_COMPARE_OP_LESS;  // the fullscreen triangle's depth 0 in front of any surface (reversed Z)
  // Each variant over its tiles: a point per tile from their vertex buffer.
  StaticSpirv tile = staticSpirv(StaticShader::lighting_tile_vert);
  GraphicsPipelineDesc tiled = lit;
  tiled.vertex = tile.code, tiled.vertexBytes = tile.bytes;
  tiled.bindings = {{0, 16, VK_VERTEX_INPUT_RATE_INSTANCE}};
  tiled.attributes = {{0, 0, VK_FORMAT_R32G32B32A32_SFLOAT, 0}};
  tiled.topology = VK_PRIMITIVE_TOPOLOGY_POINT_LIST;
  for (int v = 0; v < LIGHTING_VARIANTS; ++v) {
    if (!variants[v]) continue;
    tiled.fragment = variants[v]->spirv.data(), tiled.fragmentBytes = variants[v]->spirv.size() * 4;
    p->lightingTiles[v] = createGraphicsPipeline(ctx, tiled);
  }
  if (!p->tiled()) p->lighting = createGraphicsPipeline(ctx, lit);
  if (!sources.glass.empty()) {
    auto glass = compileGlsl(ShaderStage::fragment, sources.glass, "glass.frag", &errors);
    if (!glass) return describe(scene, sources.map, glass.error(), errors);
    GraphicsPipelineDesc g = lit;
    g.fragment = glass->spirv.data(), g.fragmentBytes = glass->spirv.size() * 4;
    p->glass = createGraphicsPipeline(ctx, g);
  }
  if (!sources.cone.empty()) {
    auto cone = compileGlsl(ShaderStage::fragment, sources.cone, "cone.frag", &errors);
    if (!cone) return describe(scene, sources.map, cone.error(), errors);
    GraphicsPipelineDesc c{layouts.sdf.layout, vs.code, vs.bytes, cone->spirv.data(), cone->spirv.size() * 4};
    c.colorFormats = {kConeStartFormat};
    p->cone = createGraphicsPipeline(ctx, c);
  }
  if (!sources.splatSample.empty()) {
    auto sample = compileGlsl(ShaderStage::compute, sources.splatSample, "splat_sample.comp", &errors);
    if (!sample) return describe(scene, sources.map, sample.error(), errors);
    p->splatSample = createComputePipeline(ctx, layouts.splatSample.layout, sample->spirv);
  }
  p->compileMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return p;
}

void destroyScenePipelines(Context& ctx, ScenePipelines& p) {
  if (p.sdf) vkDestroyPipeline(ctx.device, p.sdf, nullptr);
  if (p.lighting) vkDestroyPipeline(ctx.device, p.lighting, nullptr);
  for (VkPipeline v : p.lightingTiles)
    if (v) vkDestroyPipeline(ctx.device, v, nullptr);
  if (p.cone) vkDestroyPipeline(ctx.device, p.cone, nullptr);
  if (p.glass) vkDestroyPipeline(ctx.device, p.glass, nullptr);
  if (p.splatSample) vkDestroyPipeline(ctx.device, p.splatSample, nullptr);
}

// The radiance a cloud scatters from the sky: the gradient's mean over the sphere (its upper half
// from zenith to horizon, the lower from horizon to ground, as shaders/lib/sky.glsl draws them),
// times the sky's intensity. (A cubemap sky: its gradient colours, which default to a blue sky.)
static glm::vec3 skyAmbient(const Sky& sky) {
  glm::dvec3 sum(0.0);
  const int n = 64;
  for (int i = 0; i < n; ++i) {  // y uniform in [-1, 1] is uniform over the sphere's area
    double y = -1.0 + (i + 0.5) * 2.0 / n;
    glm::dvec3 c = y >= 0 ? glm::mix(glm::dvec3(sky.horizon), glm::dvec3(sky.zenith), std::pow(y, 0.5))
                          : glm::mix(glm::dvec3(sky.horizon), glm::dvec3(sky.ground), std::pow(-y, 0.4));
    sum += c;
  }
  return glm::vec3(sum / double(n)) * sky.intensity;
}

LightingSplit lightingSplit(const Scene& scene) {
  const RenderSettings& s = scene.settings;
  bool fields = !scene.meshes.empty() && s.meshFields;
  bool reflections = s.reflections;
  LightingSplit split;
  split.full = (fields ? LIGHTING_VARIANT_FIELDS : 0) | (reflections ? LIGHTING_VARIANT_REFLECTIONS : 0);
  if (!s.lightingTiles) return split;
  // The light maps alone (no step of a field) only where the tiles do not split by one mesh, and
  // without reflection rays: one variant more to compile, not four (the course's compile took twice
  // as long with all of them, for 13 of its 468 tiles).
  // (Every surface marches a reflection ray at a roughness limit of 1: nothing to split there.)
  bool lightMaps = fields && samplingOf(s).meshLightMap && s.shadows;
  split.split = (fields ? LIGHTING_VARIANT_FIELDS : 0) | (fields && scene.meshes.size() > 1 ? LIGHTING_VARIANT_ONE_MESH : 0) |
                (lightMaps && scene.meshes.size() == 1 ? LIGHTING_VARIANT_MAPS_ONLY : 0) |
                (reflections && samplingOf(s).reflectionMaxRoughness < 1 ? LIGHTING_VARIANT_REFLECTIONS : 0);
  return split;
}

gpu::FrameUniforms frameUniforms(const Scene& scene, VkExtent2D extent) {
  gpu::FrameUniforms u{};
  CameraBasis b = cameraBasis(scene.camera, int(extent.width), int(extent.height));
  u.viewProjRel = glm::mat4(projectionReversedZ(b) * viewRotation(b));
  // Positions the shaders see are relative to the render origin (camera.h): float keeps up.
  glm::dvec3 origin = renderOrigin(scene.camera);
  u.cameraPosition = glm::vec4(glm::vec3(b.position - origin), float(b.tanHalfFov));
  u.cameraRight = glm::vec4(glm::vec3(b.right), float(b.aspect));
  u.cameraUp = glm::vec4(glm::vec3(b.up), float(b.near));
  u.cameraForward = glm::vec4(glm::vec3(b.forward), float(b.far));
  u.resolution = glm::vec4(float(extent.width), float(extent.height), 1.0f / extent.width, 1.0f / extent.height);
  const RenderSettings& s = scene.settings;
  float marchFar = s.sdfFar > 0 ? std::min(s.sdfFar, scene.camera.far) : scene.camera.far;
  float pixelAngle = float(2.0 * b.tanHalfFov / extent.height);
  u.march = glm::vec4(float(s.sdfMaxSteps), s.sdfEpsilonScale, marchFar, pixelAngle);
  u.shadow = glm::vec4(float(s.shadowMaxSteps), s.shadowSoftness, float(s.reflectionMaxSteps), s.reflectionBlur);
  u.ambientOcclusion = glm::vec4(float(s.aoSamples), s.aoDistance, s.ambient, s.exposure);
  u.skyZenith = glm::vec4(scene.sky.zenith, scene.sky.type == Sky::Type::cubemap ? 1.0f : 0.0f);
  u.skyHorizon = glm::vec4(scene.sky.horizon, scene.sky.intensity);
  int count = std::min<int>(int(scene.lights.size()), MAX_LIGHTS);
  u.skyGround = glm::vec4(scene.sky.ground, float(count));
  int rays = (s.shadows ? LIGHTING_RAYS_SHADOW : 0) | (s.reflections ? LIGHTING_RAYS_REFLECTION : 0) |
             (s.ao == "normal" ? LIGHTING_RAYS_AO : 0);
  LightingSplit split = lightingSplit(scene);
  u.options = glm::vec4(s.sdfRasterBound ? 1.0f : 0.0f, samplingOf(s).reflectionMaxRoughness, float(rays),
                        float(split.split | split.full << 4));
  u.clouds = glm::vec4(float(scene.volumes.size()), s.cloudMinTransmittance, float(s.cloudLightSteps), s.cloudSkipEmpty ? 0.0f : 1.0f);
  u.cloudAmbient = glm::vec4(skyAmbient(scene.sky), 0.0f);
  // The plain baseline's fixed epsilon is the footprint at the camera's focus distance (its target).
  double epsPerMetre = s.sdfEpsilonScale * double(pixelAngle);
  if (s.sdfMethod == "plain") {
    double focus = glm::length(scene.camera.target - b.position);
    u.tracer = glm::vec4(0.0f, float(epsPerMetre * focus), 1.0f, 0.0f);
  } else {
    u.tracer = glm::vec4(float(epsPerMetre), 1e-6f, s.sdfRelaxation, 0.0f);
  }
  for (int i = 0; i < count; ++i) {
    const Light& l = scene.lights[i];
    bool point = l.type == Light::Type::point;
    glm::vec3 where = point ? glm::vec3(l.position - origin) : l.direction;
    u.lights[i].positionOrDirection = glm::vec4(where, point ? LIGHT_POINT : LIGHT_DIRECTIONAL);
    u.lights[i].colorRadius = glm::vec4(l.color * l.intensity, l.radius);
  }
  return u;
}

}  // namespace hybrid
