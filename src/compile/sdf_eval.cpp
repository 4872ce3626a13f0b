#include "compile/sdf_eval.h"

#include <algorithm>

#include "shaders/shared/sdf_shapes.h"

namespace hybrid {

using namespace sdf;

bool SdfEvaluator::supported() const {
  for (const FlatNode& n : prog_.nodes)
    if (n.kind == NodeKind::custom) return false;
  return true;
}

double SdfEvaluator::distance(glm::dvec3 p) const {
  double d = 1e30;
  p -= prog_.origin;
  for (int r : prog_.roots) d = std::min(d, node(r, p).d);
  return d;
}

int SdfEvaluator::material(glm::dvec3 p) const {
  DM best{1e30, 0};
  p -= prog_.origin;
  for (int r : prog_.roots) {
    DM e = node(r, p);
    if (e.d < best.d) best = e;
  }
  return int(best.m);
}

glm::dvec3 SdfEvaluator::normal(glm::dvec3 p, double h) const {
  glm::dvec3 g(distance(p + glm::dvec3(h, 0, 0)) - distance(p - glm::dvec3(h, 0, 0)),
               distance(p + glm::dvec3(0, h, 0)) - distance(p - glm::dvec3(0, h, 0)),
               distance(p + glm::dvec3(0, 0, h)) - distance(p - glm::dvec3(0, 0, h)));
  return glm::normalize(g);
}

glm::dvec3 SdfEvaluator::localPoint(int index, glm::dvec3 p) const {
  const glm::vec4* P = prog_.params.data();
  int o = prog_.nodes[index].slots.base;
  return {glm::dot(glm::dvec4(P[o]), glm::dvec4(p, 1)), glm::dot(glm::dvec4(P[o + 1]), glm::dvec4(p, 1)),
          glm::dot(glm::dvec4(P[o + 2]), glm::dvec4(p, 1))};
}

glm::dvec3 SdfEvaluator::domainPoint(int index, glm::dvec3 q) const {
  const FlatNode& n = prog_.nodes[index];
  const glm::vec4* P = prog_.params.data();
  glm::dvec4 a = n.slots.a >= 0 ? glm::dvec4(P[n.slots.a]) : glm::dvec4(0);
  glm::dvec4 b = n.slots.b >= 0 ? glm::dvec4(P[n.slots.b]) : glm::dvec4(0);
  glm::dvec3 a3(a);
  switch (n.kind) {
    case NodeKind::twist: return twistY(q, a.x);
    case NodeKind::bend: return bendX(q, a.x);
    case NodeKind::mirror: return glm::mix(q, glm::abs(q), a3);
    case NodeKind::elongate: return q - glm::clamp(q, -a3, a3);
    case NodeKind::repeat: {
      glm::dvec3 per(a), cnt(b), id(0);
      for (int i = 0; i < 3; ++i)
        if (a[i] > 0) id[i] = repeatCell(q[i], per[i], cnt[i]);
      glm::dvec3 r = q - per * id, best = r;
      if (n.repeatMode == RepeatMode::own_cell) return r;
      double nearest = 1e30;  // (the neighbour cells' copies, as node() takes the nearest)
      for (int kx = -1; kx <= 1; ++kx)
        for (int ky = -1; ky <= 1; ++ky)
          for (int kz = -1; kz <= 1; ++kz) {
            glm::dvec3 kk(kx, ky, kz);
            bool used = true;
            for (int i = 0; i < 3; ++i) used = used && (kk[i] == 0 || (a[i] > 0 && repeatHas(id[i] + kk[i], cnt[i])));
            if (!used) continue;
            double d = node(n.children[0], r - per * kk).d;
            if (d < nearest) nearest = d, best = r - per * kk;
          }
      return best;
    }
    default: return q;
  }
}

// Mirrors the generated code of sdf_codegen.cpp, node kind by node kind.
SdfEvaluator::DM SdfEvaluator::node(int index, glm::dvec3 p) const {
  const FlatNode& n = prog_.nodes[index];
  const glm::vec4* P = prog_.params.data();
  auto slot = [&](int s) { return glm::dvec4(P[s]); };
  int o = n.slots.base;
  glm::dvec3 q(glm::dot(slot(o), glm::dvec4(p, 1)), glm::dot(slot(o + 1), glm::dvec4(p, 1)),
               glm::dot(slot(o + 2), glm::dvec4(p, 1)));
  glm::dvec4 S = slot(o + 3);
  glm::dvec4 a = n.slots.a >= 0 ? slot(n.slots.a) : glm::dvec4(0);
  glm::dvec4 b = n.slots.b >= 0 ? slot(n.slots.b) : glm::dvec4(0);
  glm::dvec4 C = n.slots.c >= 0 ? slot(n.slots.c) : glm::dvec4(0);
  auto kid = [&](size_t i, glm::dvec3 x) { return node(n.children[i], x); };
  auto scaled = [&](DM r) { return DM{r.d * S.x, r.m}; };
  glm::dvec3 a3(a);

  switch (n.kind) {
    case NodeKind::op_union: case NodeKind::op_intersect: case NodeKind::op_subtract:
    case NodeKind::smooth_union: case NodeKind::smooth_intersect: case NodeKind::smooth_subtract: {
      DM d = kid(0, q);
      for (size_t i = 1; i < n.children.size(); ++i) {
        DM e = kid(i, q);
        double k = a.x;
        switch (n.kind) {
          case NodeKind::op_union: if (e.d < d.d) d = e; break;
          case NodeKind::op_intersect: if (e.d > d.d) d = e; break;
          case NodeKind::op_subtract: if (-e.d > d.d) d = {-e.d, e.m}; break;
          case NodeKind::smooth_union: d = {sminPoly(d.d, e.d, k), sminWeight(d.d, e.d, k) > 0.5 ? e.m : d.m}; break;
          case NodeKind::smooth_intersect:
            d = {-sminPoly(-d.d, -e.d, k), sminWeight(-d.d, -e.d, k) > 0.5 ? e.m : d.m};
            break;
          default: d = {-sminPoly(-d.d, e.d, k), sminWeight(-d.d, e.d, k) > 0.5 ? e.m : d.m}; break;
        }
      }
      return scaled(d);
    }
    case NodeKind::twist: case NodeKind::bend: {
      bool twist = n.kind == NodeKind::twist;
      double db = glm::length(q - glm::dvec3(C)) - C.w;
      if (db > C.w) return {db * S.x, S.z};
      double rho = std::max(twist ? std::hypot(q.x, q.z) : std::hypot(q.x, q.y), S.w);
      double L = twist ? twistLipschitz(a.x, rho) : bendLipschitz(a.x, rho);
      DM d = kid(0, twist ? twistY(q, a.x) : bendX(q, a.x));
      return {std::max(d.d / L, db) * S.x, d.m};
    }
    case NodeKind::repeat: {
      glm::dvec3 per(a), cnt(b), id(0);
      for (int i = 0; i < 3; ++i)
        if (P[n.slots.a][i] > 0) id[i] = repeatCell(q[i], per[i], cnt[i]);
      glm::dvec3 r = q - per * id;
      double k = n.repeatMode == RepeatMode::neighbours ? 2.0 : 1.0;
      glm::dvec3 o(1e18), g = glm::abs(r - glm::dvec3(C));
      for (int i = 0; i < 3; ++i)
        if (P[n.slots.a][i] > 0) {
          o[i] = repeatNeighbour(r[i], C[i], per[i], cnt[i], id[i], k);
          if (n.repeatMode == RepeatMode::neighbours) g[i] = std::min(g[i], repeatNeighbour(r[i], C[i], per[i], cnt[i], id[i], 1.0));
        }
      double others = repeatBound(o, g, C.w);
      if (n.repeatMode == RepeatMode::own_cell) {
        DM d = kid(0, r);
        d.d = std::min(d.d, others);
        return scaled(d);
      }
      DM d{others, S.z};
      glm::ivec3 lo(0), hi(0);
      for (int i = 0; i < 3; ++i)
        if (P[n.slots.a][i] > 0) lo[i] = -1, hi[i] = 1;
      for (int kx = lo.x; kx <= hi.x; ++kx)
        for (int ky = lo.y; ky <= hi.y; ++ky)
          for (int kz = lo.z; kz <= hi.z; ++kz) {
            glm::dvec3 kk(kx, ky, kz);
            if (!repeatHas(id.x + kk.x, cnt.x) || !repeatHas(id.y + kk.y, cnt.y) || !repeatHas(id.z + kk.z, cnt.z))
              continue;
            DM e = kid(0, r - per * kk);
            if (e.d < d.d) d = e;
          }
      return scaled(d);
    }
    case NodeKind::mirror: return scaled(kid(0, glm::mix(q, glm::abs(q), a3)));
    case NodeKind::elongate: return scaled(kid(0, q - glm::clamp(q, -a3, a3)));
    case NodeKind::round: { DM d = kid(0, q); d.d -= a.x; return scaled(d); }
    case NodeKind::onion: { DM d = kid(0, q); d.d = std::abs(d.d) - a.x; return scaled(d); }
    default: break;
  }

  // Shapes.
  if (n.kind == NodeKind::mandelbulb || n.kind == NodeKind::sierpinski || n.kind == NodeKind::julia) {
    double r = double(prog_.bounds[index].radius / n.source->scale);
    double db = glm::length(q) - r;
    if (db > double(float(0.1f * float(r)))) return {db * S.x, S.z};
  }
  double d = 1e30;
  switch (n.kind) {
    case NodeKind::sphere: d = sdSphere(q, a.x); break;
    case NodeKind::box: d = sdBox(q, a3); break;
    case NodeKind::round_box: d = sdRoundBox(q, a3, a.w); break;
    case NodeKind::torus: d = sdTorus(q, a.x, a.y); break;
    case NodeKind::cylinder: d = sdCylinder(q, a.x, a.y); break;
    case NodeKind::capsule: d = sdCapsule(q, a3, glm::dvec3(b), b.w); break;
    case NodeKind::cone: d = sdCone(q, a.x, a.y); break;
    case NodeKind::plane: d = sdPlane(q, a3, a.w); break;
    case NodeKind::ellipsoid: d = sdEllipsoid(q, a3); break;
    case NodeKind::octahedron: d = sdOctahedron(q, a.x); break;
    case NodeKind::mandelbulb: d = sdMandelbulb(q, a.x, n.iterations); break;
    case NodeKind::sierpinski: d = sdSierpinski(q, a.x, n.iterations); break;
    case NodeKind::julia: d = sdJulia(q, a, n.iterations); break;
    case NodeKind::mesh: d = sampleBrickVolume(*prog_.meshFields[n.iterations], glm::vec3(q)); break;
    default: break;  // custom: not evaluable here (supported() is false)
  }
  return {d * S.x * S.y, S.z};
}

TraceResult sphereTrace(const SdfEvaluator& eval, glm::dvec3 origin, glm::dvec3 dir, const TraceParams& params) {
  // The same loops as march.glsl, step for step.
  TraceResult r;
  double t = params.tMin;
  if (params.plain) {
    for (int i = 0; i < params.maxSteps && t <= params.tMax; ++i) {
      double d = eval.distance(origin + dir * t);
      r.steps = i + 1;
      if (d < std::max(params.epsilonPerMetre * t, params.epsilonMin)) {
        r.hit = true;
        break;
      }
      t += d;
    }
    r.t = t;
    return r;
  }
  int refine = -1;
  double t0 = 0, d0 = 0, lo = 0, hi = 0, best = 0, bestD = 1e30, stopD = 0, tStop = 0;
  double omega = params.relaxation, relax = omega, prevD = 0, step = 0;
  for (int i = 0; i < params.maxSteps + params.refineSteps + 3; ++i) {
    if (refine < 0 && t > params.tMax && step <= prevD) break;
    double d = eval.distance(origin + dir * t);
    if (refine < 0) {
      r.steps = std::min(i + 1, params.maxSteps);
      bool last = i >= params.maxSteps;
      if (relax > 1 && d + prevD < step && !last) {
        t += prevD - step;
        step = prevD;
        relax = 1;
        continue;
      }
      double eps = std::max(params.epsilonPerMetre * t, params.epsilonMin);
      if (d < eps || (last && d < 4.0 * eps)) {
        r.hit = true;
        t0 = t, d0 = d, best = t, bestD = std::abs(d), stopD = d, tStop = t;
        lo = std::max(t - eps, params.tMin), hi = t + 1024.0 * eps;
        refine = 0;
        t = std::clamp(t + d, lo, hi);
        continue;
      }
      if (last) break;
      if (d > prevD) relax = omega;
      prevD = d;
      step = d * relax;
      if (t + step > params.tMax) step = std::max(d, params.tMax - t);
      t += step;
      continue;
    }
    if (refine > params.refineSteps) {  // the check midway (as lib/march.glsl)
      if (d < 0) best = tStop, bestD = std::abs(stopD);
      break;
    }
    if (std::abs(d) < bestD) best = t, bestD = std::abs(d);
    if (refine >= params.refineSteps || std::abs(d0 - d) < 1e-20) {
      if (best <= tStop + std::max(stopD, 0.0) + 2.0 * std::max(params.epsilonPerMetre * tStop, params.epsilonMin)) break;
      refine = params.refineSteps + 1;
      t = 0.5 * (tStop + best);
      continue;
    }
    double t2 = std::clamp(t + d * (t - t0) / (d0 - d), lo, hi);
    t0 = t, d0 = d;
    t = t2;
    ++refine;
  }
  if (r.hit) {
    bool found = bestD < std::max(params.epsilonPerMetre * best, params.epsilonMin);
    r.t = stopD <= 0 && !found ? tStop : best;
    r.hit = r.t <= params.tMax && (stopD <= 0 || found);
  } else {
    r.t = t;
  }
  return r;
}

}  // namespace hybrid
