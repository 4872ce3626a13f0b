#pragma once
// CPU evaluation of an SdfProgram in double precision: the same formulas (shaders/shared/sdf_shapes.h)
// and the same parameters as the generated GLSL. Tests hold the two against each other; the splat
// sampler, collision and the hard-case checks use it.
#include <glm/glm.hpp>

#include "compile/sdf_program.h"

namespace hybrid {

class SdfEvaluator {
 public:
  explicit SdfEvaluator(const SdfProgram& program) : prog_(program) {}
  // False when the program holds nodes only the GPU can evaluate (custom GLSL).
  bool supported() const;
  // At p in world coordinates (double precision; the program's values are relative to its origin).
  double distance(glm::dvec3 p) const;
  int material(glm::dvec3 p) const;
  glm::dvec3 normal(glm::dvec3 p, double h = 1e-5) const;
  // One node's distance at p in its parent's space (a root: relative to the program's origin), as
  // the GPU's n<index>().
  double nodeDistance(int index, glm::dvec3 p) const { return node(index, p).d; }
  // A point of a node's parent space in its own (its transform applied): where a combining
  // operator's children are evaluated.
  glm::dvec3 localPoint(int index, glm::dvec3 p) const;
  // A domain operator's point of its own space q (localPoint's) in its child's: where it evaluates
  // its child (twisted, bent, mirrored, elongated; repeated: in the cell whose copy is nearest).
  // Other nodes: q.
  glm::dvec3 domainPoint(int index, glm::dvec3 q) const;

 private:
  struct DM {
    double d;
    double m;
  };
  DM node(int index, glm::dvec3 p) const;
  const SdfProgram& prog_;
};

// Sphere tracing in double precision, step for step the GPU's march (march.glsl).
struct TraceResult {
  bool hit = false;
  double t = 0;  // distance along the (unit) ray
  int steps = 0;
};
struct TraceParams {
  int maxSteps = 128;
  double tMin = 0, tMax = 500;
  double epsilonPerMetre = 1e-3;  // hit epsilon = max(epsilonPerMetre * t, epsilonMin)
  double epsilonMin = 1e-5;
  int refineSteps = 3;  // steps taken after the hit test, as the GPU march does
  double relaxation = 1;  // over-relaxation omega (Keinert et al. 2014), with its fallback
  bool plain = false;     // Hart's baseline: unit steps, no refinement, out of steps is a miss
};
TraceResult sphereTrace(const SdfEvaluator& eval, glm::dvec3 origin, glm::dvec3 dir, const TraceParams& params);

}  // namespace hybrid
