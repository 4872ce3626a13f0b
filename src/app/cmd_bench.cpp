// hybrid bench SCENE [--json] [--size WxH] [--frames N] [--set KEY=VALUE ...] [--hitch] [--lighting-variants]
//              [--sweep PARAM=A:B:N[:log] [--methods M,M] [--csv FILE]] [--compare KEY=VALUE ...]:
//              median GPU ms per pass.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <glm/gtc/matrix_transform.hpp>
#include <optional>
#include <cstdio>
#include <map>
#include <sstream>
#include <nlohmann/json.hpp>

#include "app/app.h"
#include "app/bench.h"
#include "core/file_io.h"
#include "render/frame.h"

namespace hybrid {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  double at = std::clamp(q, 0.0, 1.0) * double(v.size() - 1);
  size_t i = size_t(at);
  return i + 1 < v.size() ? v[i] + (at - double(i)) * (v[i + 1] - v[i]) : v[i];
}

std::vector<FrameTiming> timeFramesInterleaved(const std::vector<Frame*>& frames, int count,
                                              const std::function<void(int, size_t)>& before,
                                              const std::function<void(int, size_t)>& after) {
  std::vector<FrameTiming> timings(frames.size());
  for (size_t k = 0; k < frames.size(); ++k) {
    int stride = frames[k]->sampling().stride;
    for (int i = 0; i < std::max(1, stride * stride); ++i) {  // warm-up
      frames[k]->renderOnce();
      for (auto& [name, ms] : frames[k]->passTimes())
        if (i == 0 && name.size() > 5 && name.compare(name.size() - 5, 5, "_maps") == 0) timings[k].builds.push_back({name, ms});
    }
  }
  struct Samples {
    std::map<std::string, std::vector<double>> passes;
    std::vector<std::string> order;
    std::vector<double> totals;
  };
  std::vector<Samples> samples(frames.size());
  for (int f = 0; f < count; ++f)
    for (size_t k = 0; k < frames.size(); ++k) {
      if (before) before(f, k);
      frames[k]->renderOnce();
      if (after) after(f, k);
      Samples& s = samples[k];
      double total = 0;
      for (auto& [name, ms] : frames[k]->passTimes()) {
        if (!s.passes.count(name)) s.order.push_back(name);
        s.passes[name].push_back(ms);
        total += name.find('[') == std::string::npos ? ms : 0.0;  // (PASS[...]: timed within PASS, counted there)
      }
      s.totals.push_back(total);
    }
  for (size_t k = 0; k < frames.size(); ++k) {
    for (const std::string& name : samples[k].order) timings[k].passes.push_back({name, median(samples[k].passes[name])});
    timings[k].totalMs = median(samples[k].totals);
    timings[k].frameMs = samples[k].passes;
    timings[k].frameTotals = samples[k].totals;
  }
  return timings;
}

FrameTiming timeFrames(Frame& frame, int frames, const std::function<void(int)>& before,
                       const std::function<void(int)>& after) {
  return timeFramesInterleaved(
      {&frame}, frames, [&](int f, size_t) { if (before) before(f); }, [&](int f, size_t) { if (after) after(f); })[0];
}

DisplayError displayError(const Rgba8Image& reference, const Rgba8Image& image) {
  double sum = 0;
  size_t n = 0;
  for (size_t i = 0; i < reference.pixels.size() && i < image.pixels.size(); ++i) {
    if (i % 4 == 3) continue;
    double d = (double(image.pixels[i]) - reference.pixels[i]) / 255.0;
    sum += d * d;
    ++n;
  }
  DisplayError e;
  e.rmse = n ? std::sqrt(sum / double(n)) : 0;
  e.psnrDb = e.rmse > 0 ? -20.0 * std::log10(e.rmse) : INFINITY;
  return e;
}

// A camera path file (see bench.h); its errors name the file and the JSON path.
static Expected<CameraPath> readCameraPath(const std::string& file) {
  auto text = readTextFile(file);
  if (!text) return text.error();
  CameraPath p;
  p.kind = CameraPath::Kind::file;
  p.text = file;
  nlohmann::json j = nlohmann::json::parse(*text, nullptr, false);
  if (j.is_discarded()) return Error{file, "", "not valid JSON"};
  if (!j.is_object() || !j.contains("cameras") || !j["cameras"].is_array() || j["cameras"].size() < 2)
    return Error{file, "/cameras", "must be an array of at least two cameras"};
  for (size_t i = 0; i < j["cameras"].size(); ++i) {
    const auto& c = j["cameras"][i];
    glm::dvec3 v[2];
    const char* keys[] = {"position", "target"};
    for (int k = 0; k < 2; ++k) {
      const auto* a = c.is_object() && c.contains(keys[k]) ? &c[keys[k]] : nullptr;
      bool ok = a && a->is_array() && a->size() == 3;
      for (int e = 0; ok && e < 3; ++e) ok = (*a)[e].is_number() && std::isfinite((*a)[e].get<double>());
      if (!ok) return Error{file, "/cameras/" + std::to_string(i) + "/" + keys[k], "must be three finite numbers"};
      v[k] = {(*a)[0].get<double>(), (*a)[1].get<double>(), (*a)[2].get<double>()};
    }
    if (glm::length(v[1] - v[0]) < 1e-9)
      return Error{file, "/cameras/" + std::to_string(i) + "/target", "must differ from the position"};
    p.keys.push_back({v[0], v[1]});
  }
  return p;
}

Expected<CameraPath> parseCameraPath(const std::string& text) {
  if (text.size() > 5 && text.substr(text.size() - 5) == ".json") return readCameraPath(text);
  CameraPath p;
  p.text = text;
  size_t colon = text.find(':');
  std::string kind = text.substr(0, colon);
  char* end = nullptr;
  std::string amount = colon == std::string::npos ? "" : text.substr(colon + 1);
  p.amount = std::strtod(amount.c_str(), &end);
  if (amount.empty() || *end || !std::isfinite(p.amount) || std::abs(p.amount) > 1e6 || (kind != "orbit" && kind != "fly"))
    return Error{"", "--path " + text, "expected orbit:DEGREES, fly:METRES or FILE.json"};
  p.kind = kind == "orbit" ? CameraPath::Kind::orbit : CameraPath::Kind::fly;
  return p;
}

Camera cameraOnPath(const CameraPath& path, const Camera& start, int frame, int frames) {
  double f = double(frame + 1) / double(std::max(1, frames));  // the warm-up frames are at the start
  Camera c = start;
  if (path.kind == CameraPath::Kind::orbit) {
    glm::dmat4 r = glm::rotate(glm::dmat4(1.0), glm::radians(path.amount * f), glm::normalize(glm::dvec3(start.up)));
    c.position = start.target + glm::dvec3(r * glm::dvec4(start.position - start.target, 0.0));
  } else if (path.kind == CameraPath::Kind::file) {
    // Key k at frame (k / (keys - 1)) of the path, the first at the warm-up's.
    double along = f * double(path.keys.size() - 1);
    size_t k = std::min(size_t(along), path.keys.size() - 2);
    double u = along - double(k);
    c.position = glm::mix(path.keys[k].first, path.keys[k + 1].first, u);
    c.target = glm::mix(path.keys[k].second, path.keys[k + 1].second, u);
  } else if (path.kind == CameraPath::Kind::fly) {
    glm::dvec3 forward = glm::normalize(start.target - start.position) * (path.amount * f);
    c.position += forward;
    c.target += forward;
  }
  return c;
}

double meanOf(const FloatImage& image) {
  double sum = 0;
  for (float v : image.pixels) sum += v;
  return image.pixels.empty() ? 0 : sum / double(image.pixels.size());
}

// A structural change while drawing, as in the demo: live pipelines draw frames back to back; a
// sphere is added; the worker compiles while the old pipeline keeps drawing. Reports the time from
// the request to the first frame with the new pipeline, and the frame times before and meanwhile.
static std::optional<nlohmann::ordered_json> measureStructureChange(Frame& frame, Scene scene) {
  using clock = std::chrono::steady_clock;
  if (frame.setScene(scene, false)) return std::nullopt;
  auto timedFrame = [&] {
    auto t0 = clock::now();
    frame.renderOnce();
    return std::chrono::duration<double, std::milli>(clock::now() - t0).count();
  };
  std::vector<double> before;
  for (int i = 0; i < 5; ++i) before.push_back(timedFrame());
  SdfNode sphere;
  sphere.kind = NodeKind::sphere;
  sphere.a.x = 0.3f;
  sphere.position = scene.camera.target;
  scene.sdf.push_back(sphere);
  auto start = clock::now();
  if (frame.requestScene(scene) || !frame.compiling()) return std::nullopt;
  double longest = 0;
  int during = 0;
  while (frame.compiling()) {
    if (frame.poll()) return std::nullopt;
    if (!frame.compiling()) break;
    longest = std::max(longest, timedFrame());
    ++during;
  }
  double first = timedFrame();  // the first frame with the new pipeline
  double total = std::chrono::duration<double, std::milli>(clock::now() - start).count();
  nlohmann::ordered_json h;
  h["request_to_new_pipeline_drawn_ms"] = total;
  h["compile_ms"] = frame.lastCompileMs();
  h["frame_ms_before"] = median(before);
  h["frames_drawn_meanwhile"] = during;
  h["longest_frame_meanwhile_ms"] = longest;
  h["first_new_frame_ms"] = first;
  return h;
}

// `--compare KEY=VALUE ...`: the same scene with those settings (a baseline), drawn by a second
// frame in the same process, its frames interleaved with this one's (on a shared machine the
// noise then falls on both alike); the ratios baseline / this, and this image's errors against
// the baseline's.
static Expected<Scene> baselineScene(const Scene& scene, const std::vector<std::string>& sets) {
  Scene baseline = scene;
  for (const std::string& kv : sets) {
    size_t eq = kv.find('=');
    if (eq == std::string::npos) return Error{"", "--compare " + kv, "expected KEY=VALUE"};
    if (Status e = setSetting(baseline.settings, kv.substr(0, eq), kv.substr(eq + 1)))
      return Error{"", "--compare " + kv, e->what};
  }
  return baseline;
}

static nlohmann::ordered_json compareWithBaseline(Frame& frame, const std::vector<std::string>& sets,
                                                  const FrameTiming& t, const FrameTiming& timing,
                                                  const FrameOutputs& out) {
  FrameOutputs base = frame.readback();
  nlohmann::ordered_json j, b;
  j["set"] = sets;
  b["passes"] = nlohmann::ordered_json::object();
  for (auto& [name, ms] : t.passes) b["passes"][name] = ms;
  b["total_ms"] = t.totalMs;
  b["steps_per_pixel"] = meanOf(base.steps);
  b["evals_per_pixel"] = meanOf(base.evals);
  b["pipeline_compile_ms"] = frame.lastCompileMs();
  j["baseline"] = b;
  // Each ratio is the median over the frame pairs of baseline / this (frame f of each drawn one after
  // the other: a burst of load on the shared machine falls on both of a pair), with its quartiles;
  // the ratio of the two medians where a pass was not timed in every frame of both.
  auto ratio = [](double a, double b) { return b > 0 ? a / b : 0.0; };
  nlohmann::ordered_json r, spread;
  auto paired = [&](const std::string& key, const std::vector<double>* a, const std::vector<double>* b, double medianA,
                    double medianB) {
    if (!a || !b || a->size() != b->size() || a->empty()) {
      r[key] = ratio(medianA, medianB);
      return;
    }
    std::vector<double> pairs;
    for (size_t f = 0; f < a->size(); ++f) pairs.push_back(ratio((*a)[f], (*b)[f]));
    r[key] = median(pairs);
    spread[key] = {quantile(pairs, 0.25), quantile(pairs, 0.75)};
  };
  auto framesOf = [](const FrameTiming& ft, const std::string& name) -> const std::vector<double>* {
    auto it = ft.frameMs.find(name);
    return it == ft.frameMs.end() ? nullptr : &it->second;
  };
  paired("total_ms", &t.frameTotals, &timing.frameTotals, t.totalMs, timing.totalMs);
  for (auto& [name, ms] : t.passes)
    for (auto& [mine, myMs] : timing.passes)
      if (name == mine && (name == "sdf" || name == "lighting" || name == "resolve"))
        paired(name + "_ms", framesOf(t, name), framesOf(timing, name), ms, myMs);
  // The SDF layer's primary visibility, frame by frame: the cone prepass, the splat and the SDF pass
  // (the march, or the splat's resolve), whichever a run has (--compare mode=march against splat).
  auto primary = [&](const FrameTiming& ft, std::vector<double>& frames) {
    frames.assign(ft.frameTotals.size(), 0.0);
    for (const char* name : {"cone", "splat", "sdf"}) {
      const std::vector<double>* f = framesOf(ft, name);
      if (!f) continue;  // (a pass the run does not have)
      if (f->size() != frames.size()) return false;
      for (size_t i = 0; i < frames.size(); ++i) frames[i] += (*f)[i];
    }
    return !frames.empty();
  };
  std::vector<double> basePrimary, thisPrimary;
  if (primary(t, basePrimary) && primary(timing, thisPrimary))
    paired("primary_ms", &basePrimary, &thisPrimary, median(basePrimary), median(thisPrimary));
  r["evals_per_pixel"] = ratio(meanOf(base.evals), meanOf(out.evals));
  j["ratios"] = r;
  j["ratio_quartiles"] = spread;
  j["errors"] = imageErrors(base, out);
  return j;
}

int cmdBench(const std::vector<std::string>& args) {
  std::string scenePath, size = "640x360", sweep, methods, outPath, pathText;
  std::vector<std::string> sets, baselineSets;
  bool json = false, hitch = false, framesGiven = false, bake = false, lightingVariants = false;
  SweepOptions sweepOptions;
  int frames = 10;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--json") json = true;
    else if (a == "--hitch") hitch = true;
    else if (a == "--bake") bake = true;
    else if (a == "--lighting-variants") lightingVariants = true;
    else if (a == "--size" || a == "--frames" || a == "--set" || a == "--sweep" || a == "--csv" || a == "--methods" ||
               a == "--compare" || a == "--out" || a == "--path") {
      if (i + 1 >= args.size()) return usageError(a + " needs a value");
      const std::string& v = args[++i];
      if (a == "--size") size = v;
      else if (a == "--set") sets.push_back(v);
      else if (a == "--sweep") sweep = v;
      else if (a == "--csv") sweepOptions.csvPath = v;
      else if (a == "--methods") methods = v;
      else if (a == "--compare") baselineSets.push_back(v);
      else if (a == "--out") outPath = v;
      else if (a == "--path") pathText = v;
      else {
        char* end;
        long n = std::strtol(v.c_str(), &end, 10);
        if (*end || n < 1 || n > 10000) return usageError("--frames must be an integer in [1, 10000]");
        frames = int(n);
        framesGiven = true;
      }
    } else if (!a.empty() && a[0] == '-') return usageError("unknown option " + a);
    else if (scenePath.empty()) scenePath = a;
    else return usageError("unexpected argument " + a);
  }
  if (scenePath.empty()) return usageError("bench needs a SCENE file");
  if (sweep.empty() && (!sweepOptions.csvPath.empty() || !methods.empty()))
    return usageError("--csv and --methods go with --sweep");
  if (!sweep.empty()) {
    auto spec = parseSweep(sweep);
    if (!spec) return usageError(spec.error().where + ": " + spec.error().what);
    sweepOptions.spec = *spec;
    sweepOptions.frames = framesGiven ? frames : 5;
    if (!methods.empty()) {
      sweepOptions.methods.clear();
      std::stringstream ss(methods);
      for (std::string m; std::getline(ss, m, ',');) {
        RenderSettings probe;
        if (setSetting(probe, "sdf.method", m)) return usageError("--methods: unknown method " + m + " (enhanced, plain)");
        sweepOptions.methods.push_back(m);
      }
      if (sweepOptions.methods.empty()) return usageError("--methods needs at least one method");
    }
  }
  for (const std::string& kv : baselineSets) {
    RenderSettings probe;
    size_t eq = kv.find('=');
    if (eq == std::string::npos) return usageError("--compare " + kv + ": expected KEY=VALUE");
    if (Status e = setSetting(probe, kv.substr(0, eq), kv.substr(eq + 1)))
      return usageError("--compare " + kv + ": " + e->what);
  }
  CameraPath path;
  if (!pathText.empty()) {
    auto p = parseCameraPath(pathText);
    if (!p && !p.error().file.empty()) return reportError(p.error());  // a path file's
    if (!p) return usageError(p.error().where + ": " + p.error().what);
    path = *p;
  }
  auto wh = parseSize(size);
  if (!wh) return reportError(wh.error());
  auto scene = loadSceneWithOverrides(scenePath, sets);
  if (!scene) return reportError(scene.error());
  defaultQuality(scene->settings, "interactive");
  if (path.kind == CameraPath::Kind::file)  // the warm-up stands at the path's first camera
    scene->camera.position = path.keys[0].first, scene->camera.target = path.keys[0].second;
  auto ctx = createContext();
  if (!ctx) return reportError(ctx.error(), kExitFailure);
  auto frame = Frame::create(**ctx, {uint32_t(wh->first), uint32_t(wh->second)});
  if (!frame) return reportError(frame.error(), kExitFailure);
  if (Status e = (*frame)->setScene(*scene)) return reportError(*e);
  (*frame)->timeLightingVariants(lightingVariants);

  // Against the reference configuration at every timed frame's camera (when this is not it).
  Sampling sampling = (*frame)->sampling();
  std::unique_ptr<Frame> referenceFrame;
  if (!sampling.reference() || sampling.conePrepass) {  // (the cone moves where rays stop within the epsilon)
    Scene reference = *scene;
    makeReference(reference.settings);
    auto r = Frame::create(**ctx, {uint32_t(wh->first), uint32_t(wh->second)});
    if (!r) return reportError(r.error(), kExitFailure);
    referenceFrame = std::move(*r);
    if (Status e = referenceFrame->setScene(reference)) return reportError(*e);
  }
  std::vector<DisplayError> errors;
  Rgba8Image referenceImage;
  auto cameraAt = [&](int f) { return cameraOnPath(path, scene->camera, f, frames); };
  auto compareFrame = [&](int f) {
    if (!referenceFrame) return;
    if (referenceImage.pixels.empty() || path.kind != CameraPath::Kind::still) {
      referenceFrame->setCamera(cameraAt(f));
      referenceFrame->renderOnce();
      referenceImage = referenceFrame->readback().color;
    }
    errors.push_back(displayError(referenceImage, (*frame)->readback().color));

  };
  std::unique_ptr<Frame> baselineFrame;
  std::vector<Frame*> timed = {frame->get()};
  if (!baselineSets.empty()) {
    auto baseline = baselineScene(*scene, baselineSets);
    if (!baseline) return reportError(baseline.error());
    auto b = Frame::create(**ctx, {uint32_t(wh->first), uint32_t(wh->second)});
    if (!b) return reportError(b.error(), kExitFailure);
    baselineFrame = std::move(*b);
    if (Status e = baselineFrame->setScene(*baseline)) return reportError(*e);
    timed.push_back(baselineFrame.get());
  }
  std::vector<FrameTiming> timings = timeFramesInterleaved(
      timed, frames, [&](int f, size_t k) { timed[k]->setCamera(cameraAt(f)); },
      [&](int f, size_t k) { if (k == 0) compareFrame(f); });
  const FrameTiming& timing = timings[0];
  FrameOutputs out = (*frame)->readback();
  double steps = meanOf(out.steps), evals = meanOf(out.evals);
  if (!outPath.empty())
    if (Status e = writePng(outPath, out.color)) return reportError(*e, kExitFailure);

  nlohmann::ordered_json j;
  j["device"] = (*ctx)->deviceName;
  j["width"] = wh->first;
  j["height"] = wh->second;
  j["frames"] = frames;
  j["passes"] = nlohmann::ordered_json::object();
  for (auto& [name, ms] : timing.passes) j["passes"][name] = ms;
  if (!timing.builds.empty()) {
    j["built_once"] = nlohmann::ordered_json::object();
    for (auto& [name, ms] : timing.builds) j["built_once"][name] = ms;
  }
  if (size_t bytes = (*frame)->meshLightMapBytes(); bytes > 8) j["mesh_light_map_mib"] = double(bytes) / 1048576.0;
  j["total_ms"] = timing.totalMs;
  j["steps_per_pixel"] = steps;
  j["evals_per_pixel"] = evals;
  if (!scene->volumes.empty()) {
    j["cloud_reads_per_pixel"] = meanOf(out.cloudReads);
    j["cloud_voxel_reads_per_pixel"] = meanOf(out.cloudVoxelReads);
  }
  if (scene->settings.mode == "splat")
    j["splat"] = {{"points", (*frame)->splatPoints()}, {"dropped_points", (*frame)->splatPointsDropped()},
                  {"dropped_cells", (*frame)->splatCellsDropped()}, {"samplings", (*frame)->splatSamplings()},
                  {"sampled_cells", (*frame)->splatSampledCells()}, {"kept_points", (*frame)->splatKeptPoints()},
                  {"empty_slots", (*frame)->splatEmptySlots()}};
  // The lighting's tiles per variant of its shader: with the meshes' fields, with reflection rays.
  // (Fields: of every instance or of one, LIGHTING_VARIANT_ONE_MESH, and their shadows from the light
  // maps alone, LIGHTING_VARIANT_MAPS_ONLY, counted apart too.)
  auto tiles = (*frame)->lightingTiles();
  auto countOf = [&](int has, int lacks) {
    uint32_t n = 0;
    for (int v = 0; v < LIGHTING_VARIANTS; ++v) n += (v & has) == has && !(v & lacks) ? tiles[v] : 0;
    return n;
  };
  const int F = LIGHTING_VARIANT_FIELDS, R = LIGHTING_VARIANT_REFLECTIONS;
  if (uint32_t all = std::accumulate(tiles.begin(), tiles.end(), 0u); all > 0)
    j["lighting_tiles"] = {{"fields_and_reflections", countOf(F | R, 0)}, {"fields", countOf(F, R)},
                           {"reflections", countOf(R, F)}, {"neither", countOf(0, F | R)},
                           {"one_mesh", countOf(F | LIGHTING_VARIANT_ONE_MESH, 0)}, {"maps_only", countOf(F | LIGHTING_VARIANT_MAPS_ONLY, 0)}};
  // The resolve's share of them: tiles with a marched reflection (blurred), and the rest.
  if (auto resolve = (*frame)->resolveTiles(); resolve[0] + resolve[1] > 0)
    j["resolve_tiles"] = {{"blurred", resolve[0]}, {"plain", resolve[1]}};
  // The temporal pass's tiles by list: the sky's, then the surfaces' by whether something there
  // moved and whether a mesh is there.
  if (auto temporal = (*frame)->temporalTiles(); std::accumulate(temporal.begin(), temporal.end(), 0u) > 0) {
    auto list = [&](int bits) { return temporal[TILES_SURFACE + bits - 1]; };
    j["temporal_tiles"] = {{"sky", temporal[TILES_SKY - 1]},
                           {"moved", list(0)},
                           {"moved_no_mesh", list(TILES_NO_MESH_BIT)},
                           {"still", list(TILES_STILL_BIT)},
                           {"still_no_mesh", list(TILES_STILL_BIT | TILES_NO_MESH_BIT)}};
  }
  j["pipeline_compile_ms"] = (*frame)->lastCompileMs();
  j["quality"] = {{"config", scene->settings.quality}, {"render_scale", 1.0 / sampling.stride}, {"temporal", sampling.temporal}};
  j["path"] = path.kind == CameraPath::Kind::still ? "still" : path.text;
  if (!errors.empty()) {
    // Display-referred, against the reference render at each timed frame's camera.
    double worstPsnr = INFINITY, worstRmse = 0, meanRmse = 0, meanPsnr = 0;
    for (const DisplayError& e : errors) {
      worstPsnr = std::min(worstPsnr, e.psnrDb), worstRmse = std::max(worstRmse, e.rmse);
      meanRmse += e.rmse / double(errors.size());
      meanPsnr += std::min(e.psnrDb, 99.0) / double(errors.size());
    }
    auto finite = [](double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr); };
    j["psnr_db"] = {{"worst", finite(worstPsnr)}, {"mean", meanPsnr}};
    j["rmse_srgb"] = {{"worst", worstRmse}, {"mean", meanRmse}};
  }
  if (!baselineSets.empty()) {
    j["compare"] = compareWithBaseline(*baselineFrame, baselineSets, timings[1], timing, out);
  }
  if (bake) {
    auto b = benchBakes(*scene);
    if (!b) return reportError(b.error());
    j["bakes"] = *b;
  }
  if (hitch) {
    if (auto h = measureStructureChange(**frame, *scene)) j["structure_change"] = *h;
    else return reportError(Error{scenePath, "", "the structural change did not compile"}, kExitFailure);
  }
  if (!sweep.empty()) {
    sweepOptions.progress = !json;
    auto s = runSweep(**frame, *scene, sweepOptions);
    if (!s) return reportError(s.error(), s.error().file == sweepOptions.csvPath ? kExitFailure : kExitBadInput);
    j["sweep"] = *s;
  }
  if (json) {
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    std::printf("%s on %s, %dx%d, median of %d frames\n", scenePath.c_str(), (*ctx)->deviceName.c_str(), wh->first,
                wh->second, frames);
    for (auto& [name, ms] : timing.passes) std::printf("  %-10s %8.2f ms\n", name.c_str(), ms);
    for (auto& [name, ms] : timing.builds)
      std::printf("  %-10s %8.2f ms, once (the first warm-up frame: again when a light or an object moves)\n", name.c_str(), ms);
    if (j.contains("mesh_light_map_mib"))
      std::printf("  the meshes' light maps: %.1f MiB\n", j["mesh_light_map_mib"].get<double>());
    std::printf("  %-10s %8.2f ms\n  steps/pixel %.2f\n  primitive evaluations/pixel %.1f\n", "total",
                timing.totalMs, steps, evals);
    if (j.contains("cloud_reads_per_pixel"))
      std::printf("  cloud density lookups/pixel %.1f (of them, voxel reads %.1f)\n", j["cloud_reads_per_pixel"].get<double>(),
                  j["cloud_voxel_reads_per_pixel"].get<double>());
    if (j.contains("lighting_tiles")) {
      const auto& l = j["lighting_tiles"];
      std::printf("  lighting tiles: %u with mesh fields and reflection rays, %u with fields, %u with reflections, %u neither"
                  " (of the fields' tiles, %u reach one mesh, %u hold no mesh pixel and take the light maps alone)\n",
                  l["fields_and_reflections"].get<unsigned>(), l["fields"].get<unsigned>(), l["reflections"].get<unsigned>(),
                  l["neither"].get<unsigned>(), l["one_mesh"].get<unsigned>(), l["maps_only"].get<unsigned>());
    }
    if (j.contains("temporal_tiles")) {
      const auto& tt = j["temporal_tiles"];
      std::printf("  temporal tiles: %u sky; with a surface, %u where something moved and %u where nothing did (with no mesh: %u, %u)\n",
                  tt["sky"].get<unsigned>(), tt["moved"].get<unsigned>() + tt["moved_no_mesh"].get<unsigned>(),
                  tt["still"].get<unsigned>() + tt["still_no_mesh"].get<unsigned>(), tt["moved_no_mesh"].get<unsigned>(),
                  tt["still_no_mesh"].get<unsigned>());
    }
    if (j.contains("resolve_tiles"))
      std::printf("  resolve tiles: %u blurred (a pixel marched a reflection ray), %u plain\n",
                  j["resolve_tiles"]["blurred"].get<unsigned>(), j["resolve_tiles"]["plain"].get<unsigned>());
    if (j.contains("splat"))
      std::printf("  splat points %zu (%zu beyond the budget), sampled %d times; the last sampling read %zu cells, kept %zu points, "
                  "left %zu slots empty\n",
                  j["splat"]["points"].get<size_t>(), j["splat"]["dropped_points"].get<size_t>(), j["splat"]["samplings"].get<int>(),
                  j["splat"]["sampled_cells"].get<size_t>(), j["splat"]["kept_points"].get<size_t>(),
                  j["splat"]["empty_slots"].get<size_t>());
    std::printf("  configuration %s (render scale %g, temporal %s), camera %s\n", scene->settings.quality.c_str(),
                1.0 / sampling.stride, sampling.temporal ? "on" : "off", j["path"].get<std::string>().c_str());
    if (j.contains("psnr_db"))
      std::printf("  against the reference: PSNR worst %.2f dB, mean %.2f dB; RMSE (sRGB) worst %.4f\n",
                  j["psnr_db"]["worst"].is_null() ? INFINITY : j["psnr_db"]["worst"].get<double>(),
                  j["psnr_db"]["mean"].get<double>(), j["rmse_srgb"]["worst"].get<double>());
    if (j.contains("structure_change")) std::printf("  structural change: %s\n", j["structure_change"].dump().c_str());
    if (j.contains("bakes"))
      for (const auto& b : j["bakes"])
        std::printf("  bake %s mesh %d: %d triangles at %d: %.0f ms (%.0f ms per 100k triangles), %d bricks, %.1f MiB%s\n",
                    b["file"].get<std::string>().c_str(), b["mesh"].get<int>(), b["triangles"].get<int>(),
                    b["resolution"].get<int>(), b["bake_ms"].get<double>(), b["bake_ms_per_100k_triangles"].get<double>(),
                    b["bricks"].get<int>(), b["mib"].get<double>(), b["closed"].get<bool>() ? "" : " (open: a shell)");
    if (j.contains("sweep")) std::printf("  sweep at equal error: %s\n", j["sweep"]["at_equal_error"].dump().c_str());
    if (j.contains("compare")) {
      const auto& c = j["compare"];
      std::printf("  baseline (%s): total %.2f ms, sdf %.2f ms, %.1f evaluations/pixel, %.2f steps/pixel\n",
                  c["set"].dump().c_str(), c["baseline"]["total_ms"].get<double>(),
                  c["baseline"]["passes"].value("sdf", 0.0), c["baseline"]["evals_per_pixel"].get<double>(),
                  c["baseline"]["steps_per_pixel"].get<double>());
      std::printf("  baseline / this (median of the frame pairs): %s\n  their quartiles: %s\n  this against the baseline: %s\n",
                  c["ratios"].dump().c_str(), c["ratio_quartiles"].dump().c_str(), c["errors"].dump().c_str());
    }
  }
  return Context::validationMessages > 0 ? kExitFailure : kExitOk;
}

}  // namespace hybrid
