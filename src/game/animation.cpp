#include "game/animation.h"

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

namespace hybrid {

glm::dvec3 animatedPosition(const SdfNode& node, double t) {
  const NodeAnimation& a = node.animation;
  if (a.periodS <= 0) return node.position;
  return node.position + glm::dvec3(a.offset) * (0.5 - 0.5 * std::cos(2 * M_PI * t / a.periodS));
}

glm::vec3 animatedRotationDeg(const SdfNode& node, double t) {
  // Wrapped to a turn: a long run keeps the float's precision.
  glm::dvec3 deg = glm::dvec3(node.rotationDeg) + glm::dvec3(node.animation.spinDegPerS) * t;
  for (int i = 0; i < 3; ++i) deg[i] = std::fmod(deg[i], 360.0);
  return glm::vec3(deg);
}

static void animateNode(SdfNode& node, const SdfNode& base, double t) {
  if (base.animation.any()) {
    node.position = animatedPosition(base, t);
    node.rotationDeg = animatedRotationDeg(base, t);
  }
  for (size_t i = 0; i < node.children.size() && i < base.children.size(); ++i)
    animateNode(node.children[i], base.children[i], t);
}

void animateScene(Scene& scene, const Scene& base, double t) {
  for (size_t i = 0; i < scene.sdf.size() && i < base.sdf.size(); ++i) animateNode(scene.sdf[i], base.sdf[i], t);
}

glm::dmat4 rootTransform(const SdfNode& node, double t) {
  glm::dmat4 m = glm::translate(glm::dmat4(1), animatedPosition(node, t));
  return m * glm::dmat4(glm::dmat3(rotationFromDegrees(animatedRotationDeg(node, t)))) *
         glm::scale(glm::dmat4(1), glm::dvec3(node.scale));
}

bool nodeAnimates(const SdfNode& n) {
  if (n.animation.any()) return true;
  for (const SdfNode& c : n.children)
    if (nodeAnimates(c)) return true;
  return false;
}

bool sceneAnimates(const Scene& scene) {
  for (const SdfNode& n : scene.sdf)
    if (nodeAnimates(n)) return true;
  return false;
}

}  // namespace hybrid
