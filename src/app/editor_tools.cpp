#include "app/editor_tools.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string_view>
#include <glm/gtc/matrix_transform.hpp>

#include "compile/sdf_eval.h"
#include "scene/camera.h"

namespace hybrid {

Ray viewRay(const Camera& camera, int w, int h, glm::dvec2 pixel) {
  CameraBasis b = cameraBasis(camera, w, h);
  double x = (2 * pixel.x / w - 1) * b.tanHalfFov * b.aspect, y = (1 - 2 * pixel.y / h) * b.tanHalfFov;
  return {b.position, glm::normalize(b.forward + b.right * x + b.up * y)};
}

glm::dvec2 projectToView(const Camera& camera, int w, int h, glm::dvec3 point, double* depth) {
  CameraBasis b = cameraBasis(camera, w, h);
  glm::dvec3 v = point - b.position;
  double z = glm::dot(v, b.forward);
  if (depth) *depth = z;
  double x = glm::dot(v, b.right) / (z * b.tanHalfFov * b.aspect), y = glm::dot(v, b.up) / (z * b.tanHalfFov);
  return {(x + 1) * 0.5 * w, (1 - y) * 0.5 * h};
}

static std::optional<NodePath> pathOf(const std::vector<SdfNode>& nodes, const SdfNode* target, NodePath prefix) {
  for (size_t i = 0; i < nodes.size(); ++i) {
    NodePath p = prefix;
    p.push_back(int(i));
    if (&nodes[i] == target) return p;
    if (auto inner = pathOf(nodes[i].children, target, p)) return inner;
  }
  return std::nullopt;
}

std::optional<NodePath> pickNode(const Scene& scene, int w, int h, glm::dvec2 pixel) {
  auto program = buildSdfProgram(scene);
  if (!program || program->roots.empty()) return std::nullopt;
  SdfEvaluator eval(*program);
  if (!eval.supported()) return std::nullopt;
  Ray ray = viewRay(scene.camera, w, h, pixel);
  TraceParams params;
  params.maxSteps = 512;
  params.tMax = scene.camera.far;
  TraceResult hit = sphereTrace(eval, ray.origin, ray.direction, params);
  if (!hit.hit) return std::nullopt;
  glm::dvec3 p = ray.origin + ray.direction * hit.t - program->origin;
  int best = -1;
  double nearest = 1e30;
  for (int r : program->roots) {
    double d = std::fabs(eval.nodeDistance(r, p));
    if (d < nearest) nearest = d, best = r;
  }
  // Down through combining operators to the child nearest the surface there.
  for (;;) {
    const FlatNode& n = program->nodes[best];
    if (nodeClass(n.kind) != NodeClass::combine || n.children.empty()) break;
    glm::dvec3 q = eval.localPoint(best, p);
    int child = -1;
    nearest = 1e30;
    for (int c : n.children) {
      double d = std::fabs(eval.nodeDistance(c, q));
      if (d < nearest) nearest = d, child = c;
    }
    best = child, p = q;
  }
  return pathOf(scene.sdf, program->nodes[best].source, {});
}

double axisDragDistance(const Camera& camera, int w, int h, glm::dvec3 origin, glm::dvec3 axis, glm::dvec2 from,
                        glm::dvec2 to) {
  // The parameter along the axis line of its point nearest a ray (the two lines' common normal).
  auto along = [&](glm::dvec2 pixel) {
    Ray r = viewRay(camera, w, h, pixel);
    glm::dvec3 d = origin - r.origin;
    double a = glm::dot(axis, axis), b = glm::dot(axis, r.direction), c = glm::dot(r.direction, r.direction);
    double e = glm::dot(axis, d), f = glm::dot(r.direction, d);
    double den = a * c - b * b;
    if (std::fabs(den) < 1e-12) return 0.0;  // the axis points at the eye: no drag along it
    return (b * f - c * e) / den;
  };
  return along(to) - along(from);
}

// World-from-local of the first `depth` nodes of the path, chained; with `toDomainOp`, no further
// than the first domain operator (what lies under one has no single place in the world).
static glm::dmat4 chain(const Scene& scene, const NodePath& path, size_t depth, bool toDomainOp = false) {
  glm::dmat4 m(1.0);
  const std::vector<SdfNode>* list = &scene.sdf;
  for (size_t k = 0; k < depth && k < path.size(); ++k) {
    int i = path[k];
    if (i < 0 || i >= int(list->size())) break;
    const SdfNode& n = (*list)[i];
    m = m * glm::translate(glm::dmat4(1), n.position) * glm::dmat4(glm::dmat3(rotationFromDegrees(n.rotationDeg))) *
        glm::scale(glm::dmat4(1), glm::dvec3(n.scale));
    if (toDomainOp && nodeClass(n.kind) == NodeClass::domain) break;
    list = &n.children;
  }
  return m;
}

glm::dvec3 planeDragDelta(const Camera& camera, int w, int h, glm::dvec3 origin, glm::dvec3 normal, glm::dvec2 from,
                          glm::dvec2 to) {
  auto onPlane = [&](glm::dvec2 pixel, glm::dvec3* out) {
    Ray r = viewRay(camera, w, h, pixel);
    double den = glm::dot(r.direction, normal);
    if (std::fabs(den) < 1e-9) return false;
    double t = glm::dot(origin - r.origin, normal) / den;
    if (t <= 0) return false;
    *out = r.origin + r.direction * t;
    return true;
  };
  glm::dvec3 a, b;
  if (!onPlane(from, &a) || !onPlane(to, &b)) return glm::dvec3(0.0);
  return b - a;
}

double rotationDragAngle(const Camera& camera, int w, int h, glm::dvec3 origin, glm::dvec3 axis, glm::dvec2 from,
                         glm::dvec2 to) {
  glm::dvec2 c = projectToView(camera, w, h, origin);
  glm::dvec2 a = from - c, b = to - c;
  if (glm::length(a) < 1e-9 || glm::length(b) < 1e-9) return 0.0;
  // Screen y points down: a counter-clockwise sweep on screen is clockwise in these numbers.
  double swept = -std::atan2(a.x * b.y - a.y * b.x, glm::dot(a, b));
  // Counter-clockwise on screen turns about the axis towards the viewer.
  return glm::dot(axis, camera.position - origin) >= 0 ? swept : -swept;
}

std::vector<glm::dvec2> ringOutline(const Camera& camera, int w, int h, glm::dvec3 origin, glm::dvec3 axis, double radius,
                                    int segments) {
  // Two unit vectors spanning the ring's plane.
  glm::dvec3 u = glm::normalize(glm::cross(axis, std::fabs(axis.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0)));
  glm::dvec3 v = glm::cross(axis, u);
  std::vector<glm::dvec2> points;
  for (int i = 0; i <= segments; ++i) {
    double a = 2 * M_PI * i / segments, depth = 0;
    glm::dvec2 p = projectToView(camera, w, h, origin + radius * (std::cos(a) * u + std::sin(a) * v), &depth);
    if (depth > camera.near) points.push_back(p);
  }
  return points;
}

double ringDistancePixels(const Camera& camera, int w, int h, glm::dvec3 origin, glm::dvec3 axis, double radius,
                          glm::dvec2 pixel) {
  std::vector<glm::dvec2> ring = ringOutline(camera, w, h, origin, axis, radius);
  double nearest = ring.size() == 1 ? glm::length(ring[0] - pixel) : INFINITY;
  for (size_t i = 1; i < ring.size(); ++i) {
    glm::dvec2 a = ring[i - 1], ab = ring[i] - a;
    double t = glm::dot(ab, ab) > 0 ? std::clamp(glm::dot(pixel - a, ab) / glm::dot(ab, ab), 0.0, 1.0) : 0.0;
    nearest = std::min(nearest, glm::length(a + ab * t - pixel));
  }
  return nearest;
}

double ringDragAngle(const Camera& camera, int w, int h, glm::dvec3 origin, glm::dvec3 axis, glm::dvec2 from,
                     glm::dvec2 to) {
  auto onPlane = [&](glm::dvec2 pixel, glm::dvec3* out) {
    Ray r = viewRay(camera, w, h, pixel);
    double den = glm::dot(r.direction, axis);
    if (std::fabs(den) < 0.17) return false;  // (sin 10 degrees: edge-on, a small move of the mouse is a large turn)
    double t = glm::dot(origin - r.origin, axis) / den;
    if (t <= 0) return false;
    *out = r.origin + r.direction * t - origin;
    return glm::length(*out) > 1e-9;
  };
  glm::dvec3 a, b;
  if (!onPlane(from, &a) || !onPlane(to, &b)) return rotationDragAngle(camera, w, h, origin, axis, from, to);
  return std::atan2(glm::dot(axis, glm::cross(a, b)), glm::dot(a, b));
}

double scaleDragFactor(const Camera& camera, int w, int h, glm::dvec3 origin, glm::dvec2 from, glm::dvec2 to) {
  glm::dvec2 c = projectToView(camera, w, h, origin);
  double a = glm::length(from - c), b = glm::length(to - c);
  return a > 1e-9 ? b / a : 1.0;
}

glm::dvec3 eulerDegreesOf(const glm::dmat3& r) {
  // R = Rz(c) Ry(b) Rx(a): r[0][2] (column 0, row 2) = -sin b.
  double sb = -std::clamp(r[0][2], -1.0, 1.0), a, b = std::asin(sb), c;
  if (std::fabs(sb) < 1 - 1e-9) {
    a = std::atan2(r[1][2], r[2][2]);
    c = std::atan2(r[0][1], r[0][0]);
  } else {  // gimbal lock: the x and z turns are one; put it all in x
    a = std::atan2(-r[2][1], r[1][1]);
    c = 0;
  }
  return glm::degrees(glm::dvec3(a, b, c));
}

glm::vec3 rotatedDegrees(const Scene& scene, const NodePath& path, glm::dvec3 worldAxis, double radians, glm::vec3 startDeg) {
  glm::dmat3 parent = path.size() > 1 ? glm::dmat3(chain(scene, path, path.size() - 1)) : glm::dmat3(1.0);
  parent /= glm::length(parent[0]);  // (uniform scales: the rotation is left)
  glm::dmat3 turn(glm::rotate(glm::dmat4(1.0), radians, worldAxis));
  glm::dmat3 r = glm::transpose(parent) * turn * parent * glm::dmat3(rotationFromDegrees(startDeg));
  return glm::vec3(eulerDegreesOf(r));
}

glm::dmat3 nodeWorldAxes(const Scene& scene, const NodePath& path) {
  glm::dmat3 m(chain(scene, path, path.size(), true));
  for (int i = 0; i < 3; ++i) m[i] = glm::normalize(m[i]);
  return m;
}

glm::dvec3 worldDeltaInParent(const Scene& scene, const NodePath& path, glm::dvec3 worldDelta) {
  if (path.empty()) return worldDelta;
  return glm::inverse(glm::dmat3(chain(scene, path, path.size() - 1))) * worldDelta;
}

glm::dvec3 nodeWorldOrigin(const Scene& scene, const NodePath& path) {
  return glm::dvec3(chain(scene, path, path.size(), true)[3]);
}

std::optional<SourceError> customSourceError(const std::string& error, const std::string& nodePath) {
  if (nodePath.empty()) return std::nullopt;
  std::string marker = ": " + nodePath + "/glsl: line ";
  size_t at = error.find(marker);
  if (at == std::string::npos) return std::nullopt;
  const char* text = error.c_str() + at + marker.size();
  char* end = nullptr;
  long line = std::strtol(text, &end, 10);
  if (end == text || line < 1 || std::string_view(end).substr(0, 2) != ": ") return std::nullopt;
  return SourceError{int(line), std::string(end + 2)};
}

}  // namespace hybrid
