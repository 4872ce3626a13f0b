#include "game/collision_world.h"

#include <algorithm>
#include <glm/gtc/matrix_transform.hpp>

#include "assets/mesh_bake.h"
#include "assets/mesh_operands.h"
#include "assets/model_cache.h"
#include "compile/brick_volume.h"
#include "game/animation.h"

namespace hybrid {

Expected<std::unique_ptr<CollisionWorld>> CollisionWorld::create(const Scene& scene) {
  std::unique_ptr<CollisionWorld> w(new CollisionWorld);
  ModelCache models;
  MeshOperandCache operands;
  auto resolved = operands.resolve(scene, &models);
  if (!resolved) return resolved.error();
  w->base_ = std::move(*resolved);
  w->animated_ = w->base_;
  w->animates_ = sceneAnimates(scene);

  MeshSdfSettings settings;
  settings.resolution = scene.settings.meshFieldResolution;
  std::string cache = defaultCacheDir();
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    const MeshInstance& mi = scene.meshes[i];
    std::string where = "/meshes/" + std::to_string(i) + "/file";
    auto model = models.get(mi.file);
    if (!model) return Error{scene.path, where, model.error().message()};
    glm::dmat4 placed = glm::translate(glm::dmat4(1), mi.position) *
                        glm::dmat4(glm::dmat3(rotationFromDegrees(mi.rotationDeg))) *
                        glm::scale(glm::dmat4(1), glm::dvec3(mi.scale));
    std::vector<std::shared_ptr<const BrickVolume>> fieldOfMesh((*model)->meshes.size());
    for (const ModelInstance& inst : (*model)->instances) {
      auto& field = fieldOfMesh[inst.mesh];
      if (!field) {
        std::vector<glm::vec3> positions;
        std::vector<uint32_t> indices;
        solidTriangles(**model, inst.mesh, positions, indices);
        if (indices.empty()) continue;  // points, lines: nothing to roll on
        auto sdf = bakeMeshSdfCached(positions, indices, settings, cache);
        if (!sdf) return Error{scene.path, where, mi.file + ": mesh " + std::to_string(inst.mesh) + ": " + sdf.error().what};
        field = std::make_shared<const BrickVolume>(std::move(sdf->volume));
      }
      glm::dmat4 world = placed * glm::dmat4(inst.world);
      // The bake's outer band (mesh_bake.h): the longest side is the voxel size times the resolution.
      double band = std::max(settings.bandVoxels * field->voxelSize,
                             settings.outerBandFraction * field->voxelSize * settings.resolution);
      w->meshes_.push_back({field, glm::inverse(world), smallestSingularValue(glm::dmat3(world)), band});
    }
  }
  if (Status e = w->setTime(0)) return *e;
  return w;
}

Status CollisionWorld::setTime(double t) {
  time_ = t;
  if (program_ && !animates_) return {};
  animateScene(animated_, base_, t);
  auto program = buildSdfProgram(animated_);
  if (!program) return program.error();
  program_ = std::make_unique<SdfProgram>(std::move(*program));
  eval_ = std::make_unique<SdfEvaluator>(*program_);
  if (!eval_->supported())
    return Error{base_.path, "/sdf", "a custom GLSL node cannot be collided with (only the GPU evaluates it)"};
  return {};
}

double CollisionWorld::meshDistance(glm::dvec3 p) const {
  double d = 1e30;
  for (const MeshField& m : meshes_) {
    glm::dvec3 local(m.localFromWorld * glm::dvec4(p, 1));
    d = std::min(d, double(sampleBrickVolume(*m.volume, glm::vec3(local))) * m.scale);
  }
  return d;
}

// A mesh field holds distances only within its narrow band (beyond: the band's value, or the empty
// cells' lower bound), often narrower than the marble. So the sphere is probed on its surface,
// where a touching surface is within the band: the probe nearest the surface gives the normal
// (the band's gradient), and the field at the sphere's point along it the centre's distance.
static const std::vector<glm::dvec3>& sphereProbes() {
  static const std::vector<glm::dvec3> dirs = [] {
    std::vector<glm::dvec3> d;
    for (int x = -1; x <= 1; ++x)
      for (int y = -1; y <= 1; ++y)
        for (int z = -1; z <= 1; ++z)
          if (x || y || z) d.push_back(glm::normalize(glm::dvec3(x, y, z)));
    return d;
  }();
  return dirs;
}

bool CollisionWorld::meshContact(glm::dvec3 p, double radius, Contact& best) const {
  bool found = false;
  for (const MeshField& m : meshes_) {
    auto at = [&](glm::dvec3 w) {
      return double(sampleBrickVolume(*m.volume, glm::vec3(m.localFromWorld * glm::dvec4(w, 1)))) * m.scale;
    };
    double centre = at(p);
    if (centre > radius + m.band * m.scale) {  // no part of the sphere can be within the band
      if (centre < best.distance) best.distance = centre, best.bound = std::min(best.bound, centre), found = true;
      continue;
    }
    glm::dvec3 nearest(0, -1, 0);
    double lowest = 1e30;
    for (const glm::dvec3& u : sphereProbes()) {
      double v = at(p + u * radius);
      if (v < lowest) lowest = v, nearest = u;
    }
    glm::dvec3 q = p + nearest * radius;
    double h = 0.5 * m.band * m.scale;
    glm::dvec3 g(at(q + glm::dvec3(h, 0, 0)) - at(q - glm::dvec3(h, 0, 0)), at(q + glm::dvec3(0, h, 0)) - at(q - glm::dvec3(0, h, 0)),
                 at(q + glm::dvec3(0, 0, h)) - at(q - glm::dvec3(0, 0, h)));
    glm::dvec3 n = glm::length(g) > 1e-12 ? glm::normalize(g) : -nearest;
    double d = std::max(radius + at(p - n * radius), 0.0);
    best.bound = std::min(best.bound, std::min(centre, d));
    if (d < best.distance) best.distance = d, best.normal = n, best.surfaceVelocity = glm::dvec3(0.0), found = true;
  }
  return found;
}

double CollisionWorld::distance(glm::dvec3 p) const {
  double d = meshDistance(p);
  if (!program_->roots.empty()) d = std::min(d, eval_->distance(p));
  return d;
}

int CollisionWorld::nearestRoot(glm::dvec3 p) const {
  int best = -1;
  double d = 1e30;
  for (size_t i = 0; i < program_->roots.size(); ++i) {
    double di = eval_->nodeDistance(program_->roots[i], p - program_->origin);
    if (di < d) d = di, best = int(i);
  }
  return best;
}

// A moving node carries what touches it: the velocity at p of the nearest surface's node. The
// chain from the top level down follows the nearest child of each combining operator and the child
// of each domain operator, in the program's tree and the scene's alike. p is taken down the chain
// at t (each node's transform, and a domain operator's map: twisted, repeated, ...) to the point of
// the last node it touches; that point, fixed on the node, is taken back up at t + dt (the nodes'
// transforms then, and each domain map's change undone through its Jacobian there).
glm::dvec3 CollisionWorld::surfaceVelocity(glm::dvec3 p) const {
  int root = nearestRoot(p);
  if (root < 0) return glm::dvec3(0.0);
  struct Level {
    const SdfNode* node;
    int index;          // in the program
    glm::dvec3 above;   // the point in the node's parent space, at t
    glm::dvec3 local;   // in its own space, before its domain map
  };
  std::vector<Level> chain;
  const SdfNode* s = &base_.sdf[root];
  int index = program_->roots[root];
  glm::dvec3 x = p - program_->origin;  // (in the root's parent space)
  bool moves = false;
  for (;;) {
    const FlatNode& n = program_->nodes[index];
    glm::dvec3 local = eval_->localPoint(index, x);
    chain.push_back({s, index, x, local});
    moves = moves || s->animation.any();
    NodeClass c = nodeClass(n.kind);
    if (c == NodeClass::shape || n.children.empty() || n.children.size() != s->children.size()) break;
    x = eval_->domainPoint(index, local);  // (a combining operator's children: local itself)
    size_t next = 0;
    double d = 1e30;
    for (size_t k = 0; c == NodeClass::combine && k < n.children.size(); ++k)
      if (double dk = eval_->nodeDistance(n.children[k], x); dk < d) d = dk, next = k;
    index = n.children[next];
    s = &s->children[next];
  }
  if (!moves) return glm::dvec3(0.0);
  const double dt = 1e-3;
  // Back up: the point fixed on the deepest node, where the chain puts it at t + dt.
  glm::dvec3 down = chain.back().local;
  for (size_t k = chain.size(); k-- > 0;) {
    const Level& L = chain[k];
    glm::dvec3 local = down;
    if (k + 1 < chain.size() && nodeClass(program_->nodes[L.index].kind) == NodeClass::domain) {
      // The child's point moved by delta in the map's output: the own-space point that the map
      // takes there, to first order (the Jacobian by central differences; a direction the map
      // flattens, as elongate's, does not move).
      glm::dvec3 delta = down - eval_->domainPoint(L.index, L.local);
      glm::dmat3 J;
      const double h = 1e-5;
      for (int a = 0; a < 3; ++a) {
        glm::dvec3 e(0.0);
        e[a] = h;
        J[a] = (eval_->domainPoint(L.index, L.local + e) - eval_->domainPoint(L.index, L.local - e)) / (2 * h);
      }
      glm::dvec3 step(0.0);
      if (std::fabs(glm::determinant(J)) > 1e-9) step = glm::inverse(J) * delta;
      else
        for (int a = 0; a < 3; ++a) step[a] = std::fabs(J[a][a]) > 1e-6 ? delta[a] / J[a][a] : 0.0;
      local = L.local + step;
    }
    // (Its transform at t + dt, applied to its own-space point; at t it took L.above to L.local.)
    glm::dmat4 then = rootTransform(*L.node, time_ + dt), now = rootTransform(*L.node, time_);
    down = glm::dvec3(then * glm::inverse(now) * glm::dvec4(L.above, 1.0)) +
           glm::dmat3(then) * (local - L.local);
  }
  return (down - (p - program_->origin)) / dt;
}

Contact CollisionWorld::contact(glm::dvec3 p, double radius) const {
  Contact c;
  if (!program_->roots.empty()) {
    const double h = 0.02 * radius;
    c.distance = c.bound = eval_->distance(p);
    glm::dvec3 g(eval_->distance(p + glm::dvec3(h, 0, 0)) - eval_->distance(p - glm::dvec3(h, 0, 0)),
                 eval_->distance(p + glm::dvec3(0, h, 0)) - eval_->distance(p - glm::dvec3(0, h, 0)),
                 eval_->distance(p + glm::dvec3(0, 0, h)) - eval_->distance(p - glm::dvec3(0, 0, h)));
    if (glm::length(g) > 1e-12) c.normal = glm::normalize(g);
    if (animates_) c.surfaceVelocity = surfaceVelocity(p);
  }
  meshContact(p, radius, c);
  return c;
}

}  // namespace hybrid
