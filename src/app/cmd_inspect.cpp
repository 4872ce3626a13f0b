// hybrid inspect FILE [--json]: what a scene file holds, or why it is invalid.
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>

#include "app/app.h"
#include "compile/sdf_codegen.h"
#include "scene/scene_json.h"

namespace hybrid {

int cmdInspect(const std::vector<std::string>& args) {
  bool json = false;
  std::string path;
  for (const std::string& a : args) {
    if (a == "--json") json = true;
    else if (a == "--settings") {
      for (const SettingInfo& s : settingsTable()) std::printf("%-22s %-16s %s\n", s.key, s.kind, s.help);
      return kExitOk;
    } else if (!a.empty() && a[0] == '-') return usageError("unknown option " + a);
    else if (path.empty()) path = a;
    else return usageError("unexpected argument " + a);
  }
  if (path.empty()) return usageError("inspect needs a FILE");
  std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".gltf" || ext == ".glb" || ext == ".vdb")
    return reportError(Error{path, "", "inspecting " + ext + " files needs the glTF/VDB importers, not built yet"});

  auto scene = loadScene(path);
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
