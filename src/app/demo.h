#pragma once
// What `hybrid demo` runs, in a window or offscreen: the scene, its game (when it has a "game"
// key), the script's events and the per-frame log.
#include <vulkan/vulkan.h>

#include <memory>
#include <optional>
#include <string>

#include "app/demo_script.h"
#include "game/game.h"
#include "scene/scene.h"

namespace hybrid {

struct DemoOptions {
  std::string scenePath, out = "hybrid-demo.png", logPath;
  bool outGiven = false;  // --out: the window writes its last frame there too
  std::string windowOut;  // --window-out: a window run's last frame as the window shows it (the UI over the frame)
  bool headless = false;
  int frames = 0;        // 0: until the window closes (offscreen: one frame)
  int referenceEvery = 0;  // offscreen: every Nth frame also drawn in the reference configuration, its error logged
  double fixedDt = 0;    // s a frame for the simulation; 0: the measured frame time
  VkExtent2D size{1280, 720};  // offscreen
};

class DemoRun {
 public:
  Status start(const Scene& scene, const std::string& scriptPath, const std::string& logPath);
  // Frame `index`: the script's events on top of the window's keys (when given), M's mode switch,
  // then dt seconds of the game.
  // `play` false (the editor): the game waits.
  // Returns the keys it used (the script's and the window's).
  KeyInput advance(int index, double dt, const KeyInput* windowKeys = nullptr, bool play = true);
  // A new game in the current scene (after edits).
  Status restartGame();
  Scene sceneToDraw() const;  // the game's view of the world, or the scene
  // Whether what is drawn changed since the last call other than by its camera (a frame that
  // only moves the camera keeps its temporal history: no value upload).
  bool valuesChanged(const Scene& drawn);
  void logFrame(int index, double frameMs, const nlohmann::json& extra = {}) {
    log_.frame(index, time_, frameMs, game_.get(), scene.settings.mode, extra);
  }
  Status finish() { return log_.finish(); }
  Game* game() { return game_.get(); }
  const KeyInput& keys() const { return keys_; }
  const std::vector<MouseEvent>& mouse() const { return mouse_; }
  const std::optional<VkExtent2D>& resize() const { return resize_; }  // this frame's, from the script

  Scene scene;  // as loaded (the editor edits it); its settings are the game's too

 private:
  std::optional<DemoScript> script_;
  DemoLog log_;
  std::unique_ptr<Game> game_;
  KeyInput keys_;                 // the script's held keys
  std::vector<MouseEvent> mouse_;  // this frame's
  std::optional<VkExtent2D> resize_;
  double time_ = 0;               // simulated seconds
  std::string lastValues_;
};

int runDemoWindow(DemoRun& run, const DemoOptions& options);  // demo_window.cpp

}  // namespace hybrid
