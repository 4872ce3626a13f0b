// hybrid demo [SCENE]: the interactive window (the marble game when the scene has one); with no
// display or --headless, an offscreen run that writes its last frame to a PNG. Scripted runs
// (--script, --frames, --log, --fixed-dt) work in both.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>

#include "app/app.h"
#include "app/bench.h"
#include "app/demo.h"
#include "core/image_io.h"
#include "render/frame.h"

namespace hybrid {

static std::string contentPath(const std::string& rel) {
  // The binary lives in <root>/build; the content in <root>/content.
  for (std::string p : {"content/" + rel, "../content/" + rel})
    if (std::filesystem::exists(p)) return p;
  return HYBRID_SOURCE_DIR "/content/" + rel;
}

// A number in [lo, hi], all of the text.
static bool parseNumber(const std::string& text, double lo, double hi, double* out) {
  char* end = nullptr;
  double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end || !(v >= lo && v <= hi)) return false;
  *out = v;
  return true;
}

// A scripted run's figures: its median GPU time a frame and the passes' (the largest first), and
// with --reference, the reference's median GPU time and the worst and mean display error of the
// frames compared.
static std::string runSummary(const std::vector<double>& gpuMs, const std::map<std::string, std::vector<double>>& passMs,
                              const std::vector<double>& psnrs, const std::vector<double>& rmses,
                              const std::vector<double>& referenceGpuMs) {
  std::vector<std::pair<double, std::string>> passes;
  for (auto [pass, ms] : passMs) {
    ms.resize(gpuMs.size(), 0.0);
    passes.push_back({median(ms), pass});
  }
  std::sort(passes.rbegin(), passes.rend());
  char line[160];
  std::snprintf(line, sizeof line, "frames %zu: GPU median %.1f ms (", gpuMs.size(), median(gpuMs));
  std::string text = line;
  for (size_t i = 0; i < passes.size() && passes[i].first >= 0.05; ++i) {  // (the passes that ran in most frames)
    std::snprintf(line, sizeof line, "%s%s %.1f", i ? ", " : "", passes[i].second.c_str(), passes[i].first);
    text += line;
  }
  text += ")\n";
  if (psnrs.empty()) return text;
  double worst = *std::min_element(psnrs.begin(), psnrs.end()), mean = 0, worstRmse = *std::max_element(rmses.begin(), rmses.end());
  for (double p : psnrs) mean += p / double(psnrs.size());
  std::snprintf(line, sizeof line,
                "against the reference at %zu frames (its GPU median %.1f ms): PSNR worst %.2f dB, mean %.2f dB; RMSE (sRGB) worst %.4f\n",
                psnrs.size(), median(referenceGpuMs), worst, mean, worstRmse);
  return text + line;
}

// The offscreen run: every frame rendered, the last written to --out.
static int runDemoHeadless(DemoRun& run, const DemoOptions& o) {
  auto ctx = createContext();
  if (!ctx) return reportError(ctx.error(), kExitFailure);
  auto frame = Frame::create(**ctx, o.size);
  if (!frame) return reportError(frame.error(), kExitFailure);
  Frame& f = **frame;
  bool scripted = o.frames > 0;
  // A scripted run's values change every frame: the live variant takes them without a compile.
  Scene first = run.sceneToDraw();
  run.valuesChanged(first);
  if (Status e = f.setScene(first, !scripted)) return reportError(*e);
  if (!scripted) {
    int stride = f.sampling().stride;
    for (int i = 0; i < stride * stride; ++i) f.renderOnce();  // (below render scale 1, every phase once)
  }
  // --reference N: a second frame in the reference configuration draws every Nth frame's scene and
  // camera, so a scripted run reports its speed against its error (as bench does for a camera path).
  std::unique_ptr<Frame> reference;
  if (o.referenceEvery > 0) {
    auto r = Frame::create(**ctx, o.size);
    if (!r) return reportError(r.error(), kExitFailure);
    reference = std::move(*r);
  }
  std::vector<double> gpuMs, psnrs, rmses, referenceGpuMs;
  std::map<std::string, std::vector<double>> passMs;
  double lastMs = 1000.0 / 30;
  for (int i = 0; i < o.frames; ++i) {
    auto start = std::chrono::steady_clock::now();
    run.advance(i, o.fixedDt > 0 ? o.fixedDt : lastMs / 1000);
    if (run.resize()) f.resize(*run.resize());  // (offscreen: the frame itself)
    Scene drawn = run.sceneToDraw();
    if (!run.valuesChanged(drawn)) f.setCamera(drawn.camera);
    else if (Status e = f.requestScene(drawn)) return reportError(*e);
    if (auto e = f.poll()) return reportError(*e);
    f.settle();  // the baked variant once values other than the dynamic nodes' settle, as in the window
    f.renderOnce();
    lastMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    nlohmann::json extra;
    double total = 0;
    for (auto& [pass, ms] : f.passTimes()) {
      std::vector<double>& times = passMs[pass];
      times.resize(size_t(i), 0.0);  // (0 in the frames it did not run)
      times.push_back(ms), total += ms;
      extra["passes_ms"][pass] = std::round(ms * 1000) / 1000;
    }
    gpuMs.push_back(total);
    extra["gpu_ms"] = std::round(total * 1000) / 1000;
    if (drawn.settings.mode == "splat")  // (what the sampler did this frame: why a frame costs what it does)
      extra["splat"] = {{"points", f.splatPoints()}, {"samplings", f.splatSamplings()}, {"sampled_cells", f.splatSampledCells()},
                        {"kept_points", f.splatKeptPoints()}, {"empty_slots", f.splatEmptySlots()}};
    if (reference && i % o.referenceEvery == 0) {
      Scene r = drawn;
      makeReference(r.settings);
      if (Status e = reference->setScene(r, false)) return reportError(*e);
      reference->renderOnce();
      double referenceMs = 0;
      for (auto& [pass, ms] : reference->passTimes()) referenceMs += ms;
      referenceGpuMs.push_back(referenceMs);
      extra["reference_gpu_ms"] = std::round(referenceMs * 1000) / 1000;
      DisplayError d = displayError(reference->readback().color, f.readback().color);
      psnrs.push_back(std::min(d.psnrDb, 99.0)), rmses.push_back(d.rmse);
      extra["psnr_db"] = std::round(psnrs.back() * 100) / 100;
      extra["rmse_srgb"] = std::round(d.rmse * 1e5) / 1e5;
    }
    run.logFrame(i, lastMs, extra);
  }
  if (o.frames > 0) std::printf("%s", runSummary(gpuMs, passMs, psnrs, rmses, referenceGpuMs).c_str());
  if (Status e = run.finish()) return reportError(*e, kExitFailure);
  if (Status e = writePng(o.out, f.readback().color)) return reportError(*e, kExitFailure);
  std::printf("no display: rendered %s headless to %s\n", o.scenePath.c_str(),
              std::filesystem::absolute(o.out).lexically_normal().c_str());
  if (run.game()) std::printf("game: %s after %.2f s\n", gameStateName(run.game()->state()), run.game()->time());
  return Context::validationMessages > 0 ? kExitFailure : kExitOk;
}

int cmdDemo(const std::vector<std::string>& args) {
  DemoOptions o;
  std::string scriptPath;
  auto value = [&](size_t& i) -> const std::string* { return i + 1 < args.size() ? &args[++i] : nullptr; };
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--headless") { o.headless = true; continue; }
    if (a == "--out" || a == "--script" || a == "--frames" || a == "--log" || a == "--fixed-dt" || a == "--size" ||
        a == "--reference" || a == "--window-out") {
      const std::string* v = value(i);
      if (!v) return usageError(a + " needs a value");
      if (a == "--out") o.out = *v, o.outGiven = true;
      else if (a == "--window-out") o.windowOut = *v;
      else if (a == "--script") scriptPath = *v;
      else if (a == "--log") o.logPath = *v;
      else if (a == "--frames") {
        double n;
        if (!parseNumber(*v, 1, 1e7, &n) || n != std::floor(n))
          return usageError("--frames must be a whole number of frames from 1, not \"" + *v + "\"");
        o.frames = int(n);
      } else if (a == "--reference") {
        double n;
        if (!parseNumber(*v, 1, 1e7, &n) || n != std::floor(n))
          return usageError("--reference must be a whole number of frames from 1, not \"" + *v + "\"");
        o.referenceEvery = int(n);
      } else if (a == "--fixed-dt") {
        if (!parseNumber(*v, 1e-4, 1, &o.fixedDt))
          return usageError("--fixed-dt must be seconds a frame in [0.0001, 1], not \"" + *v + "\"");
      } else {
        auto size = parseSize(*v);
        if (!size) return usageError(size.error().what);
        o.size = {uint32_t(size->first), uint32_t(size->second)};
      }
      continue;
    }
    if (!a.empty() && a[0] == '-') return usageError("unknown option " + a);
    if (!o.scenePath.empty()) return usageError("unexpected argument " + a);
    o.scenePath = a;
  }
  if (!scriptPath.empty() && o.frames == 0) return usageError("--script needs --frames N (how many frames to run)");
  if (!o.logPath.empty() && o.frames == 0) return usageError("--log needs --frames N");
  bool display = std::getenv("DISPLAY") || std::getenv("WAYLAND_DISPLAY");
  if (o.referenceEvery > 0 && (o.frames == 0 || (display && !o.headless)))
    return usageError("--reference needs --frames N and an offscreen run (--headless)");
  if (!o.windowOut.empty() && (o.frames == 0 || !display || o.headless))
    return usageError("--window-out needs --frames N and a window (a display, not --headless)");
  if (o.scenePath.empty()) o.scenePath = contentPath("game/course.json");
  auto scene = loadSceneWithOverrides(o.scenePath, {});
  if (!scene) return reportError(scene.error());
  defaultQuality(scene->settings, "interactive");

  DemoRun run;
  if (Status e = run.start(*scene, scriptPath, o.logPath)) return reportError(*e);
  if (display && !o.headless) return runDemoWindow(run, o);
  return runDemoHeadless(run, o);
}

}  // namespace hybrid
