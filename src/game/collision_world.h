#pragma once
// What the marble collides with: the scene's SDF tree through the CPU evaluator (the program the
// GPU draws, in double precision) and each glTF instance's baked distance field (the one the
// lighting's rays read, from the same disk cache), as one distance field in world coordinates.
#include <memory>
#include <vector>

#include "compile/sdf_eval.h"
#include "compile/sdf_program.h"
#include "core/error.h"
#include "scene/scene.h"

namespace hybrid {

struct Contact {
  double distance = 1e30;   // from the centre to the nearest surface (a sphere's, see contact())
  double bound = 1e30;      // a lower bound on it (the field as the rays read it): safe to step by
  glm::dvec3 normal{0, 1, 0};  // the field's gradient there
  glm::dvec3 surfaceVelocity{0.0};  // of the nearest surface (a moving SDF node), m/s
};

class CollisionWorld {
 public:
  // Resolves the scene's mesh shapes and bakes (or reads from the cache) its meshes' fields. Errors
  // name the scene file: a custom GLSL node, which only the GPU evaluates; a glTF that fails.
  static Expected<std::unique_ptr<CollisionWorld>> create(const Scene& scene);

  // The SDF tree's nodes at time t (their "animate" keys).
  Status setTime(double t);
  double time() const { return time_; }

  // A lower bound on the distance to the nearest surface (what sphere tracing reads). Beyond a
  // mesh field's narrow band it is the empty cells' bound, often well under the true distance.
  double distance(glm::dvec3 p) const;
  // What a sphere of `radius` centred at p touches: the SDF tree's distance and gradient at p;
  // a mesh's from probes on the sphere (its field is exact only within a narrow band, often
  // narrower than the marble).
  Contact contact(glm::dvec3 p, double radius) const;

 private:
  CollisionWorld() = default;
  struct MeshField {
    std::shared_ptr<const struct BrickVolume> volume;
    glm::dmat4 localFromWorld{1.0};
    double scale = 1;  // local distances times it never exceed world distances
    double band = 0;   // the narrow band's outer half width, local units
  };
  double meshDistance(glm::dvec3 p) const;
  bool meshContact(glm::dvec3 p, double radius, Contact& best) const;
  int nearestRoot(glm::dvec3 p) const;
  glm::dvec3 surfaceVelocity(glm::dvec3 p) const;  // of the animated nodes' surface nearest p

  Scene base_;                    // as loaded, mesh shapes resolved: what setTime animates
  Scene animated_;
  std::unique_ptr<SdfProgram> program_;
  std::unique_ptr<SdfEvaluator> eval_;
  std::vector<MeshField> meshes_;
  double time_ = 0;
  bool animates_ = false;
};

}  // namespace hybrid
