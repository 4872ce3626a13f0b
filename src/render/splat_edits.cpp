#include "render/splat_edits.h"

#include <algorithm>
#include <cstdio>

namespace hybrid {

SplatSource splatSource(const SdfProgram& program, const GeneratedMap& map, const RenderSettings& settings) {
  // (The live map's code: a baked shader's values are constants, the same map.)
  SplatSource s;
  s.key = map.glsl;
  for (int node : map.customNodes) s.key += program.nodes[size_t(node)].source->source;
  for (const SettingInfo& info : settingsTable()) {
    s.key += '\n';
    s.key += getSetting(settings, info.key);
  }
  char text[64];
  for (const auto& field : program.meshFields) {
    std::snprintf(text, sizeof text, "\nfield %p", static_cast<const void*>(field.get()));
    s.key += text;
  }
  // A top-level node's subtree is the nodes from it to the next top-level one (parents first).
  for (size_t k = 0; k < program.roots.size(); ++k) {
    int end = k + 1 < program.roots.size() ? program.roots[k + 1] : int(program.nodes.size());
    std::vector<glm::vec4> values;
    for (int n = program.roots[k]; n < end; ++n) {
      const ParamSlots& slots = program.nodes[size_t(n)].slots;
      for (int i = slots.base; i < slots.base + 4; ++i) values.push_back(program.params[size_t(i)]);
      for (int i : {slots.a, slots.b, slots.c})
        if (i >= 0) values.push_back(program.params[size_t(i)]);
    }
    s.rootValues.push_back(std::move(values));
    s.rootBounds.push_back(program.bounds[size_t(program.roots[k])]);
  }
  return s;
}

SplatEdit splatEdit(const SplatSource& before, const SplatSource& after) {
  SplatEdit edit;
  if (before.key != after.key || before.rootValues.size() != after.rootValues.size()) {
    edit.fresh = true;
    return edit;
  }
  auto box = [](const Bound& a, const Bound& b) {
    return SplatDirtyBox{glm::min(a.centre - a.radius, b.centre - b.radius), glm::max(a.centre + a.radius, b.centre + b.radius)};
  };
  for (size_t k = 0; k < after.rootValues.size(); ++k) {
    if (before.rootValues[k] == after.rootValues[k]) continue;
    const Bound &was = before.rootBounds[k], &is = after.rootBounds[k];
    if (!was.finite() || !is.finite()) {  // (a plane, a repeat: it reaches every cell)
      edit = {true, {}};
      return edit;
    }
    edit.boxes.push_back(box(was, is));
  }
  return edit;
}

}  // namespace hybrid
