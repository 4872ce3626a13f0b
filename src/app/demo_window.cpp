// The demo window: placeholder until the GLFW + ImGui front end lands in this file.
#include "app/app.h"

namespace hybrid {
int runDemoWindow(const std::string& scenePath, Scene) {
  return reportError(Error{scenePath, "", "the interactive window is not built yet; use --headless"}, kExitFailure);
}
}  // namespace hybrid
