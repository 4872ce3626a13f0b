#include "game/marble.h"

#include <algorithm>
#include <cmath>

namespace hybrid {

void Marble::reset(glm::dvec3 position) {
  state_ = MarbleState{};
  state_.position = position;
  groundVelocity_ = glm::dvec3(0.0);
}

// Out of every surface it overlaps, along the gradient; then no speed into them (or a bounce).
void Marble::resolveContacts(const CollisionWorld& world) {
  const double r = params_.radius, skin = 1e-3 * r;
  MarbleState& s = state_;
  s.grounded = false;
  for (int i = 0; i < 4; ++i) {
    Contact c = world.contact(s.position, r);
    closest_ = std::min(closest_, c.distance / r);
    if (c.distance >= r + skin) break;
    if (c.distance < r) s.position += c.normal * (r - c.distance);
    glm::dvec3 relative = s.velocity - c.surfaceVelocity;
    double vn = glm::dot(relative, c.normal);
    if (vn < 0) {
      double bounce = -vn > params_.bounceSpeed ? params_.restitution : 0;
      s.velocity -= c.normal * vn * (1 + bounce);
    }
    if (c.normal.y > params_.groundCos) {
      // Carried: the ground's change of speed is the marble's (its own speed relative to it stays).
      if (s.sinceGround < 0.05) s.velocity += c.surfaceVelocity - groundVelocity_;
      groundVelocity_ = c.surfaceVelocity;
      s.grounded = true;
      s.groundNormal = c.normal;
      s.sinceGround = 0;
    }
    if (c.distance >= r) break;
  }
}

int Marble::step(CollisionWorld& world, const MarbleInput& input, double dt) {
  const MarbleParams& p = params_;
  const double r = p.radius;
  MarbleState& s = state_;
  closest_ = 1e30;
  if (input.jump && s.sinceGround < 0.1) {
    glm::dvec3 n = s.grounded ? s.groundNormal : glm::dvec3(0, 1, 0);
    double vn = glm::dot(s.velocity, n);
    s.velocity += n * (std::max(vn, p.jumpSpeed) - vn);
    s.sinceGround = 1e9;
    s.grounded = false;
  }
  double left = dt;
  int steps = 0;
  while (left > 1e-12 && steps < 100000) {
    double h = std::min(left, p.maxSubstep);
    Contact c = world.contact(s.position, r);
    bool touching = c.distance < r * 1.01;
    glm::dvec3 a(0, -p.gravity, 0);
    glm::dvec3 push = input.push;
    if (touching) {
      // On a surface: the pull along it is a rolling sphere's (5/7), the push lies in its plane.
      glm::dvec3 n = c.normal;
      glm::dvec3 along = a - n * glm::dot(a, n);
      a = n * glm::dot(a, n) + along * (5.0 / 7.0);
      push -= n * glm::dot(push, n);
      a += push * (s.grounded ? p.rollAcceleration : p.airAcceleration);
      glm::dvec3 slide = s.velocity - c.surfaceVelocity;
      slide -= n * glm::dot(slide, n);
      double speed = glm::length(slide);
      if (speed > 1e-9 && c.normal.y > p.groundCos) {
        double resist = std::min(input.brake ? p.brakeDeceleration : p.rollingResistance, speed / h);  // stops, never reverses
        a -= slide / speed * resist;
      }
    } else {
      a += push * p.airAcceleration;
    }
    glm::dvec3 v = (s.velocity + a * h) * std::exp(-p.drag * h);
    // The distance bound: no farther than the clearance, or a quarter radius when touching.
    double reach = std::max(std::min(c.bound, c.distance) - r, 0.25 * r);
    glm::dvec3 move = v * h;
    double len = glm::length(move);
    if (len > reach) {
      h *= reach / len;
      v = (s.velocity + a * h) * std::exp(-p.drag * h);
      move = v * h;
      if (glm::length(move) > reach) move *= reach / glm::length(move);
    }
    s.velocity = v;
    s.position += move;
    left -= h;
    s.sinceGround += h;
    if (Status e = world.setTime(world.time() + h)) (void)e;  // (its errors showed at creation)
    resolveContacts(world);
    ++steps;
  }
  return steps;
}

}  // namespace hybrid
