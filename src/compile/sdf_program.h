#pragma once
// The SDF tree flattened for the GPU and the CPU evaluator alike: every node's parameters live at a
// fixed offset of one vec4 array (the scene-parameter uniform buffer), so a change of values is a
// buffer update; only a change of structure (the generated code's text) needs a new shader.
#include <glm/glm.hpp>
#include <memory>
#include <string>
#include <vector>

#include "compile/brick_volume.h"
#include "core/error.h"
#include "scene/scene.h"

namespace hybrid {

// Per node, slots [base, base+4): world-from-parent transform rows (3) and
// S = (scale, inverse Lipschitz bound, material, twist/bend: radius about the axis that holds the
// child); then the kind's extras:
// A (params a), B (params b), C (op-space bound: centre xyz, radius w) as nodeExtraSlots says.
struct ParamSlots {
  int base = 0;
  int a = -1, b = -1, c = -1;
};

struct Bound {  // a bounding sphere in the node's parent space; radius < 0 means unbounded
  glm::vec3 centre{0};
  float radius = -1;
  bool finite() const { return radius >= 0; }
};
Bound enclose(const Bound& a, const Bound& b);  // the sphere holding both (unbounded if either is)

enum class RepeatMode { own_cell, neighbours };

// How much of its transform a node's code applies: translation only (no rotation, unit scale), a
// rigid motion, or one with scale. Structure, like the node kinds: moving a node keeps its class;
// the first rotation or scale of it compiles a new shader (values stay in P[] either way).
enum class XformClass { translate, rigid, general };

struct FlatNode {
  NodeKind kind;
  std::vector<int> children;
  ParamSlots slots;
  int material = 0;  // effective material (shapes)
  int iterations = 0;
  RepeatMode repeatMode = RepeatMode::own_cell;
  XformClass xform = XformClass::general;
  const SdfNode* source = nullptr;  // the scene node (path, GLSL source)
};

struct SdfProgram {
  std::vector<FlatNode> nodes;    // parents before children
  std::vector<int> roots;         // the top-level union
  std::vector<glm::vec4> params;  // the uniform buffer contents
  std::vector<Bound> bounds;      // per node, in its parent space
  // params[materialBase + 3i ...]: material i (color, metallic), (emissive, roughness), (transmission, ior, 0, 0)
  int materialBase = 0;
  int materialCount = 0;
  // The mesh operands' fields, in order of their nodes (FlatNode::iterations holds the index).
  std::vector<std::shared_ptr<const BrickVolume>> meshFields;
  // What the top-level nodes' positions are relative to (world coordinates, double precision).
  glm::dvec3 origin{0.0};
  // Per parameter slot: 1 for the slots of a top-level node whose subtree holds a dynamic node
  // (SdfNode::dynamic). The generated code reads them as PD[], which stays the uniform buffer in
  // the baked variant while P[] becomes constants.
  std::vector<uint8_t> dynamicSlots;
  bool dynamic(int slot) const { return slot < int(dynamicSlots.size()) && dynamicSlots[slot]; }
  bool anyDynamic() const;
  // The parameters with the dynamic slots zeroed: what the baked variant's constants hold.
  std::vector<glm::vec4> staticParams() const;
};

// Flattens the scene's SDF tree and computes parameters, bounds and Lipschitz factors. Errors name
// the node (a twist of an unbounded child, a repeat whose child overlaps beyond its neighbours...).
// Top-level positions are taken relative to `origin` (in double precision, before they become
// floats): the GPU's programs use renderOrigin(camera); a CPU evaluator (collision, picking far
// away) is as precise as the GPU near the origin it was built for.
Expected<SdfProgram> buildSdfProgram(const Scene& scene, glm::dvec3 origin = glm::dvec3(0));

// Building is cheap (microseconds for hundreds of nodes): callers rebuild on every edit and compare
// the generated code to decide whether a new shader is needed.

// Where a ray can meet the program's surfaces, so that it ends where the scene does: a sphere that
// holds every bounded top-level node, and the top-level planes (dot(p, n) - w = 0). None when a
// top-level node is unbounded and not a plane (a repeat, a custom function), or for more planes
// than kMaxPlanes. In the program's coordinates (relative to its origin).
struct SceneExtent {
  static constexpr int kMaxPlanes = 2;
  bool bounded = false;
  glm::vec4 sphere{0.0f};               // centre, radius (0: no bounded node)
  glm::vec4 planes[kMaxPlanes] = {};    // unit normal, offset; a zero normal: none
};
SceneExtent sceneExtent(const SdfProgram& program);

}  // namespace hybrid
