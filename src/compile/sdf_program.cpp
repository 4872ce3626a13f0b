#include "compile/sdf_program.h"

#include <algorithm>
#include <cmath>
#include <functional>

namespace hybrid {

Bound enclose(const Bound& a, const Bound& b) {
  if (!a.finite() || !b.finite()) return {};
  glm::vec3 d = b.centre - a.centre;
  float dist = glm::length(d);
  if (dist + b.radius <= a.radius) return a;
  if (dist + a.radius <= b.radius) return b;
  float r = 0.5f * (dist + a.radius + b.radius);
  return {a.centre + d * ((r - a.radius) / std::max(dist, 1e-30f)), r};
}

namespace {

bool usesA(NodeKind k) {
  return k != NodeKind::op_union && k != NodeKind::op_intersect && k != NodeKind::op_subtract;
}
bool usesB(NodeKind k) { return k == NodeKind::capsule || k == NodeKind::repeat || k == NodeKind::custom; }
bool usesC(NodeKind k) { return k == NodeKind::twist || k == NodeKind::bend || k == NodeKind::repeat; }

Bound grow(Bound b, float by) {
  if (b.finite()) b.radius += by;
  return b;
}

// Bounding sphere of a shape in its own local space.
Bound shapeBound(const SdfNode& n) {
  switch (n.kind) {
    case NodeKind::sphere: case NodeKind::octahedron: return {{0, 0, 0}, n.a.x};
    case NodeKind::box: case NodeKind::round_box: return {{0, 0, 0}, glm::length(glm::vec3(n.a))};
    case NodeKind::torus: return {{0, 0, 0}, n.a.x + n.a.y};
    case NodeKind::cylinder: case NodeKind::cone: return {{0, 0, 0}, std::hypot(n.a.x, n.a.y)};
    case NodeKind::capsule:
      return {0.5f * (glm::vec3(n.a) + glm::vec3(n.b)), 0.5f * glm::length(glm::vec3(n.b - n.a)) + n.b.w};
    case NodeKind::ellipsoid: return {{0, 0, 0}, std::max({n.a.x, n.a.y, n.a.z})};
    case NodeKind::mandelbulb: return {{0, 0, 0}, n.a.x >= 8 ? 1.25f : 2.0f};
    case NodeKind::sierpinski: return {{0, 0, 0}, std::sqrt(3.0f)};
    case NodeKind::julia: return {{0, 0, 0}, 2.0f};
    case NodeKind::custom: return n.b.w > 0 ? Bound{{0, 0, 0}, n.b.w} : Bound{};
    case NodeKind::mesh: {  // the field's box (the surface is inside it)
      if (!n.meshField || n.meshField->cellBrick.empty()) return {};
      glm::vec3 lo = n.meshField->boxMin(), hi = n.meshField->boxMax();
      return {0.5f * (lo + hi), 0.5f * glm::length(hi - lo)};
    }
    default: return {};  // plane
  }
}

struct Builder {
  const Scene& scene;
  SdfProgram& prog;
  std::optional<Error> error;

  int alloc(int count) {
    int base = int(prog.params.size());
    prog.params.resize(prog.params.size() + count, glm::vec4(0));
    return base;
  }

  void failAt(const SdfNode& n, const std::string& what) {
    if (!error) error = Error{scene.path, n.path, what};
  }

  // Whether the node only combines its children's distances at the same point (CSG, round,
  // onion): its local space may then be shifted without changing what it evaluates.
  static bool translationInvariant(NodeKind k) {
    return nodeClass(k) == NodeClass::combine || k == NodeKind::round || k == NodeKind::onion;
  }

  // Whether a node's surface reaches infinitely far (a plane, a repeat without a count on an axis),
  // as localBound will find; such a node has no centre to shift a group to.
  static bool unbounded(const SdfNode& n) {
    auto isUnbounded = [](const SdfNode& c) { return unbounded(c); };
    const auto& kids = n.children;
    switch (n.kind) {
      case NodeKind::plane: return true;
      case NodeKind::custom: return n.b.w <= 0;
      case NodeKind::repeat:
        for (int i = 0; i < 3; ++i)
          if (n.a[i] > 0 && n.b[i] <= 0) return true;
        break;
      case NodeKind::op_union: case NodeKind::smooth_union: return std::any_of(kids.begin(), kids.end(), isUnbounded);
      case NodeKind::op_intersect: case NodeKind::smooth_intersect:
        return std::all_of(kids.begin(), kids.end(), isUnbounded);
      default: break;  // subtract, the other operators: as their (first) child
    }
    return !kids.empty() && unbounded(kids[0]);
  }

  // Where a bounded node's shapes are, in its parent's space, in double precision: a shape's (or
  // domain operator's) position; a translation-invariant group's, moved to its children's centre.
  static glm::dvec3 subtreeCentre(const SdfNode& n) { return n.position + toParent(n, groupShift(n)); }
  static glm::dvec3 groupShift(const SdfNode& n) {  // in the node's local space
    glm::dvec3 shift(0.0);
    if (!translationInvariant(n.kind)) return shift;
    int bounded = 0;
    for (const SdfNode& c : n.children)
      if (!unbounded(c)) shift += subtreeCentre(c), ++bounded;
    return bounded ? shift / double(bounded) : shift;
  }
  static glm::dvec3 toParent(const SdfNode& n, glm::dvec3 local) {
    return glm::dmat3(rotationFromDegrees(n.rotationDeg)) * (local * double(n.scale));
  }
  static glm::dvec3 toLocal(const SdfNode& n, glm::dvec3 parent) {
    return glm::transpose(glm::dmat3(rotationFromDegrees(n.rotationDeg))) * (parent - n.position) / double(n.scale);
  }

  // Where the node's local space has its zero (its floats' reference), in that space: a group's
  // centre; for a group of unbounded children only, or a repeat along its axes without a count
  // (whose cells are all alike), the point nearest the parent space's reference `origin` (for
  // the repeat, a whole number of periods away), chosen in double precision. A repeat at the
  // world origin seen from 1,000 km away thus picks its cell near the camera, not in float.
  static glm::dvec3 localZero(const SdfNode& n, glm::dvec3 origin) {
    if (translationInvariant(n.kind) && !n.children.empty()) {
      bool anyBounded = false;
      for (const SdfNode& c : n.children) anyBounded |= !unbounded(c);
      return anyBounded ? groupShift(n) : toLocal(n, origin);
    }
    glm::dvec3 zero(0.0);
    if (n.kind == NodeKind::repeat) {
      glm::dvec3 local = toLocal(n, origin);
      for (int i = 0; i < 3; ++i)
        if (n.a[i] > 0 && n.b[i] <= 0) zero[i] = std::round(local[i] / double(n.a[i])) * double(n.a[i]);
    }
    return zero;
  }

  // Returns the node's index; computes its bound in its parent's space. `origin`: what the parent
  // space's coordinates are relative to (the render origin for top-level nodes; for a child, its
  // parent's shift), so that every float the GPU sees is small.
  int add(const SdfNode& n, int inheritedMaterial, glm::dvec3 origin = glm::dvec3(0)) {
    int index = int(prog.nodes.size());
    prog.nodes.push_back({});
    prog.bounds.push_back({});
    FlatNode fn;
    fn.kind = n.kind;
    fn.source = &n;
    fn.iterations = n.iterations;
    fn.material = n.material >= 0 ? n.material : inheritedMaterial;
    fn.xform = n.scale != 1 ? XformClass::general : n.rotationDeg != glm::vec3(0) || n.animation.spinDegPerS != glm::vec3(0) ? XformClass::rigid : XformClass::translate;
    fn.slots.base = alloc(4);
    if (usesA(n.kind)) fn.slots.a = alloc(1);
    if (usesB(n.kind)) fn.slots.b = alloc(1);
    if (usesC(n.kind)) fn.slots.c = alloc(1);
    // A group written the natural way (no position, its shapes in world coordinates far from the
    // origin) is evaluated in a local space shifted to its children's centre, in double
    // precision: its children's floats are then small, whatever their distance to the origin.
    // A repeat's children are relative to their cell's centre, whatever its zero.
    glm::dvec3 shift = localZero(n, origin);
    glm::dvec3 childOrigin = n.kind == NodeKind::repeat ? glm::dvec3(0.0) : shift;
    for (const SdfNode& c : n.children) fn.children.push_back(add(c, fn.material, childOrigin));
    if (n.kind == NodeKind::mesh) {  // which of the program's mesh fields the generated code samples
      if (!n.meshField) failAt(n, "the mesh's distance field was not baked (a program built without the renderer)");
      fn.iterations = int(prog.meshFields.size());
      prog.meshFields.push_back(n.meshField);
    }

    // Parent-from-local is T R S; the shader needs local-from-parent: S^-1 R^T (p - t). With the
    // shift s (local) and the parent's origin o: the local point less s is S^-1 R^T (p - t') for
    // p relative to o, t' = t + R S s - o, formed in double.
    glm::mat3 rot = rotationFromDegrees(n.rotationDeg);
    glm::mat3 inv = glm::transpose(rot) / n.scale;
    glm::vec3 position(n.position + toParent(n, shift) - origin);
    glm::vec3 t = -(inv * position);
    glm::vec4* P = prog.params.data();
    for (int r = 0; r < 3; ++r) P[fn.slots.base + r] = glm::vec4(inv[0][r], inv[1][r], inv[2][r], t[r]);
    float invLipschitz = 1, axisRadius = 0;
    if (fn.slots.a >= 0) P[fn.slots.a] = n.a;
    if (fn.slots.b >= 0) P[fn.slots.b] = n.b;

    Bound local = localBound(n, fn, invLipschitz, axisRadius);
    if (fn.slots.c >= 0) P[fn.slots.c] = glm::vec4(local.centre, local.radius);  // repeat: replaced below
    P[fn.slots.base + 3] = glm::vec4(n.scale, invLipschitz, float(fn.material), axisRadius);
    if (local.finite()) local = {position + rot * (local.centre * n.scale), local.radius * n.scale};
    prog.nodes[index] = std::move(fn);
    prog.bounds[index] = local;
    return index;
  }

  Bound childBound(const FlatNode& fn, size_t i) { return prog.bounds[fn.children[i]]; }

  // The node's bound in its local space; sets the Lipschitz factor of space-stretching operators.
  Bound localBound(const SdfNode& n, FlatNode& fn, float& invLipschitz, float& axisRadius) {
    (void)invLipschitz;  // 1 for every kind today; the slot stays for fractal safety factors
    switch (n.kind) {
      case NodeKind::op_union: case NodeKind::smooth_union: {
        Bound b = childBound(fn, 0);
        for (size_t i = 1; i < fn.children.size(); ++i) b = enclose(b, childBound(fn, i));
        // smooth union bulges outward by at most radius/4
        return n.kind == NodeKind::smooth_union ? grow(b, n.a.x * 0.25f) : b;
      }
      case NodeKind::op_intersect: case NodeKind::smooth_intersect: {
        Bound best;
        for (size_t i = 0; i < fn.children.size(); ++i) {
          Bound b = childBound(fn, i);
          if (b.finite() && (!best.finite() || b.radius < best.radius)) best = b;
        }
        return best;
      }
      case NodeKind::op_subtract: case NodeKind::smooth_subtract: return childBound(fn, 0);
      case NodeKind::twist: case NodeKind::bend: {
        Bound c = childBound(fn, 0);
        if (!c.finite()) {
          failAt(n, std::string(nodeKindName(n.kind)) + " needs a bounded child (a plane or unbounded repeat is not)");
          return {};
        }
        // Twist (about Y) keeps the distance to the Y axis and y; bend (about Z) keeps |xy| and z. The
        // shader divides by the warp's Lipschitz bound at max(axis distance, this radius).
        glm::vec3 centre = n.kind == NodeKind::twist ? glm::vec3(0, c.centre.y, 0) : glm::vec3(0, 0, c.centre.z);
        float axial = n.kind == NodeKind::twist ? std::hypot(c.centre.x, c.centre.z) : std::hypot(c.centre.x, c.centre.y);
        axisRadius = axial + c.radius;
        float radius = std::hypot(axial + c.radius, c.radius);
        return {centre, radius};
      }
      case NodeKind::repeat: {
        Bound c = childBound(fn, 0);
        glm::vec3 period(n.a), count(n.b);
        if (!c.finite()) {
          failAt(n, "repeat needs a bounded child");
          return {};
        }
        bool fits = true;
        for (int i = 0; i < 3; ++i) {
          if (period[i] <= 0) continue;
          float reach = std::fabs(c.centre[i]) + c.radius;
          if (reach >= 1.5f * period[i]) {
            failAt(n, "the child (reach " + std::to_string(reach) + " m on axis " + char('x' + i) +
                          ") overlaps beyond its neighbours: make the period at least " +
                          std::to_string(reach / 1.5f) + " m");
            return {};
          }
          fits = fits && reach < 0.5f * period[i];
        }
        fn.repeatMode = fits ? RepeatMode::own_cell : RepeatMode::neighbours;
        // Bounded only when every repeated axis has a count.
        float extent = 0;
        for (int i = 0; i < 3; ++i) {
          if (period[i] <= 0) continue;
          if (count[i] <= 0) return {};  // unbounded along this axis
          extent += std::pow(0.5f * (count[i] - 1) * period[i], 2.0f);
        }
        return {c.centre, c.radius + std::sqrt(extent)};
      }
      case NodeKind::mirror: {
        Bound c = childBound(fn, 0);
        if (!c.finite()) return c;
        glm::vec3 centre = c.centre, shift(0);
        for (int i = 0; i < 3; ++i)
          if (n.a[i] > 0) shift[i] = c.centre[i], centre[i] = 0;
        return {centre, c.radius + glm::length(shift)};
      }
      case NodeKind::elongate: return grow(childBound(fn, 0), glm::length(glm::vec3(n.a)));
      case NodeKind::round: return grow(childBound(fn, 0), n.a.x);
      case NodeKind::onion: return grow(childBound(fn, 0), n.a.x);
      default: return shapeBound(n);
    }
  }
};

}  // namespace

SceneExtent sceneExtent(const SdfProgram& prog) {
  SceneExtent e;
  std::vector<Bound> spheres;
  int planes = 0;
  for (int r : prog.roots) {
    const FlatNode& n = prog.nodes[r];
    if (prog.bounds[r].finite()) {
      spheres.push_back(prog.bounds[r]);
      continue;
    }
    if (n.kind != NodeKind::plane || planes == SceneExtent::kMaxPlanes) return {};
    // The plane's distance is scale (dot(A p + t, n) - h) for its rows (A, t) and its (n, h):
    // dot(p, scale A^T n) - scale (h - dot(t, n)).
    glm::vec4 a = prog.params[n.slots.a];
    glm::vec3 normal(a), at(0.0f), t;
    for (int row = 0; row < 3; ++row) {
      glm::vec4 R = prog.params[n.slots.base + row];
      at += glm::vec3(R) * normal[row];
      t[row] = R.w;
    }
    float scale = prog.params[n.slots.base + 3].x;
    e.planes[planes++] = glm::vec4(scale * at, scale * (a.w - glm::dot(t, normal)));
  }
  glm::vec3 centre(0.0f);
  for (const Bound& b : spheres) centre += b.centre / float(spheres.size());
  float radius = 0;
  for (const Bound& b : spheres) radius = std::max(radius, glm::length(b.centre - centre) + b.radius);
  e.sphere = glm::vec4(centre, radius);
  e.bounded = true;
  return e;
}

Expected<SdfProgram> buildSdfProgram(const Scene& scene, glm::dvec3 origin) {
  SdfProgram prog;
  prog.origin = origin;
  Builder b{scene, prog, std::nullopt};
  std::function<bool(const SdfNode&)> moves = [&](const SdfNode& n) {
    if (n.dynamic) return true;
    for (const SdfNode& c : n.children)
      if (moves(c)) return true;
    return false;
  };
  for (const SdfNode& n : scene.sdf) {
    size_t first = prog.params.size();
    prog.roots.push_back(b.add(n, 0, origin));
    prog.dynamicSlots.resize(prog.params.size(), 0);
    bool movesBelow = std::any_of(n.children.begin(), n.children.end(), moves);
    // A top-level node that moves as a whole (the marble, a spinning pillar): its transform's rows
    // alone (slots base to base + 2); its shape, its operators and its children's values stay baked
    // (a twisted pillar whose every value was the buffer's cost the course's frame 0.9 ms). A node
    // moving below it: every value of the top-level node, bounds and all.
    if (n.dynamic && !movesBelow) std::fill_n(prog.dynamicSlots.begin() + prog.nodes[prog.roots.back()].slots.base, 3, 1);
    else if (n.dynamic || movesBelow) std::fill(prog.dynamicSlots.begin() + first, prog.dynamicSlots.end(), 1);
    else if (n.dynamicMaterial)  // (each node's material: its slot base + 3's z, sdf_program.cpp's add)
      for (int i = prog.roots.back(); i < int(prog.nodes.size()); ++i) prog.dynamicSlots[prog.nodes[i].slots.base + 3] = 1;
  }
  if (b.error) return *b.error;
  prog.dynamicSlots.resize(prog.params.size(), 0);
  // Repeat's C slot holds the child's bound (radius >= 0) for the shader's neighbour term.
  for (const FlatNode& fn : prog.nodes)
    if (fn.kind == NodeKind::repeat) {
      Bound c = prog.bounds[fn.children[0]];
      prog.params[fn.slots.c] = glm::vec4(c.centre, c.radius);
    }
  prog.materialBase = int(prog.params.size());
  prog.materialCount = int(scene.materials.size());
  for (const Material& m : scene.materials) {
    prog.params.push_back(glm::vec4(m.color, m.metallic));
    prog.params.push_back(glm::vec4(m.emissive, m.roughness));
    prog.params.push_back(glm::vec4(m.transmission, m.ior, 0, 0));
  }
  return prog;
}

bool SdfProgram::anyDynamic() const {
  return std::find(dynamicSlots.begin(), dynamicSlots.end(), 1) != dynamicSlots.end();
}

std::vector<glm::vec4> SdfProgram::staticParams() const {
  std::vector<glm::vec4> p = params;
  for (size_t i = 0; i < p.size() && i < dynamicSlots.size(); ++i)
    if (dynamicSlots[i]) p[i] = glm::vec4(0.0f);
  return p;
}

}  // namespace hybrid
