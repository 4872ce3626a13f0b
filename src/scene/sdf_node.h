#pragma once
// The SDF tree: plain data, shared by the JSON loader, the CPU evaluator and the code generator.
#include <glm/glm.hpp>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace hybrid {

enum class NodeKind {
  // shapes
  sphere, box, round_box, torus, cylinder, capsule, cone, plane, ellipsoid, octahedron,
  mandelbulb, sierpinski, julia, mesh, custom,
  // operators (children >= 1)
  op_union, op_intersect, op_subtract, smooth_union, smooth_intersect, smooth_subtract,
  // domain operators (exactly one child)
  twist, bend, repeat, mirror, elongate, round, onion,
  count_
};

enum class NodeClass { shape, combine, domain };
NodeClass nodeClass(NodeKind kind);
std::string_view nodeKindName(NodeKind kind);  // the JSON name ("union", "sphere", ...)
bool nodeKindFromName(std::string_view name, NodeKind* out);

// Parameters of each kind, packed into two vec4s (the layout the GPU sees):
//   sphere: a.x radius            box: a.xyz half_size         round_box: a.xyz half_size, a.w radius
//   torus: a.x major, a.y minor   cylinder: a.x radius, a.y half_height
//   capsule: a.xyz a, b.xyz b, b.w radius                      cone: a.x radius, a.y half_height
//   plane: a.xyz unit normal, a.w offset                        ellipsoid: a.xyz radii
//   octahedron: a.x radius        mandelbulb: a.x power          sierpinski: a.x factor
//   julia: a = c (quaternion)     smooth_*: a.x radius           twist/bend: a.x rate (rad/m)
//   repeat: a.xyz period (0 = not on that axis), b.xyz count (0 = unbounded)
//   mirror: a.xyz 1 where mirrored                               elongate: a.xyz h
//   round: a.x radius             onion: a.x thickness
// Iteration counts are structural (baked into the generated code), so they live apart.
struct BrickVolume;  // compile/brick_volume.h

// Simple motion for a game's moving platforms (the node key "animate"): at time t the node's
// rotation is rotation_deg + spin * t, and it travels from its position to position + offset and
// back once a period, starting and turning at rest: position + offset * (1 - cos(2 pi t / period)) / 2.
// The renderer draws the node where the scene says; the game writes the animated transform each
// frame (src/game/animation.h).
struct NodeAnimation {
  glm::vec3 spinDegPerS{0.0f};
  glm::vec3 offset{0.0f};
  float periodS = 0;  // 0: no oscillation
  bool any() const { return spinDegPerS != glm::vec3(0) || (periodS > 0 && offset != glm::vec3(0)); }
};

struct SdfNode {
  NodeKind kind = NodeKind::sphere;
  glm::dvec3 position{0.0};     // double: see Camera
  glm::vec3 rotationDeg{0.0f};  // R = Rz * Ry * Rx
  float scale = 1.0f;
  int material = -1;  // index into Scene::materials; -1 = inherit from the parent
  glm::vec4 a{0.0f}, b{0.0f};
  int iterations = 0;   // fractals
  std::string source;   // custom: GLSL body of `float f(vec3 p)`, p in the node's local space
  std::string file;     // mesh
  // mesh: the file's baked distance field, filled in by the renderer before it builds the program
  // (render/mesh_operands.h); not part of the scene file.
  std::shared_ptr<const BrickVolume> meshField;
  NodeAnimation animation;
  // Moved every frame (the game's marble, an animated platform): not part of the scene file. A
  // top-level node with a dynamic node in its subtree keeps its values in the uniform buffer even
  // in the baked variant, so moving it needs no new shader (sdf_program.h's dynamicSlots): a
  // dynamic top-level node its transform only (it moves as a whole, its shape stays), one with a
  // dynamic node below it every value.
  bool dynamic = false;
  // Only its material changes from frame to frame (a checkpoint turning when passed): a top-level
  // node's material slots stay in the uniform buffer, its shape and transform are baked (every
  // value of a dynamic node read from the buffer made the course's frame 1.1 ms dearer on llvmpipe:
  // LLVM folds what it can see).
  bool dynamicMaterial = false;
  std::string name;     // what the editor's tree calls it (the key "name"; "" = its kind)
  std::string path;     // JSON pointer of the node, for error messages
  std::vector<SdfNode> children;
};

// World-from-local as a matrix (rotation and uniform scale, then translation).
glm::mat4 nodeLocalToParent(const SdfNode& node);
glm::mat3 rotationFromDegrees(glm::vec3 deg);

}  // namespace hybrid
