#pragma once
// Scripted demo runs (tests, users' recordings): `--script FILE.json` feeds key and mouse events
// by frame, `--log FILE.jsonl` writes one JSON object per frame.
//   {"events": [{"frame": 0, "down": ["W"]}, {"frame": 90, "up": ["W"]},
//               {"frame": 120, "mouse": [320, 200], "button": "left", "action": "press"},
//               {"frame": 150, "resize": [960, 540]}]}
#include <cstdio>
#include <map>
#include <vulkan/vulkan.h>

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"
#include "game/game.h"

namespace hybrid {

struct MouseEvent {
  double x = 0, y = 0;   // window pixels from the top left
  std::string button;    // "left", "right", "middle"
  std::string action;    // "press", "release", "move"
};

// The key names a script may use (also what the window's keys are called).
const std::vector<std::string>& scriptKeyNames();

class DemoScript {
 public:
  // Errors name the file and the JSON pointer of the bad value.
  static Expected<DemoScript> load(const std::string& path);
  // The held keys after frame `frame`'s events, and those pressed by them; mouse events of the
  // frame; its resize (the window's size, or an offscreen run's frame), if any.
  void apply(int frame, KeyInput& keys, std::vector<MouseEvent>& mouse, std::optional<VkExtent2D>* resize = nullptr) const;
  int lastFrame() const { return events_.empty() ? 0 : events_.rbegin()->first; }

 private:
  struct Events {
    std::vector<std::string> down, up;
    std::vector<MouseEvent> mouse;
    std::optional<VkExtent2D> resize;
  };
  std::map<int, Events> events_;
};

// One line per frame, into FILE.jsonl.tmp, renamed to FILE.jsonl by finish(): a run that fails
// leaves no half-written log.
class DemoLog {
 public:
  ~DemoLog();
  Status open(const std::string& path);
  // `extra`: keys added after the others (an offscreen run's GPU time, a reference's error).
  void frame(int index, double time, double frameMs, const Game* game, const std::string& mode,
             const nlohmann::json& extra = {});
  Status finish();

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
};

}  // namespace hybrid
