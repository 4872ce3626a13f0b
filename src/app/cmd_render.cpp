// hybrid render SCENE --size WxH --out FILE.png [--aov NAME=FILE.pfm ...] [--set KEY=VALUE ...]
#include "app/app.h"
#include "core/image_io.h"
#include "render/frame.h"

namespace hybrid {

int cmdRender(const std::vector<std::string>& args) {
  std::string scenePath, out, size = "640x360";
  std::vector<std::string> sets;
  std::vector<std::pair<std::string, std::string>> aovs;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    bool hasValue = i + 1 < args.size();
    if (a == "--size" || a == "--out" || a == "--aov" || a == "--set") {
      if (!hasValue) return usageError(a + " needs a value");
      const std::string& v = args[++i];
      if (a == "--size") size = v;
      else if (a == "--out") out = v;
      else if (a == "--set") sets.push_back(v);
      else {
        size_t eq = v.find('=');
        std::string name = v.substr(0, eq);
        if (eq == std::string::npos || eq + 1 == v.size()) return usageError("--aov expects NAME=FILE.pfm");
        if (name != "depth" && name != "layer" && name != "normal" && name != "steps" && name != "transmittance")
          return usageError("unknown AOV \"" + name + "\" (depth, layer, normal, steps, transmittance)");
        aovs.push_back({name, v.substr(eq + 1)});
      }
    } else if (!a.empty() && a[0] == '-') {
      return usageError("unknown option " + a);
    } else if (scenePath.empty()) {
      scenePath = a;
    } else {
      return usageError("unexpected argument " + a);
    }
  }
  if (scenePath.empty()) return usageError("render needs a SCENE file");
  if (out.empty()) return usageError("render needs --out FILE.png");
  auto wh = parseSize(size);
  if (!wh) return reportError(wh.error());
  auto scene = loadSceneWithOverrides(scenePath, sets);
  if (!scene) return reportError(scene.error());

  auto ctx = createContext();
  if (!ctx) return reportError(ctx.error(), kExitFailure);
  auto frame = Frame::create(**ctx, {uint32_t(wh->first), uint32_t(wh->second)});
  if (!frame) return reportError(frame.error(), kExitFailure);
  if (Status e = (*frame)->setScene(*scene)) return reportError(*e);
  (*frame)->renderOnce();
  FrameOutputs outputs = (*frame)->readback();

  if (Status e = writePng(out, outputs.color)) return reportError(*e, kExitFailure);
  for (auto& [name, path] : aovs) {
    const FloatImage& img = name == "depth" ? outputs.depth : name == "layer" ? outputs.layer
                            : name == "normal" ? outputs.normal : name == "transmittance" ? outputs.transmittance
                                                                                          : outputs.steps;
    if (Status e = writePfm(path, img)) return reportError(*e, kExitFailure);
  }
  return Context::validationMessages > 0 ? kExitFailure : kExitOk;
}

}  // namespace hybrid
