#pragma once
#include <string>

#include "core/error.h"
#include "scene/scene.h"

namespace hybrid {

// Loads a scene file; errors name the file and the JSON pointer of the offending value.
Expected<Scene> loadScene(const std::string& path);
Expected<Scene> parseScene(const std::string& jsonText, const std::string& path);
// Writes the scene back as JSON, as a person writes it: short arrays and small objects on one line
// (paths relative to the scene's file).
std::string sceneToJson(const Scene& scene);

}  // namespace hybrid
