#include "game/game.h"

#include <cmath>
#include <functional>

#include "game/animation.h"

namespace hybrid {

const char* gameStateName(GameState s) {
  switch (s) {
    case GameState::playing: return "playing";
    case GameState::won: return "won";
    case GameState::fell: return "fell";
  }
  return "?";
}

static int addMaterial(Scene& scene, const char* name, glm::vec3 color, float metallic, float roughness, glm::vec3 emissive) {
  scene.materials.push_back(Material{name, color, metallic, roughness, emissive});
  return int(scene.materials.size() - 1);
}

Expected<std::unique_ptr<Game>> Game::create(const Scene& scene) {
  if (!scene.game) return Error{scene.path, "", "has no \"game\" key: nothing to play"};
  std::unique_ptr<Game> g(new Game);
  auto world = CollisionWorld::create(scene);
  if (!world) return world.error();
  g->world_ = std::move(*world);
  g->base_ = scene;
  g->spec_ = *scene.game;
  g->marbleMaterial_ = g->spec_.marbleMaterial >= 0
                           ? g->spec_.marbleMaterial
                           : addMaterial(g->base_, "game marble", {0.92f, 0.96f, 1.0f}, 0.0f, 0.03f, glm::vec3(0));
  if (g->spec_.marbleMaterial < 0) g->base_.materials.back().transmission = 1;  // glass, ior 1.5
  g->goalMaterial_ = addMaterial(g->base_, "game goal", {0.2f, 1.0f, 0.3f}, 0, 0.5f, {0.4f, 2.0f, 0.6f});
  g->checkpointMaterial_ = addMaterial(g->base_, "game checkpoint", {1.0f, 0.8f, 0.2f}, 0, 0.5f, {1.5f, 1.1f, 0.2f});
  g->passedMaterial_ = addMaterial(g->base_, "game checkpoint passed", {0.3f, 0.5f, 1.0f}, 0, 0.5f, {0.3f, 0.6f, 1.5f});
  MarbleParams params;
  params.radius = g->spec_.marbleRadius;
  g->marble_ = Marble(params);
  // The camera starts behind the marble, looking towards the first checkpoint (or the goal).
  glm::dvec3 towards = (g->spec_.checkpoints.empty() ? g->spec_.goal.position : g->spec_.checkpoints[0].position) -
                       g->spec_.marbleStart;
  g->initialYaw_ = std::hypot(towards.x, towards.z) > 1e-9 ? std::atan2(towards.x, -towards.z) : 0.0;
  g->restart();
  return g;
}

void Game::restart() {
  state_ = GameState::playing;
  clock_ = fellFor_ = 0;
  checkpoint_ = -1;
  yaw_ = initialYaw_;
  if (Status e = world_->setTime(0)) (void)e;
  marble_.reset(spec_.marbleStart);
  follow(1.0);
}

glm::dvec3 Game::forward() const { return {std::sin(yaw_), 0, -std::cos(yaw_)}; }

void Game::update(const KeyInput& keys, double dt) {
  if (keys.hit("R")) restart();
  dt = std::clamp(dt, 0.0, 0.25);  // a stall (a compile, a breakpoint) is not a leap
  if (keys.held("Q")) yaw_ -= 1.8 * dt;
  if (keys.held("E")) yaw_ += 1.8 * dt;

  MarbleInput in;
  glm::dvec3 f = forward(), right(-f.z, 0, f.x);
  if (keys.held("W") || keys.held("UP")) in.push += f;
  if (keys.held("S") || keys.held("DOWN")) in.push -= f;
  if (keys.held("D") || keys.held("RIGHT")) in.push += right;
  if (keys.held("A") || keys.held("LEFT")) in.push -= right;
  if (glm::length(in.push) > 1e-9) in.push = glm::normalize(in.push);
  in.jump = keys.hit("SPACE");
  if (state_ == GameState::won) in = {}, in.brake = true;  // it comes to rest on the goal
  if (state_ == GameState::fell) {
    fellFor_ += dt;
    if (fellFor_ >= 1.0) {  // respawn where the last checkpoint was passed
      marble_.reset(checkpoint_ >= 0 ? spec_.checkpoints[checkpoint_].position : spec_.marbleStart);
      state_ = GameState::playing;
      snapCamera_ = true;
    }
  }
  // Won: it brakes to a stop, and rests once it has fallen off the world (a goal over nothing).
  bool resting = state_ == GameState::won && marble_.state().position.y < spec_.fallY;
  substeps_ = resting ? 0 : marble_.step(*world_, in, dt);
  if (state_ != GameState::won) clock_ += dt;

  const glm::dvec3 p = marble_.state().position;
  if (state_ == GameState::playing) {
    for (int i = checkpoint_ + 1; i < int(spec_.checkpoints.size()); ++i)
      if (glm::length(p - spec_.checkpoints[i].position) <= spec_.checkpoints[i].radius) checkpoint_ = i;
    if (glm::length(p - spec_.goal.position) <= spec_.goal.radius) state_ = GameState::won;
    else if (p.y < spec_.fallY) state_ = GameState::fell, fellFor_ = 0;
  }

  follow(snapCamera_ ? 1.0 : 1.0 - std::exp(-6.0 * dt));
}

// The follow camera eases (k of the way) towards its place behind the marble; while fallen it
// stays looking at where the marble went over. Within a micrometre it is there: an ease alone
// moves it by less and less for seconds after the marble stops, and the frame then takes every
// frame for a moving camera (no still history; splat mode samples again at each).
void Game::follow(double k) {
  double distance = std::max(2.5, 10.0 * spec_.marbleRadius), height = 0.45 * distance;
  glm::dvec3 focus = state_ == GameState::fell ? look_ : marble_.state().position + glm::dvec3(0, spec_.marbleRadius, 0);
  glm::dvec3 eye = focus - forward() * distance + glm::dvec3(0, height, 0);
  auto ease = [k](glm::dvec3& at, const glm::dvec3& to) { at = glm::length(to - at) * (1.0 - k) < 1e-6 ? to : at + (to - at) * k; };
  ease(eye_, eye);
  ease(look_, focus);
  snapCamera_ = false;
}

Camera Game::camera() const {
  Camera c = base_.camera;
  c.position = eye_;
  c.target = look_;
  c.up = {0, 1, 0};
  return c;
}

static SdfNode ring(glm::dvec3 position, float radius, int material, const std::string& path) {
  SdfNode n;
  n.kind = NodeKind::torus;
  n.position = position;
  n.a = glm::vec4(radius, std::max(0.02f, 0.06f * radius), 0, 0);
  n.material = material;
  n.path = path;
  return n;
}

Scene Game::drawnScene() const {
  Scene s = base_;
  animateScene(s, base_, world_->time());
  // What moves every frame is dynamic: its values stay in the uniform buffer of the baked shaders
  // (each animated node itself: a top-level one moves as a whole, its transform the buffer's).
  std::function<void(SdfNode&)> markMoving = [&](SdfNode& n) {
    n.dynamic = n.animation.any();
    for (SdfNode& c : n.children) markMoving(c);
  };
  for (SdfNode& n : s.sdf) markMoving(n);
  s.camera = camera();
  SdfNode marble;
  marble.kind = NodeKind::sphere;
  marble.position = marble_.state().position;
  marble.a.x = float(spec_.marbleRadius);
  marble.material = marbleMaterial_;
  marble.path = "/game/marble";
  marble.dynamic = true;
  s.sdf.push_back(marble);
  s.sdf.push_back(ring(spec_.goal.position, spec_.goal.radius, goalMaterial_, "/game/goal"));
  // (A checkpoint turns blue when passed: its material is a value of the uniform buffer, so that
  // passing it compiles nothing; a compile left the window drawing with the slower live shaders
  // for seconds.)
  for (size_t i = 0; i < spec_.checkpoints.size(); ++i) {
    s.sdf.push_back(ring(spec_.checkpoints[i].position, spec_.checkpoints[i].radius,
                         int(i) <= checkpoint_ ? passedMaterial_ : checkpointMaterial_,
                         "/game/checkpoints/" + std::to_string(i)));
    s.sdf.back().dynamicMaterial = true;
  }
  return s;
}

}  // namespace hybrid
