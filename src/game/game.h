#pragma once
// The marble game of `hybrid demo` (the scene key "game"): roll the marble from its start past the
// checkpoints to the goal. States: playing; won (the goal reached: the timer stops); fell (below
// fall_y: after a second it respawns at the last checkpoint passed, the timer running on). The
// camera follows the marble from behind; the keys roll it relative to the camera.
#include <memory>
#include <set>
#include <string>

#include "game/collision_world.h"
#include "game/marble.h"
#include "scene/scene.h"

namespace hybrid {

// Keys held this frame and pressed since the last (names as scripts write them: "W", "SPACE", "UP").
struct KeyInput {
  std::set<std::string> down, pressed;
  bool held(const std::string& k) const { return down.count(k) > 0; }
  bool hit(const std::string& k) const { return pressed.count(k) > 0; }
};

enum class GameState { playing, won, fell };
const char* gameStateName(GameState s);

class Game {
 public:
  // The scene must have a "game" key; errors are the collision world's.
  static Expected<std::unique_ptr<Game>> create(const Scene& scene);

  // One frame of dt seconds: R restarts, Q/E (or the left and right arrows held with no roll)
  // turn the camera, WASD and the arrows roll, SPACE jumps.
  void update(const KeyInput& keys, double dt);
  void restart();
  // Turns the camera about the marble (mouse drags), radians.
  void turn(double yaw) { yaw_ += yaw; }

  // What to draw: the scene at this time (moving nodes), with the marble, the goal's and the
  // checkpoints' markers (drawn only: they do not collide), and the follow camera.
  Scene drawnScene() const;
  Camera camera() const;

  GameState state() const { return state_; }
  double time() const { return clock_; }     // the run's timer (stops when won)
  double worldTime() const { return world_->time(); }
  const MarbleState& marble() const { return marble_.state(); }
  Marble& marbleBody() { return marble_; }
  int checkpointsPassed() const { return checkpoint_ + 1; }
  const GameSpec& spec() const { return spec_; }
  int substepsLastFrame() const { return substeps_; }

 private:
  Game() = default;
  glm::dvec3 forward() const;  // the camera's horizontal forward
  void follow(double k);
  Scene base_;       // as loaded, with the marble's material
  GameSpec spec_;
  int marbleMaterial_ = 0, goalMaterial_ = 0, checkpointMaterial_ = 0, passedMaterial_ = 0;
  std::unique_ptr<CollisionWorld> world_;
  Marble marble_;
  GameState state_ = GameState::playing;
  double clock_ = 0, fellFor_ = 0;
  int checkpoint_ = -1;  // the last passed
  double yaw_ = 0, initialYaw_ = 0;  // camera heading (0: looking down -z)
  glm::dvec3 eye_{0.0}, look_{0.0};  // the smoothed camera
  int substeps_ = 0;
  bool snapCamera_ = true;  // the next update places the camera without easing
};

}  // namespace hybrid
