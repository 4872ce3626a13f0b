// hybrid: a raster + ray-march engine. The subcommands are DESIGN.md's command line.
#include <cstdio>
#include <algorithm>
#include <cstring>
#include <exception>
#include <regex>

#include "app/app.h"
#include "core/log.h"
#include "scene/scene_json.h"

namespace hybrid {

// One line, printable: control bytes and non-ASCII from a broken file are escaped as \xNN.
static std::string printable(const std::string& text) {
  std::string out;
  for (unsigned char c : text) {
    if (c == '\n' || c == '\t') out += ' ';
    else if (c < 0x20 || c >= 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", c);
      out += buf;
    } else out += char(c);
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

int reportError(const Error& e, int code) {
  std::fprintf(stderr, "error: %s\n", printable(e.message()).c_str());
  return code;
}

int usageError(const std::string& what) {
  std::fprintf(stderr, "error: %s (see `hybrid --help`)\n", what.c_str());
  return kExitBadInput;
}

Expected<Scene> loadSceneWithOverrides(const std::string& path, const std::vector<std::string>& sets) {
  auto scene = loadScene(path);
  if (!scene) return scene.error();
  for (const std::string& kv : sets) {
    size_t eq = kv.find('=');
    if (eq == std::string::npos) return Error{"--set", kv, "expected KEY=VALUE"};
    if (Status e = setSetting(scene->settings, kv.substr(0, eq), kv.substr(eq + 1))) return Error{"--set", e->where, e->what};
  }
  return scene;
}

Expected<std::pair<int, int>> parseSize(const std::string& text) {
  std::smatch m;
  static const std::regex re(R"((\d{1,5})x(\d{1,5}))");
  if (!std::regex_match(text, m, re)) return Error{"--size", text, "expected WxH, e.g. 640x360"};
  int w = std::stoi(m[1]), h = std::stoi(m[2]);
  if (w < 1 || h < 1 || w > 8192 || h > 8192) return Error{"--size", text, "each side must be in [1, 8192]"};
  return std::make_pair(w, h);
}

Expected<std::unique_ptr<Context>> createContext(bool window) {
  ContextOptions options;
  options.validation = validationRequestedByEnvironment();
  options.window = window;
  auto ctx = Context::create(options);
  if (!ctx) return ctx.error();
  return std::unique_ptr<Context>(*ctx);
}

}  // namespace hybrid

// Each command's usage: its synopsis (in `hybrid --help`) and what its options mean (in
// `hybrid COMMAND --help`).
struct CommandUsage {
  const char* name;
  const char* synopsis;
  const char* details;
};
static const CommandUsage kCommands[] = {
    {"demo", "  hybrid demo   [SCENE] [--headless] [--out FILE.png] [--size WxH]   the game, the editor; a PNG without a display\n"
             "                [--script FILE.json --frames N] [--log FILE.jsonl] [--fixed-dt S] [--reference N]   scripted runs\n",
     "Opens SCENE (content/game/course.json, the marble course, when none) in a window, quality=interactive\n"
     "unless the scene says otherwise. A scene with a \"game\" key is played; Tab switches play and edit.\n"
     "With no display, or --headless, runs offscreen and writes the last frame to --out (hybrid-demo.png).\n"
     "  --size WxH          the offscreen frame (1280x720)\n"
     "  --script FILE.json  key, mouse and resize events by frame: {\"events\": [{\"frame\": 0, \"down\": [\"W\"]}, ...]}\n"
     "  --frames N          run N frames, then exit (needed by --script and --log)\n"
     "  --log FILE.jsonl    one JSON object per frame: frame, time, frame_ms, state, marble, mode (splat mode: splat)\n"
     "  --fixed-dt S        the simulation advances S seconds a frame, whatever the frame took\n"
     "  --window-out FILE.png  a window run's last frame as the window shows it, the UI over the frame\n"
     "  --reference N       offscreen: every Nth frame also drawn in the reference configuration; the log\n"
     "                      gets psnr_db, rmse_srgb and reference_gpu_ms of those frames (gpu_ms, passes_ms of every\n"
     "                      frame), and the run ends with its GPU median per pass and its worst and mean error\n"
     "Play: WASD/arrows roll, Space jumps, Q/E or a right drag turn, R restarts, M marches or splats, F1 the keys.\n"
     "Edit: a click selects, the gizmo moves, rotates (rings) or scales (1, 2, 3) on world or local axes (L),\n"
     "Ctrl+Z/Ctrl+Y undo and redo, Ctrl+D duplicates, Delete removes, N adds a sphere, Ctrl+S saves;\n"
     "WASD/QE fly, Shift faster, right mouse looks, P compares with the reference.\n"},
    {"render", "  hybrid render SCENE --size WxH --out FILE.png [--aov NAME=FILE.pfm ...] [--set KEY=VALUE ...]\n",
     "Renders SCENE once, quality=reference unless the scene or --set says otherwise.\n"
     "  --size WxH            output size, each side 1 to 8192 (640x360)\n"
     "  --out FILE.png        the image, written whole or not at all\n"
     "  --aov NAME=FILE.pfm   also an AOV: depth, layer, normal, steps, transmittance\n"
     "  --set KEY=VALUE       a setting (hybrid inspect --settings lists them)\n"},
    {"inspect", "  hybrid inspect FILE [--json]                 what a scene file holds, or why it is invalid\n"
                "  hybrid inspect --settings                    every setting, its values and what it does\n",
     "FILE is a scene (.json), a glTF file (.gltf, .glb) or an OpenVDB file (.vdb); --json prints it as JSON.\n"},
    {"bench", "  hybrid bench  SCENE [--json] [--size WxH] [--frames N] [--hitch] [--set KEY=VALUE ...]\n"
              "                [--sweep PARAM=A:B:N[:log] [--methods enhanced,plain] [--csv FILE]]\n"
              "                [--compare KEY=VALUE ...]   the same scene with those settings as a baseline\n"
              "                [--bake]                    bake the meshes' distance fields afresh and time it\n"
              "                [--out FILE.png]            the last timed frame\n"
              "                [--path orbit:DEGREES|fly:METRES|FILE.json]  the timed frames move the camera\n"
              "                [--lighting-variants]       each tiled lighting variant's draw timed apart (a diagnostic)\n",
     "Times SCENE's passes (quality=interactive unless the scene or --set says otherwise) and measures its\n"
     "error against the reference image of the same camera. Speed is a ratio against a baseline run in the\n"
     "same process (--compare), never an absolute bound.\n"},
};

static std::string usage() {
  std::string text = "usage:\n";
  for (const CommandUsage& c : kCommands) text += c.synopsis;
  text += "  demo and bench use quality=interactive, render quality=reference, unless the scene or --set says\n"
          "AOVs: depth, layer, normal, steps, transmittance. Settings: hybrid inspect --settings\n"
          "Each command's own: hybrid COMMAND --help\n";
  return text;
}

int main(int argc, char** argv) {
  using namespace hybrid;
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    std::fputs(usage().c_str(), args.empty() ? stderr : stdout);
    return args.empty() ? kExitBadInput : kExitOk;
  }
  std::string command = args[0];
  args.erase(args.begin());
  for (const CommandUsage& c : kCommands)
    if (command == c.name && std::find_if(args.begin(), args.end(), [](const std::string& a) { return a == "--help" || a == "-h"; }) != args.end()) {
      std::printf("usage:\n%s%s", c.synopsis, c.details);
      return kExitOk;
    }
  try {
    if (command == "render") return cmdRender(args);
    if (command == "inspect") return cmdInspect(args);
    if (command == "bench") return cmdBench(args);
    if (command == "demo") return cmdDemo(args);
  } catch (const std::exception& e) {  // a bug, not bad input: still one line and a clean exit
    std::fprintf(stderr, "error: internal: %s\n", e.what());
    return kExitFailure;
  }
  return usageError("unknown command \"" + command + "\"");
}
