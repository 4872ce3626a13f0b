// hybrid demo [SCENE]: the interactive window; with no display, a headless render to a PNG.
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "app/app.h"
#include "core/image_io.h"
#include "render/frame.h"

namespace hybrid {

int runDemoWindow(const std::string& scenePath, Scene scene);  // demo_window.cpp

static std::string defaultScenePath() {
  // The binary lives in <root>/build; the content in <root>/content.
  for (const char* p : {"content/scenes/default.json", "../content/scenes/default.json"})
    if (std::filesystem::exists(p)) return p;
  return HYBRID_SOURCE_DIR "/content/scenes/default.json";
}

int cmdDemo(const std::vector<std::string>& args) {
  std::string scenePath;
  std::string out = "hybrid-demo.png";
  bool headless = false;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--headless") headless = true;
    else if (args[i] == "--out") {
      if (i + 1 == args.size()) return usageError("--out needs a value");
      out = args[++i];
    }
    else if (!args[i].empty() && args[i][0] == '-') return usageError("unknown option " + args[i]);
    else if (scenePath.empty()) scenePath = args[i];
    else return usageError("unexpected argument " + args[i]);
  }
  if (scenePath.empty()) scenePath = defaultScenePath();
  auto scene = loadSceneWithOverrides(scenePath, {});
  if (!scene) return reportError(scene.error());
  defaultQuality(scene->settings, "interactive");

  bool display = std::getenv("DISPLAY") || std::getenv("WAYLAND_DISPLAY");
  if (display && !headless) return runDemoWindow(scenePath, *scene);

  auto ctx = createContext();
  if (!ctx) return reportError(ctx.error(), kExitFailure);
  auto frame = Frame::create(**ctx, {1280, 720});
  if (!frame) return reportError(frame.error(), kExitFailure);
  if (Status e = (*frame)->setScene(*scene)) return reportError(*e);
  int stride = (*frame)->sampling().stride;
  for (int i = 0; i < stride * stride; ++i) (*frame)->renderOnce();  // (below render scale 1, every phase once)
  if (Status e = writePng(out, (*frame)->readback().color)) return reportError(*e, kExitFailure);
  std::printf("no display: rendered %s headless to %s\n", scenePath.c_str(),
              std::filesystem::absolute(out).lexically_normal().c_str());
  return kExitOk;
}

}  // namespace hybrid
