#pragma once
// The marble's motion against a CollisionWorld: gravity, rolling (a solid sphere's 5/7 of the
// slope's pull), rolling resistance and air drag, restitution, sliding along walls, jumps from the
// ground. Continuous collision: each sub-step moves the centre no farther than its clearance (the
// distance field less the radius) or a quarter radius when touching, then pushes it out of any
// surface along the gradient, so the centre never comes nearer than 3/4 of a radius to a surface and
// cannot pass through a wall or floor of any thickness at any frame time.
#include <glm/glm.hpp>

#include "game/collision_world.h"

namespace hybrid {

struct MarbleInput {
  glm::dvec3 push{0.0};  // wished direction in the world (the camera's, horizontal), length <= 1
  bool jump = false;     // pressed this frame
  bool brake = false;    // on the ground, brought to rest (the goal reached)
};

struct MarbleParams {
  double radius = 0.25;
  double gravity = 9.81;
  double rollAcceleration = 5;   // m/s^2 at full push on the ground
  double airAcceleration = 2.5;  // and in the air
  double rollingResistance = 0.6;  // m/s^2 against the motion on the ground
  double brakeDeceleration = 12;   // m/s^2 against it while braking
  double drag = 0.5;             // 1/s, of the velocity (full push: about 9 m/s at most)
  double restitution = 0.35;     // of the normal speed, for impacts faster than bounceSpeed
  double bounceSpeed = 1.5;
  double jumpSpeed = 4.6;        // m/s along the ground's normal (about 1 m high)
  double groundCos = 0.6;        // a contact is ground when its normal's y is above this
  double maxSubstep = 1.0 / 240; // s: integration accuracy (the distance bound is separate)
};

struct MarbleState {
  glm::dvec3 position{0.0}, velocity{0.0};
  bool grounded = false;
  glm::dvec3 groundNormal{0, 1, 0};
  double sinceGround = 1e9;  // s since the last ground contact (a jump is allowed shortly after)
};

class Marble {
 public:
  explicit Marble(MarbleParams params = {}) : params_(params) {}
  const MarbleParams& params() const { return params_; }
  MarbleState& state() { return state_; }
  const MarbleState& state() const { return state_; }
  // Places it at rest.
  void reset(glm::dvec3 position);
  // Advances dt seconds; the world's time is advanced with it (moving nodes). Returns the number of
  // sub-steps taken.
  int step(CollisionWorld& world, const MarbleInput& input, double dt);
  // The closest the centre came to a surface in the last step, over the radius (tests).
  double closestApproach() const { return closest_; }

 private:
  void resolveContacts(const CollisionWorld& world);
  MarbleParams params_;
  MarbleState state_;
  double closest_ = 1e30;
  glm::dvec3 groundVelocity_{0.0};  // of the ground it stands on: a moving one carries it
};

}  // namespace hybrid
