#include "scene/settings.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <variant>

namespace hybrid {

namespace {

using Member = std::variant<int RenderSettings::*, float RenderSettings::*, bool RenderSettings::*,
                            std::string RenderSettings::*>;
struct Entry {
  SettingInfo info;
  Member member;
  double min, max;  // numeric range
  std::vector<double> only = {};  // when not empty: the values allowed
};

const std::vector<Entry>& entries() {
  using R = RenderSettings;
  static const std::vector<Entry> table = {
      {{"quality", "reference|interactive",
        "reference: every ray for every pixel at full resolution, nothing reused; interactive: render.scale 0.5 "
        "with temporal reuse (unset: render uses reference, demo and bench interactive)"},
       &R::quality, 0, 0},
      {{"render.scale", "float",
        "scale of the SDF march and lighting rays per axis: 1, 0.5 or 0.25 of the output's pixels each frame, "
        "upsampled depth- and normal-aware (0 = the quality's: 1 reference, 0.5 interactive)"},
       &R::renderScale, 0, 1, {0, 0.25, 0.5, 1}},
      {{"temporal.reuse", "auto|on|off",
        "below render scale 1: cycle the sampled pixel and reproject the last frames' (auto = on in interactive)"},
       &R::temporal, 0, 0},
      {{"temporal.object_motion", "bool",
        "a top-level SDF node or mesh instance that moved since the last frame is reprojected through its move as "
        "well as the camera's (off: the camera's alone; history where it was is then rejected)"},
       &R::objectMotion, 0, 1},
      {{"sdf.cone_prepass", "auto|on|off",
        "a cone per 8x8 pixels marched first gives their rays a safe start (auto = on in interactive)"},
       &R::conePrepass, 0, 0},
      {{"mode", "march|splat",
        "primary visibility of the SDF layer: march (sphere tracing per pixel) or splat (points sampled on the surfaces, "
        "kept while the camera and the scene stand, splatted per pixel)"},
       &R::mode, 0, 0},
      {{"splat.budget", "int", "splat mode: the most points sampled"}, &R::splatBudget, 1024, 1 << 24},
      {{"splat.style", "disc|brush",
        "splat mode: disc (each point its cell's disc, the accurate style) or brush (painterly strokes after Dreams: "
        "oriented, jittered, longer than a cell, soft-edged by dithering, their colours varied)"},
       &R::splatStyle, 0, 0},
      {{"splat.lod", "float", "splat mode: a point's cell in pixels at its distance (1: a point per pixel)"}, &R::splatLod, 0.25, 16},
      {{"splat.keep", "bool",
        "splat mode: a camera move or an edit samples again only the cells whose decisions it changed, keeping the other "
        "points (false: every change samples afresh, the baseline)"},
       &R::splatKeep, 0, 1},
      {{"mesh.point_size", "float", "glTF point clouds (POINTS primitives): each point's disc, pixels across"}, &R::meshPointSize, 1, 5},
      {{"sdf.max_steps", "int", "primary-ray step cap"}, &R::sdfMaxSteps, 1, 4096},
      {{"sdf.method", "enhanced|plain",
        "enhanced: over-relaxed with fallback, footprint epsilon, refined; plain: fixed epsilon, unit steps"},
       &R::sdfMethod, 0, 0},
      {{"sdf.relaxation", "float", "over-relaxation factor of the enhanced method (1 = none)"}, &R::sdfRelaxation, 1, 1.95},
      {{"sdf.epsilon_scale", "float", "hit epsilon in pixel footprints"}, &R::sdfEpsilonScale, 1e-4, 100},
      {{"sdf.far", "float", "march limit in metres (0 = camera far)"}, &R::sdfFar, 0, 1e7},
      {{"sdf.raster_bound", "bool", "the SDF march stops at the mesh depth"}, &R::sdfRasterBound, 0, 1},
      {{"sdf.culling", "auto|grid|all|off",
        "grid: each step evaluates the candidates of its cell of a grid over the bounded roots; all: the same "
        "code, every root at every step (the baseline); off: every root inlined as constants; auto: grid from "
        "200 bounded roots, else off"},
       &R::sdfCulling, 0, 0},
      {{"lighting.model", "ggx|phong", "surface model"}, &R::lighting, 0, 0},
      {{"lighting.ambient", "float", "sky light scale"}, &R::ambient, 0, 100},
      {{"lighting.tiles", "bool",
        "the lighting pass's 8x8 tiles sorted first by what their rays need, each drawn with a shader that has only "
        "that: the meshes' fields where a ray can reach one, reflection rays where a surface is smooth enough to "
        "march one (false: one shader for every pixel, the baseline)"},
       &R::lightingTiles, 0, 1},
      {{"shadow.enabled", "bool", "soft shadow rays"}, &R::shadows, 0, 1},
      {{"shadow.max_steps", "int", "shadow-ray step cap"}, &R::shadowMaxSteps, 1, 4096},
      {{"shadow.softness", "float", "penumbra factor k (larger = sharper)"}, &R::shadowSoftness, 0.5, 1000},
      {{"ao.mode", "off|fast|normal", "ambient occlusion"}, &R::ao, 0, 0},
      {{"ao.samples", "int", "AO samples along the normal"}, &R::aoSamples, 1, 64},
      {{"ao.distance", "float", "AO reach in metres"}, &R::aoDistance, 1e-4, 100},
      {{"reflection.enabled", "bool", "mirror reflection rays"}, &R::reflections, 0, 1},
      {{"reflection.max_steps", "int", "reflection-ray step cap"}, &R::reflectionMaxSteps, 1, 4096},
      {{"reflection.blur", "float",
        "blur radius in pixels at roughness 1 (a marched reflection's: a surface rougher than reflection.max_roughness "
        "takes the sky unblurred)"},
       &R::reflectionBlur, 0, 64},
      {{"reflection.max_roughness", "float",
        "the roughest surface that marches a reflection ray; rougher ones take the sky along the mirror direction, "
        "occluded by AO, as a ray that leaves the scene, unblurred (0 = the quality's: 1 reference, every surface; 0.5 interactive)"},
       &R::reflectionMaxRoughness, 0, 1},
      {{"reflection.mesh_steps", "int",
        "a reflection ray's step cap inside each mesh's field (past it, the ray has missed the mesh and goes on in the "
        "map; 0 = the quality's: reflection.max_steps in reference, 24 in interactive)"},
       &R::reflectionMeshSteps, 0, 4096},
      {{"tonemap.exposure", "float", "exposure multiplier"}, &R::exposure, 1e-4, 1e4},
      {{"mesh.distance_fields", "bool",
        "bake each glTF mesh's distance field (cached on disk) so that shadow, AO and reflection rays see meshes"},
       &R::meshFields, 0, 1},
      {{"mesh.field_resolution", "int", "distance-field voxels along a mesh's longest side"},
       &R::meshFieldResolution, 8, 512},  // (512: about 8 s and 100-200 MiB a mesh; beyond, minutes)
      {{"mesh.light_map", "auto|on|off",
        "each mesh instance's soft shadow toward each light precomputed on a lattice over its field's box (the "
        "closest approach on the way to the light, rebuilt when the light or the instance moves), so a shadow ray's "
        "part in a mesh's field is one lookup, not a march; the mesh's own pixels march one step of it first (auto = "
        "on in interactive)"},
       &R::meshLightMap, 0, 0},
      {{"clouds.steps", "int",
        "march steps of a ray across its chord of a cloud volume's box, empty cells skipped (0 = the quality's: 64 "
        "reference, 32 interactive, whose steps are jittered each frame and accumulated)"},
       &R::cloudSteps, 0, 4096},
      {{"clouds.min_transmittance", "float",
        "a cloud ray stops where the transmittance in front of it falls below this: what lies behind changes the "
        "pixel by at most that fraction of its light (0: every ray to its end)"},
       &R::cloudMinTransmittance, 0, 0.1},
      {{"clouds.light_steps", "int", "steps of each cloud sample's march toward a directional light"},
       &R::cloudLightSteps, 1, 256},
      {{"clouds.scale", "float",
        "scale of the clouds' rays per axis: 1, 0.5 or 0.25 of the output's pixels, upsampled by depth (0 = the "
        "quality's: 1 reference, 0.25 interactive)"},
       &R::cloudScale, 0, 1, {0, 0.25, 0.5, 1}},
      {{"clouds.layout", "bricks|nanovdb",
        "the clouds' density on the GPU: the engine's brick volume (8^3 bricks, a cell grid with each empty cell's gap "
        "to the nearest brick) or NanoVDB's tree read through PNanoVDB (its empty nodes skipped; measured against the "
        "bricks in docs/clouds.md)"},
       &R::cloudLayout, 0, 0},
      {{"clouds.light_map", "auto|on|off",
        "each cloud's optical depth toward each sun precomputed on a lattice (rebuilt when a sun or a cloud turns), "
        "so a cloud sample's self-shadow and a surface's cloud shadow are one lookup, not a march (auto = on in "
        "interactive)"},
       &R::cloudLightMap, 0, 0},
      {{"clouds.sky_map", "auto|on|off",
        "reflection rays that leave the scene read the clouds from a map of them seen from the camera (64 x 32 over "
        "their bounds, drawn again when the camera moves or a value changes) instead of marching each cloud (auto = "
        "on in interactive)"},
       &R::cloudSkyMap, 0, 0},
      {{"clouds.light_map_voxels", "int", "the light map's lattice spacing in the grid's voxels"},
       &R::cloudLightMapVoxels, 1, 8, {1, 2, 4, 8}},
      {{"clouds.skip_empty", "bool", "cross a cloud's empty cells at once (off: a dense march, the baseline)"},
       &R::cloudSkipEmpty, 0, 1},
      {{"debug.define", "name",
        "a preprocessor name defined at the top of the shaders generated for the scene (its SDF, lighting, cone and "
        "sampler passes), for an experiment behind #ifdef: bench --set debug.define=NAME --compare debug.define= "
        "times it against the shaders without, frame by frame in one process (empty: none)"},
       &R::debugDefine, 0, 0},
  };
  return table;
}

const Entry* find(const std::string& key) {
  for (const Entry& e : entries())
    if (key == e.info.key) return &e;
  return nullptr;
}

// A preprocessor name (letters, digits and underscores, not first a digit), or none.
bool nameAllowed(const std::string& value) {
  for (size_t i = 0; i < value.size(); ++i) {
    char c = value[i];
    bool letter = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
    if (!letter && !(i > 0 && c >= '0' && c <= '9')) return false;
  }
  return value.size() <= 64;
}

bool choiceAllowed(const char* choices, const std::string& value) {
  std::string all = std::string("|") + choices + "|";
  return value.find('|') == std::string::npos && all.find("|" + value + "|") != std::string::npos;
}

}  // namespace

Sampling samplingOf(const RenderSettings& s) {
  bool interactive = s.quality == "interactive";
  float scale = s.renderScale > 0 ? s.renderScale : interactive ? 0.5f : 1.0f;
  Sampling out;
  out.stride = int(std::lround(1.0 / scale));
  out.temporal = out.stride > 1 && (s.temporal == "on" || (s.temporal == "auto" && interactive));
  // (Splat mode marches no primary ray: no start to find.)
  out.conePrepass = s.mode == "march" && (s.conePrepass == "on" || (s.conePrepass == "auto" && interactive));
  float clouds = s.cloudScale > 0 ? s.cloudScale : interactive ? 0.25f : 1.0f;
  out.cloudStride = int(std::lround(1.0 / clouds));
  out.cloudSteps = s.cloudSteps > 0 ? s.cloudSteps : interactive ? 32 : 64;
  out.cloudLightMap = s.cloudLightMap == "on" || (s.cloudLightMap == "auto" && interactive);
  out.cloudSkyMap = s.cloudSkyMap == "on" || (s.cloudSkyMap == "auto" && interactive);
  out.meshLightMap = s.meshLightMap == "on" || (s.meshLightMap == "auto" && interactive);
  out.reflectionMaxRoughness = s.reflectionMaxRoughness > 0 ? s.reflectionMaxRoughness : interactive ? 0.5f : 1.0f;
  out.reflectionMeshSteps = s.reflectionMeshSteps > 0 ? s.reflectionMeshSteps : interactive ? 24 : s.reflectionMaxSteps;
  return out;
}

const std::vector<SettingInfo>& settingsTable() {
  static const std::vector<SettingInfo> infos = [] {
    std::vector<SettingInfo> v;
    for (const Entry& e : entries()) v.push_back(e.info);
    return v;
  }();
  return infos;
}

Status setSetting(RenderSettings& s, const std::string& key, const std::string& value) {
  const Entry* e = find(key);
  if (!e) return Error{"", key, "unknown setting"};
  auto number = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", v);  // (an integer range in full: 16777216, not 1.67772e+07)
    return std::string(buf);
  };
  auto range = [&] { return " in [" + number(e->min) + ", " + number(e->max) + "]"; };
  if (auto m = std::get_if<std::string RenderSettings::*>(&e->member)) {
    if (std::strcmp(e->info.kind, "name") == 0) {
      if (!nameAllowed(value))
        return Error{"", key, "must be a preprocessor name (letters, digits and _, not first a digit; at most 64) or empty"};
    } else if (!choiceAllowed(e->info.kind, value)) {
      return Error{"", key, std::string("must be one of ") + e->info.kind};
    }
    s.*(*m) = value;
  } else if (auto m = std::get_if<bool RenderSettings::*>(&e->member)) {
    if (value == "true" || value == "1") s.*(*m) = true;
    else if (value == "false" || value == "0") s.*(*m) = false;
    else return Error{"", key, "must be true or false"};
  } else {
    char* end = nullptr;
    double v = std::strtod(value.c_str(), &end);
    bool isInt = std::holds_alternative<int RenderSettings::*>(e->member);
    if (value.empty() || *end != '\0' || !std::isfinite(v) || (isInt && v != std::floor(v)))
      return Error{"", key, std::string("must be ") + (isInt ? "an integer" : "a finite number")};
    if (v < e->min || v > e->max) return Error{"", key, "must be" + range()};
    if (!e->only.empty() && std::find(e->only.begin(), e->only.end(), v) == e->only.end()) {
      std::string list;
      for (double o : e->only) list += (list.empty() ? "" : ", ") + number(o);
      return Error{"", key, "must be one of " + list};
    }
    if (isInt) s.*std::get<int RenderSettings::*>(e->member) = int(v);
    else s.*std::get<float RenderSettings::*>(e->member) = float(v);
  }
  return std::nullopt;
}

std::string getSetting(const RenderSettings& s, const std::string& key) {
  const Entry* e = find(key);
  if (!e) return "";
  return std::visit(
      [&](auto m) -> std::string {
        using T = std::decay_t<decltype(s.*m)>;
        if constexpr (std::is_same_v<T, std::string>) return s.*m;
        else if constexpr (std::is_same_v<T, bool>) return s.*m ? "true" : "false";
        else return std::to_string(s.*m);
      },
      e->member);
}

}  // namespace hybrid
