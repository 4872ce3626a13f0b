// hybrid inspect FILE [--json]: what a scene file holds, or why it is invalid.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cctype>

#include "app/app.h"
#include "assets/gltf_import.h"
#include "assets/mesh_operands.h"
#include "assets/vdb_import.h"
#include "compile/sdf_codegen.h"
#include "scene/scene_json.h"

namespace hybrid {

static int inspectGltf(const std::string& path, bool json) {
  auto start = std::chrono::steady_clock::now();
  auto model = importGltf(path);
  double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (!model) return reportError(model.error());
  nlohmann::ordered_json j;
  j["file"] = path;
  j["nodes"] = model->nodes;
  j["materials"] = model->materials.size();
  j["textures"] = model->textures.size();
  j["images"] = model->images.size();
  j["meshes"] = nlohmann::ordered_json::array();
  size_t triangles = 0;
  for (const ModelMesh& m : model->meshes) {
    nlohmann::ordered_json mj;
    mj["name"] = m.name;
    mj["primitives"] = nlohmann::ordered_json::array();
    for (const Primitive& p : m.primitives) {
      mj["primitives"].push_back({{"mode", p.mode}, {"vertices", p.fileVertices}, {"indices", p.fileIndices}, {"material", p.material}});
      triangles += p.indices.size() / 3;
    }
    j["meshes"].push_back(mj);
  }
  j["instances"] = model->instances.size();
  j["cameras"] = model->cameras.size();
  j["triangles"] = triangles;
  j["bounds"] = {{"min", {model->boundsMin.x, model->boundsMin.y, model->boundsMin.z}},
                 {"max", {model->boundsMax.x, model->boundsMax.y, model->boundsMax.z}}};
  j["warnings"] = model->warnings;
  j["import_ms"] = ms;
  if (json) {
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    std::printf("%s: glTF with %d nodes, %zu meshes, %zu triangles, %zu materials, %zu textures (imported in %.1f ms)\n",
                path.c_str(), model->nodes, model->meshes.size(), triangles, model->materials.size(),
                model->textures.size(), ms);
    for (const std::string& w : model->warnings) std::printf("  warning: %s\n", w.c_str());
  }
  return kExitOk;
}

// The grids of a .vdb file, and the first float grid loaded: its bricks and value range.
static int inspectVdb(const std::string& path, bool json) {
  auto start = std::chrono::steady_clock::now();
  auto vdb = readVdb(path, "");
  double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (!vdb) return reportError(vdb.error());
  nlohmann::ordered_json j;
  j["file"] = path;
  j["grids"] = nlohmann::ordered_json::array();
  for (const VdbGridInfo& g : vdb->grids) {
    nlohmann::ordered_json gj;
    gj["name"] = g.name;
    gj["value_type"] = g.valueType;
    gj["class"] = g.gridClass;
    gj["voxel_size"] = {g.voxelSize.x, g.voxelSize.y, g.voxelSize.z};
    gj["linear_transform"] = g.linear;
    gj["saved_as_half"] = g.savedAsHalf;
    gj["active_voxels"] = g.activeVoxels;
    gj["index_bounds"] = {{"min", {g.indexMin.x, g.indexMin.y, g.indexMin.z}}, {"max", {g.indexMax.x, g.indexMax.y, g.indexMax.z}}};
    j["grids"].push_back(gj);
  }
  if (vdb->loaded) {
    const VdbGrid& g = *vdb->loaded;
    j["loaded"] = {{"name", g.info.name}, {"bricks", g.leaves.size()}, {"background", g.background},
                   {"min", g.minValue}, {"max", g.maxValue}};
  }
  j["read_ms"] = ms;
  if (json) {
    std::printf("%s\n", j.dump(2).c_str());
    return kExitOk;
  }
  std::printf("%s: VDB with %zu grids (read in %.1f ms)\n", path.c_str(), vdb->grids.size(), ms);
  for (const VdbGridInfo& g : vdb->grids)
    std::printf("  '%s': %s%s, %s, voxel size %g, %llu active voxels\n", g.name.c_str(), g.valueType.c_str(),
                g.savedAsHalf ? " (saved as half floats)" : "", g.gridClass.c_str(), g.voxelSize.x, (unsigned long long)g.activeVoxels);
  if (vdb->loaded)
    std::printf("  loaded '%s': %zu bricks of 8^3, values %g to %g, background %g\n", vdb->loaded->info.name.c_str(),
                vdb->loaded->leaves.size(), vdb->loaded->minValue, vdb->loaded->maxValue, vdb->loaded->background);
  return kExitOk;
}

int cmdInspect(const std::vector<std::string>& args) {
  bool json = false;
  std::string path;
  for (const std::string& a : args) {
    if (a == "--json") json = true;
    else if (a == "--settings") {
      int width = 0;  // (the longest key's, so that the columns line up)
      for (const SettingInfo& s : settingsTable()) width = std::max(width, int(std::strlen(s.key)));
      for (const SettingInfo& s : settingsTable()) std::printf("%-*s %-16s %s\n", width, s.key, s.kind, s.help);
      return kExitOk;
    } else if (!a.empty() && a[0] == '-') return usageError("unknown option " + a);
    else if (path.empty()) path = a;
    else return usageError("unexpected argument " + a);
  }
  if (path.empty()) return usageError("inspect needs a FILE");
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(c));
  if (ext == ".gltf" || ext == ".glb") return inspectGltf(path, json);
  if (ext == ".vdb") return inspectVdb(path, json);

  auto loaded = loadScene(path);
  if (!loaded) return reportError(loaded.error());
  MeshOperandCache meshShapes;  // a mesh shape's bounds come from its baked field
  auto scene = meshShapes.resolve(*loaded);
  if (!scene) return reportError(scene.error());
  auto program = buildSdfProgram(*scene);
  if (!program) return reportError(program.error());
  std::map<std::string, int> kinds;
  std::function<void(const SdfNode&)> count = [&](const SdfNode& n) {
    ++kinds[std::string(nodeKindName(n.kind))];
    for (const SdfNode& c : n.children) count(c);
  };
  for (const SdfNode& n : scene->sdf) count(n);
  GeneratedMap map = generateMap(*program);

  nlohmann::json j;
  j["file"] = path;
  j["sdf_nodes"] = program->nodes.size();
  j["node_kinds"] = kinds;
  j["materials"] = scene->materials.size();
  j["lights"] = scene->lights.size();
  j["meshes"] = scene->meshes.size();
  j["volumes"] = scene->volumes.size();
  j["parameter_vec4s"] = program->params.size();
  j["generated_glsl_lines"] = std::count(map.glsl.begin(), map.glsl.end(), '\n');
  if (json) {
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    std::printf("%s: scene with %zu SDF nodes, %zu materials, %zu lights, %zu meshes, %zu volumes\n", path.c_str(),
                program->nodes.size(), scene->materials.size(), scene->lights.size(), scene->meshes.size(),
                scene->volumes.size());
    for (auto& [k, n] : kinds) std::printf("  %-16s %d\n", k.c_str(), n);
  }
  return kExitOk;
}

}  // namespace hybrid
