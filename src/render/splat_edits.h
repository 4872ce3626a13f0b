#pragma once
// Splat mode's points after an edit (issue 14): what they were sampled from, and which part of the
// scene an edit changed, so that only the cells near it are sampled again (render/splat_pass.cpp).
#include <optional>
#include <string>
#include <vector>

#include "compile/sdf_program.h"
#include "render/passes.h"
#include "scene/settings.h"

namespace hybrid {

struct SplatSource {
  // What any change of samples afresh: the map's code and custom functions, every setting, the mesh
  // operands' fields. (And the root cell, which the frame compares when it samples.)
  std::string key;
  std::vector<std::vector<glm::vec4>> rootValues;  // per top-level node, its subtree's parameters
  std::vector<Bound> rootBounds;                   // per top-level node
};
SplatSource splatSource(const SdfProgram& program, const GeneratedMap& map, const RenderSettings& settings);

// What the points need after `after` replaced `before`: nothing; sampling afresh (another key or
// another number of top-level nodes, an unbounded node changed); or sampling the boxes around the
// changed top-level nodes' bounds, before and after, one a node. (A material's values are read
// when shading: only a node's own change of material moves its points' material.)
struct SplatEdit {
  bool fresh = false;
  std::vector<SplatDirtyBox> boxes;
};
SplatEdit splatEdit(const SplatSource& before, const SplatSource& after);

}  // namespace hybrid
