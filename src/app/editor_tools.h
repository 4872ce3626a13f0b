#pragma once
// The editor's viewport tools on the CPU: which node a click hits (a ray through the CPU evaluator,
// the program the GPU draws), and how far a gizmo drag moves a node along an axis.
#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <vector>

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

// A drag of a plane handle (the plane through `origin` with unit normal `normal`): the world move
// between the points of the plane under the two mouse positions (zero where a ray misses it).
glm::dvec3 planeDragDelta(const Camera& camera, int w, int h, glm::dvec3 origin, glm::dvec3 normal, glm::dvec2 from,
                          glm::dvec2 to);

// A rotation drag about `axis` (unit, world): the angle the mouse swept around the origin's point
// on screen, in radians, signed so that it turns the way the mouse went as seen from the camera.
double rotationDragAngle(const Camera& camera, int w, int h, glm::dvec3 origin, glm::dvec3 axis, glm::dvec2 from,
                         glm::dvec2 to);
// A rotation ring about `axis` (unit, world) of `radius` around `origin`, as the view shows it:
// `segments` + 1 points (the first repeated last); points behind the eye are left out.
std::vector<glm::dvec2> ringOutline(const Camera& camera, int w, int h, glm::dvec3 origin, glm::dvec3 axis, double radius,
                                    int segments = 64);
// How far (pixels) `pixel` is from that outline (infinite when none of it is in front of the eye).
double ringDistancePixels(const Camera& camera, int w, int h, glm::dvec3 origin, glm::dvec3 axis, double radius,
                          glm::dvec2 pixel);
// A drag of a rotation ring: the angle (radians, right-handed about `axis`) between the points of
// the ring's plane under the two mouse positions, so the ring's point under the cursor stays under
// it. Where the plane is nearly edge-on to a ray (within about 10 degrees), the screen sweep of
// rotationDragAngle instead.
double ringDragAngle(const Camera& camera, int w, int h, glm::dvec3 origin, glm::dvec3 axis, glm::dvec2 from,
                     glm::dvec2 to);
// A scale drag: how much farther from the origin's point the mouse is (to over from).
double scaleDragFactor(const Camera& camera, int w, int h, glm::dvec3 origin, glm::dvec2 from, glm::dvec2 to);

// The node's rotation_deg after turning it by `radians` about a world axis (its parents' rotations
// taken into account): R' = P^-1 * Rot(axis) * P * R, written back as the scene's Rz * Ry * Rx.
glm::vec3 rotatedDegrees(const Scene& scene, const NodePath& path, glm::dvec3 worldAxis, double radians, glm::vec3 startDeg);
// Rz * Ry * Rx angles (degrees, each in (-180, 180]) of a rotation matrix.
glm::dvec3 eulerDegreesOf(const glm::dmat3& r);

// The node's own axes in the world (unit columns: its parents' rotations and its own), the
// gizmo's local frame; through a domain operator, that operator's axes.
glm::dmat3 nodeWorldAxes(const Scene& scene, const NodePath& path);

// A move in the world of the node at `path` as a change of its position (in its parent's space).
glm::dvec3 worldDeltaInParent(const Scene& scene, const NodePath& path, glm::dvec3 worldDelta);

// A top-level node's position in the world; a nested node's origin in the world (its parents'
// transforms applied; through a domain operator: that operator's origin).
glm::dvec3 nodeWorldOrigin(const Scene& scene, const NodePath& path);

// A custom function's compile error as the renderer reports it ("FILE: /sdf/2/glsl: line 3: what"),
// when it is the node at `nodePath`'s: its line in the node's own source (from 1) and what is wrong.
struct SourceError {
  int line = 0;
  std::string message;
};
std::optional<SourceError> customSourceError(const std::string& error, const std::string& nodePath);

}  // namespace hybrid
