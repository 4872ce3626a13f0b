#pragma once
// The demo's ImGui panel: timings, errors, the scene's objects, lights and materials, and settings.
#include <vulkan/vulkan.h>

#include <string>
#include <utility>
#include <vector>

#include "scene/scene.h"

namespace hybrid {

struct DemoStats {
  double frameMs = 0;
  std::vector<std::pair<std::string, double>> passMs;
  VkExtent2D renderSize{};
  bool compiling = false;
  bool baked = false;              // drawing with the values compiled in
  double lastCompileMs = 0;        // worker: glslang + pipeline creation
  double lastSwapMs = 0;           // structural change requested → new pipeline drawing
  double longestFrameDuringMs = 0; // the hitch: the longest frame meanwhile
};

struct DemoActions {
  bool edited = false;  // the scene changed: request it
  bool reload = false;  // re-read the scene file
  bool save = false;    // write the scene file
};

DemoActions drawDemoUi(Scene& scene, const std::string& scenePath, const DemoStats& stats,
                       const std::string& error, float& renderScale);

}  // namespace hybrid
