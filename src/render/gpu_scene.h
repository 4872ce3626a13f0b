#pragma once
// What the GPU needs of a Scene: the generated scene shaders (SDF pass and lighting pass), their
// pipelines, and the uniform buffers. Built off the render thread when the structure changes.
#include <memory>
#include <string>

#include "compile/sdf_codegen.h"
#include "gpu/pipelines.h"
#include "gpu/resources.h"
#include "render/targets.h"
#include "scene/scene.h"
#include "shaders/shared/bindings.h"

namespace hybrid {

struct ScenePipelines {
  std::string structureKey;  // the generated source of both shaders: equal key, same pipelines
  VkPipeline sdf = VK_NULL_HANDLE, lighting = VK_NULL_HANDLE;
  // With lighting.tiles, in place of `lighting`: the lighting's variants (LIGHTING_VARIANT_* bits),
  // each drawn over the tiles that need what it has (render/lighting_pass.cpp); null where no tile can.
  VkPipeline lightingTiles[LIGHTING_VARIANTS] = {};
  bool tiled() const {
    for (VkPipeline p : lightingTiles)
      if (p) return true;
    return false;
  }
  VkPipeline cone = VK_NULL_HANDLE;  // the cone prepass, when the settings ask for it
  VkPipeline splatSample = VK_NULL_HANDLE;  // splat mode's sampler (compute)
  VkPipeline glass = VK_NULL_HANDLE;        // the glass pass, when the scene has transmissive nodes
  double compileMs = 0;  // glslang + pipeline creation
};

// The generated sources for a scene (no GPU work): the key decides whether pipelines can be reused.
// Live sources read every value from the scene uniform buffer (edits need no new shader); baked
// ones hold the values as constants, 5-6x faster on lavapipe, and change with every edit.
struct SceneShaderSources {
  std::string sdfFragment, lighting, cone;  // (cone: empty without the prepass)
  std::string splatSample;                  // (empty in march mode)
  std::string glass;                        // (empty without transmissive materials)
  std::string lightingTiles[LIGHTING_VARIANTS];  // (empty where no tile can need the variant, or all untiled)
  GeneratedMap map;
  std::string key() const {
    std::string k = sdfFragment + lighting + cone + splatSample + glass;
    for (const std::string& v : lightingTiles) k += v;
    return k;
  }
};
// `meshInstances`: the lighting's mesh-field instances (structure: the loop over them is unrolled).
Expected<SceneShaderSources> generateSceneShaders(const Scene& scene, const SdfProgram& program, bool bake,
                                                  int meshInstances);

// The layouts every scene pipeline uses (they never change, so Frame owns them).
struct SceneLayouts {
  PipelineLayout sdf, lighting;  // (the cone prepass uses the SDF pass's)
  PipelineLayout splatSample;    // push constants: its level (shaders/splat_sample.comp.glsl)
};
SceneLayouts createSceneLayouts(Context& ctx);
void destroySceneLayouts(Context& ctx, SceneLayouts& layouts);

// Compiles and creates the pipelines; thread-safe (runs on a worker thread in the demo).
Expected<std::unique_ptr<ScenePipelines>> buildScenePipelines(Context& ctx, const Scene& scene,
                                                              const SceneShaderSources& sources,
                                                              const SceneLayouts& layouts);
void destroyScenePipelines(Context& ctx, ScenePipelines& p);

gpu::FrameUniforms frameUniforms(const Scene& scene, VkExtent2D extent);

// What the lighting's tiles sort by (LIGHTING_VARIANT_* bits): the variants the tiles split into,
// and the scene's full one (what every pixel has untiled). `split` is 0 when the lighting is not tiled.
struct LightingSplit {
  int split = 0, full = 0;
};
LightingSplit lightingSplit(const Scene& scene);

}  // namespace hybrid
