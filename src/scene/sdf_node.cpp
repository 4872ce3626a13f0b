#include "scene/sdf_node.h"

#include <array>
#include <glm/gtc/matrix_transform.hpp>

namespace hybrid {

static constexpr std::array<std::string_view, size_t(NodeKind::count_)> kNames = {
    "sphere", "box", "round_box", "torus", "cylinder", "capsule", "cone", "plane", "ellipsoid", "octahedron",
    "mandelbulb", "sierpinski", "julia", "mesh", "custom",
    "union", "intersect", "subtract", "smooth_union", "smooth_intersect", "smooth_subtract",
    "twist", "bend", "repeat", "mirror", "elongate", "round", "onion"};

NodeClass nodeClass(NodeKind kind) {
  if (kind < NodeKind::op_union) return NodeClass::shape;
  if (kind < NodeKind::twist) return NodeClass::combine;
  return NodeClass::domain;
}

std::string_view nodeKindName(NodeKind kind) { return kNames[size_t(kind)]; }

bool nodeKindFromName(std::string_view name, NodeKind* out) {
  for (size_t i = 0; i < kNames.size(); ++i)
    if (kNames[i] == name) {
      *out = NodeKind(i);
      return true;
    }
  return false;
}

glm::mat3 rotationFromDegrees(glm::vec3 deg) {
  glm::vec3 r = glm::radians(deg);
  glm::mat4 m = glm::rotate(glm::mat4(1), r.z, {0, 0, 1}) * glm::rotate(glm::mat4(1), r.y, {0, 1, 0}) *
                glm::rotate(glm::mat4(1), r.x, {1, 0, 0});
  return glm::mat3(m);
}

glm::mat4 nodeLocalToParent(const SdfNode& node) {
  glm::mat4 m(rotationFromDegrees(node.rotationDeg) * node.scale);
  m[3] = glm::vec4(glm::vec3(node.position), 1.0f);
  return m;
}

}  // namespace hybrid
