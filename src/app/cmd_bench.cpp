// hybrid bench SCENE [--json] [--size WxH] [--frames N] [--set KEY=VALUE ...]: median GPU ms per pass.
#include <algorithm>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>

#include "app/app.h"
#include "render/frame.h"

namespace hybrid {

static double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

int cmdBench(const std::vector<std::string>& args) {
  std::string scenePath, size = "640x360";
  std::vector<std::string> sets;
  bool json = false;
  int frames = 10;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--json") json = true;
    else if (a == "--size" || a == "--frames" || a == "--set" || a == "--sweep") {
      if (i + 1 >= args.size()) return usageError(a + " needs a value");
      const std::string& v = args[++i];
      if (a == "--size") size = v;
      else if (a == "--set") sets.push_back(v);
      else if (a == "--sweep") return usageError("--sweep is not implemented yet (issue: speed against error)");
      else {
        char* end;
        long n = std::strtol(v.c_str(), &end, 10);
        if (*end || n < 1 || n > 10000) return usageError("--frames must be an integer in [1, 10000]");
        frames = int(n);
      }
    } else if (!a.empty() && a[0] == '-') return usageError("unknown option " + a);
    else if (scenePath.empty()) scenePath = a;
    else return usageError("unexpected argument " + a);
  }
  if (scenePath.empty()) return usageError("bench needs a SCENE file");
  auto wh = parseSize(size);
  if (!wh) return reportError(wh.error());
  auto scene = loadSceneWithOverrides(scenePath, sets);
  if (!scene) return reportError(scene.error());
  auto ctx = createContext();
  if (!ctx) return reportError(ctx.error(), kExitFailure);
  auto frame = Frame::create(**ctx, {uint32_t(wh->first), uint32_t(wh->second)});
  if (!frame) return reportError(frame.error(), kExitFailure);
  if (Status e = (*frame)->setScene(*scene)) return reportError(*e);

  (*frame)->renderOnce();  // warm-up: first-use costs are not the frame's
  std::map<std::string, std::vector<double>> passes;
  std::vector<std::string> order;
  std::vector<double> totals;
  for (int f = 0; f < frames; ++f) {
    (*frame)->renderOnce();
    double total = 0;
    for (auto& [name, ms] : (*frame)->passTimes()) {
      if (!passes.count(name)) order.push_back(name);
      passes[name].push_back(ms);
      total += ms;
    }
    totals.push_back(total);
  }
  FrameOutputs out = (*frame)->readback();
  double steps = 0;
  for (float s : out.steps.pixels) steps += s;
  steps /= double(out.steps.pixels.size());

  nlohmann::ordered_json j;
  j["device"] = (*ctx)->deviceName;
  j["width"] = wh->first;
  j["height"] = wh->second;
  j["frames"] = frames;
  j["passes"] = nlohmann::ordered_json::object();
  for (const std::string& name : order) j["passes"][name] = median(passes[name]);
  j["total_ms"] = median(totals);
  j["steps_per_pixel"] = steps;
  j["pipeline_compile_ms"] = (*frame)->lastCompileMs();
  if (json) {
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    std::printf("%s on %s, %dx%d, median of %d frames\n", scenePath.c_str(), (*ctx)->deviceName.c_str(), wh->first,
                wh->second, frames);
    for (const std::string& name : order) std::printf("  %-10s %8.2f ms\n", name.c_str(), median(passes[name]));
    std::printf("  %-10s %8.2f ms\n  steps/pixel %.2f\n", "total", median(totals), steps);
  }
  return Context::validationMessages > 0 ? kExitFailure : kExitOk;
}

}  // namespace hybrid
