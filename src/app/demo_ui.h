#pragma once
// The demo's ImGui panel: timings, errors, the scene's objects, lights and materials, and settings.
#include <vulkan/vulkan.h>

#include <string>
#include <utility>
#include <vector>

#include "app/scene_editor.h"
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
  std::string configuration;       // quality and its parts, as drawn
  double referencePsnrDb = -1;     // the last frame against the reference render (P), when measured
  double referenceRmse = 0;        // (display-referred: the 8-bit sRGB images)
  double referenceMs = 0;          // what the reference frame took on the GPU
};

struct DemoActions {
  bool edited = false;  // the scene changed: request it
  bool reload = false;  // re-read the scene file
  bool save = false;    // write the scene file
  bool compareWithReference = false;  // render the reference at this camera once and measure the difference
  bool switchMode = false;            // march <-> splat (M)
  bool undo = false, redo = false, duplicate = false, remove = false;  // the selection's (SceneEditor)
};

// The panels edit the editor's scene (SceneEditor::editing()); the caller commits the edits.
DemoActions drawDemoUi(SceneEditor& editor, const std::string& scenePath, const DemoStats& stats,
                       const std::string& error, float& renderScale);

}  // namespace hybrid
