#include "app/demo.h"

#include "game/animation.h"
#include "scene/scene_json.h"

namespace hybrid {

Status DemoRun::start(const Scene& s, const std::string& scriptPath, const std::string& logPath) {
  scene = s;
  if (!scriptPath.empty()) {
    auto loaded = DemoScript::load(scriptPath);
    if (!loaded) return loaded.error();
    script_ = std::move(*loaded);
  }
  if (scene.game) {
    auto g = Game::create(scene);
    if (!g) return g.error();
    game_ = std::move(*g);
  }
  if (!logPath.empty())
    if (Status e = log_.open(logPath)) return e;
  return {};
}

Status DemoRun::restartGame() {
  if (!scene.game) return {};
  auto g = Game::create(scene);
  if (!g) return g.error();
  game_ = std::move(*g);
  lastValues_.clear();
  return {};
}

KeyInput DemoRun::advance(int index, double dt, const KeyInput* windowKeys, bool play) {
  keys_.pressed.clear();
  mouse_.clear();
  resize_.reset();
  if (script_) script_->apply(index, keys_, mouse_, &resize_);
  KeyInput keys = keys_;
  if (windowKeys) {
    keys.down.insert(windowKeys->down.begin(), windowKeys->down.end());
    keys.pressed.insert(windowKeys->pressed.begin(), windowKeys->pressed.end());
  }
  if (keys.hit("M")) scene.settings.mode = scene.settings.mode == "splat" ? "march" : "splat";
  if (game_ && play) game_->update(keys, dt);
  time_ += dt;
  return keys;
}

Scene DemoRun::sceneToDraw() const {
  if (!game_) return scene;
  Scene s = game_->drawnScene();
  s.settings = scene.settings;
  return s;
}

bool DemoRun::valuesChanged(const Scene& drawn) {
  std::string values;
  if (game_) {
    // The game's frame is its scene at the world's time (when something in it moves), the marble
    // and the checkpoints passed (Game::drawnScene), with these settings: those, not the whole
    // scene written out as JSON every frame (0.5 ms of the CPU that also runs the shaders).
    Scene settings;
    settings.settings = drawn.settings;
    values = sceneToJson(settings);
    double time = sceneAnimates(scene) ? game_->worldTime() : 0.0;
    glm::dvec3 marble = game_->marble().position;
    int passed = game_->checkpointsPassed();
    values.append(reinterpret_cast<const char*>(&time), sizeof time)
        .append(reinterpret_cast<const char*>(&marble), sizeof marble)
        .append(reinterpret_cast<const char*>(&passed), sizeof passed);
  } else {
    Scene s = drawn;
    s.camera = Camera{};
    values = sceneToJson(s);
  }
  if (values == lastValues_) return false;
  lastValues_ = std::move(values);
  return true;
}

}  // namespace hybrid
