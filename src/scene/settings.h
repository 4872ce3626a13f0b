#pragma once
// Render settings: every one has a dotted key, usable in the scene's "settings" object and in
// `--set KEY=VALUE` on the command line.
#include <string>
#include <vector>

#include "core/error.h"

namespace hybrid {

struct RenderSettings {
  // quality: reference (every ray for every pixel at full resolution, nothing reused across frames)
  // | interactive (reduced render scale with temporal reuse). Empty: the command's default
  // (render: reference; demo and bench: interactive). Its parts are settings of their own.
  std::string quality;
  float renderScale = 0;          // render.scale: the SDF march and lighting rays' scale (0 = the quality's)
  std::string temporal = "auto";  // temporal.reuse: auto (on in interactive) | on | off
  bool objectMotion = true;       // temporal.object_motion: moved top-level SDF nodes and mesh instances carry their history
  std::string conePrepass = "auto";  // sdf.cone_prepass: auto (on in interactive) | on | off
  std::string mode = "march";     // march | splat
  int splatBudget = 1 << 21;      // splat.budget: the most points
  float splatLod = 1;             // splat.lod: a point's cell in pixels at its distance
  std::string splatStyle = "disc";  // splat.style: disc | brush
  bool splatKeep = true;          // splat.keep: a change samples only what it changed
  float meshPointSize = 2;        // mesh.point_size: a glTF point's disc, pixels across
  int sdfMaxSteps = 128;          // sdf.max_steps: primary-ray step cap
  std::string sdfMethod = "enhanced";  // sdf.method: enhanced (Keinert 2014) | plain (Hart 1996, the baseline)
  float sdfRelaxation = 1.6f;     // sdf.relaxation: over-relaxation omega of the enhanced method
  float sdfEpsilonScale = 0.5f;   // sdf.epsilon_scale: hit epsilon in pixel footprints
  float sdfFar = 0;               // sdf.far: march limit in metres (0 = camera far)
  bool sdfRasterBound = true;     // sdf.raster_bound: the march stops at the mesh depth
  std::string sdfCulling = "auto";  // sdf.culling: auto | grid (per-cell candidates) | all (baseline) | off (inlined)
  std::string lighting = "ggx";   // lighting.model: ggx | phong
  float ambient = 0.25f;          // lighting.ambient: sky light scale
  bool lightingTiles = true;      // lighting.tiles: the lighting's tiles drawn with only what their rays need
  bool shadows = true;            // shadow.enabled
  int shadowMaxSteps = 64;        // shadow.max_steps
  float shadowSoftness = 16;      // shadow.softness: penumbra factor k (larger = sharper)
  std::string ao = "normal";      // ao.mode: off | fast (step count) | normal (marched along the normal)
  int aoSamples = 5;              // ao.samples
  float aoDistance = 0.5f;        // ao.distance: metres
  bool reflections = true;        // reflection.enabled
  int reflectionMaxSteps = 64;    // reflection.max_steps
  float reflectionBlur = 6;       // reflection.blur: blur radius in pixels at roughness 1
  float reflectionMaxRoughness = 0;  // reflection.max_roughness: rougher surfaces see the sky, no ray (0 = the quality's)
  int reflectionMeshSteps = 0;  // reflection.mesh_steps: a reflection ray's step cap in a mesh's field (0 = the quality's)
  float exposure = 1;             // tonemap.exposure
  bool meshFields = true;         // mesh.distance_fields: shadow, AO and reflection rays see the meshes
  int meshFieldResolution = 64;   // mesh.field_resolution: voxels along a mesh's longest side
  std::string meshLightMap = "auto";  // mesh.light_map: auto | on | off (auto: on in interactive)
  int cloudSteps = 0;             // clouds.steps: march steps of a ray across its chord of a cloud's box (0 = the quality's)
  float cloudMinTransmittance = 1e-3f;  // clouds.min_transmittance: a cloud ray stops where it sees through less
  int cloudLightSteps = 6;        // clouds.light_steps: steps of each sample's march toward a light
  float cloudScale = 0;           // clouds.scale: the clouds' rays' scale (0 = the quality's)
  std::string cloudLayout = "bricks";   // clouds.layout: bricks | nanovdb
  std::string cloudLightMap = "auto";  // clouds.light_map: auto | on | off (auto: on in interactive)
  std::string cloudSkyMap = "auto";  // clouds.sky_map: auto | on | off (auto: on in interactive)
  int cloudLightMapVoxels = 1;    // clouds.light_map_voxels: the light map's lattice spacing in voxels
  bool cloudSkipEmpty = true;     // clouds.skip_empty: cross empty cells at once (off: a dense march, the baseline)
  std::string debugDefine;        // debug.define: a name #defined in the scene's generated shaders (empty: none)
};

// What the parts of the configuration come to: the march and lighting run on one output pixel in
// stride x stride per frame, at a phase that cycles when temporal reuse is on.
struct Sampling {
  int stride = 1;
  bool temporal = false;
  bool conePrepass = false;  // primary rays start where a cone per tile found no surface
  int cloudStride = 1;         // output pixels per cloud ray along each axis (1: every pixel's own)
  int cloudSteps = 64;         // steps of a ray across its chord of a cloud's box
  bool cloudLightMap = false;  // clouds read their light maps instead of marching toward each sun
  bool cloudSkyMap = false;    // reflection rays read the clouds' sky map instead of marching them
  bool meshLightMap = false;   // shadow rays read each mesh instance's light maps instead of marching its field
  float reflectionMaxRoughness = 1;  // the roughest surface a reflection ray is marched from
  int reflectionMeshSteps = 0;       // a reflection ray's step cap in a mesh's field (0: reflection.max_steps)
  bool reference() const { return stride == 1; }
};
Sampling samplingOf(const RenderSettings& settings);
// The reference configuration of these settings: every ray for every pixel at full resolution.
inline void makeReference(RenderSettings& s) {
  s.quality = "reference";
  s.renderScale = 1;
  s.cloudScale = 1;
}
// The command's default configuration, unless the scene or --set chose one.
inline void defaultQuality(RenderSettings& s, const char* quality) {
  if (s.quality.empty()) s.quality = quality;
}

struct SettingInfo {
  const char* key;
  const char* kind;  // "int", "float", "bool", "name" (a preprocessor name, or empty), or "a|b|c" for a choice
  const char* help;
};
const std::vector<SettingInfo>& settingsTable();

// Sets one setting from its text form; the error says what is expected.
Status setSetting(RenderSettings& settings, const std::string& key, const std::string& value);
std::string getSetting(const RenderSettings& settings, const std::string& key);

}  // namespace hybrid
