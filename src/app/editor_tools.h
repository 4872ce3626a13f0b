#pragma once
// The editor's viewport tools on the CPU: which node a click hits (a ray through the CPU evaluator,
// the program the GPU draws), and how far a gizmo drag moves a node along an axis.
#include <glm/glm.hpp>
#include <optional>

#include "app/scene_editor.h"
#include "scene/scene.h"

namespace hybrid {

// The ray through window point (x, y) (pixels from the top left, continuous) of a w x h view.
struct Ray {
  glm::dvec3 origin, direction;  // direction normalised
};
Ray viewRay(const Camera& camera, int w, int h, glm::dvec2 pixel);
// Where a world point appears in the view (pixels), and its view depth (< 0: behind the camera).
glm::dvec2 projectToView(const Camera& camera, int w, int h, glm::dvec3 point, double* depth = nullptr);

// The node under the pixel: the top-level node the ray hits first, then, through combining
// operators, the child nearest the hit (a domain operator is picked whole). Custom GLSL and mesh
// shapes are hit like the rest when the CPU evaluator has them; none: nothing hit.
std::optional<NodePath> pickNode(const Scene& scene, int w, int h, glm::dvec2 pixel);

// A drag of the gizmo's axis handle from `from` to `to` (pixels): the distance along `axis` (unit,
// world) from `origin` between the points of the axis nearest the two mouse rays, so the point
// under the cursor stays under it.
double axisDragDistance(const Camera& camera, int w, int h, glm::dvec3 origin, glm::dvec3 axis, glm::dvec2 from,
                        glm::dvec2 to);

// A move in the world of the node at `path` as a change of its position (in its parent's space).
glm::dvec3 worldDeltaInParent(const Scene& scene, const NodePath& path, glm::dvec3 worldDelta);

// A top-level node's position in the world; a nested node's origin in the world (its parents'
// transforms applied; through a domain operator: that operator's origin).
glm::dvec3 nodeWorldOrigin(const Scene& scene, const NodePath& path);

}  // namespace hybrid
