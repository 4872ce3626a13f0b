#pragma once
// The scene key "animate" (scene/sdf_node.h's NodeAnimation) at a time: moving platforms.
#include <glm/glm.hpp>

#include "scene/scene.h"

namespace hybrid {

// The node's transform at time t (seconds), from its scene-file values.
glm::dvec3 animatedPosition(const SdfNode& node, double t);
glm::vec3 animatedRotationDeg(const SdfNode& node, double t);

// Writes every animated node's transform at time t into `scene`, from `base` (the same tree as
// loaded). Only values change, so the renderer uploads them without a new shader.
void animateScene(Scene& scene, const Scene& base, double t);

// A node's transform at time t (rotation, uniform scale, translation): world-from-local for a
// top-level node, parent-from-local for one below.
glm::dmat4 rootTransform(const SdfNode& node, double t);

bool nodeAnimates(const SdfNode& node);  // it or a node below it
bool sceneAnimates(const Scene& scene);

}  // namespace hybrid
