// bench --sweep: speed against error. Every point is timed and compared, pixel by pixel, with a
// reference of the same scene at reference quality rendered in the same run.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "app/bench.h"
#include "core/file_io.h"

namespace hybrid {

namespace {

// What the reference changes: tiny hit epsilon, unrelaxed steps, step caps far above need, and
// meshes' distance fields baked at a fine voxel size.
const std::pair<const char*, const char*> kReferenceQuality[] = {
    {"sdf.method", "enhanced"},     {"sdf.relaxation", "1"},       {"sdf.epsilon_scale", "0.01"},
    {"sdf.max_steps", "4096"},      {"shadow.max_steps", "1024"},  {"reflection.max_steps", "1024"},
    {"mesh.field_resolution", "256"}, {"quality", "reference"},    {"render.scale", "1"},
    {"clouds.steps", "2048"},       {"clouds.light_steps", "32"},  {"clouds.light_map", "off"},  {"mesh.light_map", "off"},
    {"clouds.min_transmittance", "0"},
};

// A point counts at an error level only with (almost) every pixel's hit or miss right: the
// hard-case tests' bar, 0.1 % of the pixels away from silhouettes.
constexpr double kMaxHitMismatch = 1e-3;

struct Errors {
  double rmse = 0;             // linear colour, over every pixel and channel
  double rmseOffSilhouettes = 0;  // the same over the pixels off silhouettes
  double depthMean = 0, depthMax = 0;  // metres of view depth, pixels both hit, off silhouettes
  double depthRelMax = 0;      // the same, relative to the depth
  double hitMismatch = 0;      // fraction of the pixels off silhouettes whose hit or miss differs
  double holes = 0;            // fraction of the reference's SDF-layer pixels (silhouettes too) that show the sky
  DisplayError display;        // of the tonemapped 8-bit images: what a viewer sees (linear error is
                               // dominated by a few specular glints)
};

bool hitAt(const FrameOutputs& o, size_t i) { return o.layer.pixels[i] != 0.0f; }

// Pixels within one of a silhouette (the hit changes, or the depth jumps by more than 5 %) in
// either image are where a sub-pixel shift flips the answer: left out of depth and hit errors.
void markSilhouettes(const FrameOutputs& ref, std::vector<bool>& edge) {
  int w = ref.depth.width, h = ref.depth.height;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      size_t i = size_t(y) * w + x;
      float z = ref.depth.pixels[i];
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          int nx = std::clamp(x + dx, 0, w - 1), ny = std::clamp(y + dy, 0, h - 1);
          size_t k = size_t(ny) * w + nx;
          float zk = ref.depth.pixels[k];
          if (hitAt(ref, k) != hitAt(ref, i) || (hitAt(ref, i) && std::abs(zk - z) > 0.05f * z)) edge[i] = true;
        }
    }
}

Errors compare(const FrameOutputs& ref, const FrameOutputs& out) {
  std::vector<bool> edge(ref.depth.pixels.size(), false);
  markSilhouettes(ref, edge);
  markSilhouettes(out, edge);
  Errors e;
  double sq = 0, sqOff = 0;
  size_t offValues = 0;
  for (size_t i = 0; i < ref.linear.pixels.size(); ++i) {
    double d = double(out.linear.pixels[i]) - ref.linear.pixels[i];
    sq += d * d;
    if (!edge[i / 3]) sqOff += d * d, ++offValues;
  }
  e.rmse = std::sqrt(sq / std::max<size_t>(1, ref.linear.pixels.size()));
  e.rmseOffSilhouettes = std::sqrt(sqOff / std::max<size_t>(1, offValues));
  size_t off = 0, both = 0, mismatched = 0;
  double sum = 0;
  for (size_t i = 0; i < edge.size(); ++i) {
    if (edge[i]) continue;
    ++off;
    if (hitAt(ref, i) != hitAt(out, i)) {
      ++mismatched;
      continue;
    }
    if (!hitAt(ref, i)) continue;
    // Normals apart by more than 25 degrees: the two hit different surfaces (a sub-pixel edge that
    // the hit epsilon's cone reaches), a silhouette the neighbours did not show.
    const float* nr = &ref.normal.pixels[3 * i];
    const float* no = &out.normal.pixels[3 * i];
    if (nr[0] * no[0] + nr[1] * no[1] + nr[2] * no[2] < 0.9f) continue;
    double z = ref.depth.pixels[i], err = std::abs(double(out.depth.pixels[i]) - z);
    ++both;
    sum += err;
    e.depthMax = std::max(e.depthMax, err);
    e.depthRelMax = std::max(e.depthRelMax, err / z);
  }
  size_t sdf = 0, empty = 0;
  for (size_t i = 0; i < edge.size(); ++i) {
    float lr = ref.layer.pixels[i];
    if (lr != 2.0f && lr != 3.0f) continue;  // (march's layer, or splat's)
    ++sdf;
    empty += out.layer.pixels[i] == 0.0f;
  }
  e.holes = sdf ? double(empty) / double(sdf) : 0;
  e.depthMean = both ? sum / double(both) : 0;
  e.hitMismatch = off ? double(mismatched) / double(off) : 0;
  e.display = displayError(ref.color, out.color);
  return e;
}

nlohmann::ordered_json errorsJson(const Errors& e) {
  nlohmann::ordered_json psnr = std::isfinite(e.display.psnrDb) ? nlohmann::ordered_json(e.display.psnrDb) : nullptr;
  return {{"rmse_srgb", e.display.rmse},
          {"psnr_db", psnr},
          {"rmse", e.rmse},
          {"rmse_off_silhouettes", e.rmseOffSilhouettes},
          {"depth_err_mean", e.depthMean},
          {"depth_err_max", e.depthMax},
          {"depth_rel_err_max", e.depthRelMax},
          {"hit_mismatch", e.hitMismatch},
          {"holes", e.holes}};
}

Status setOrFail(Scene& scene, const std::string& key, const std::string& value) {
  if (Status e = setSetting(scene.settings, key, value)) return Error{scene.path, "--sweep " + key + "=" + value, e->what};
  return std::nullopt;
}

struct Point {
  std::string method, value;
  FrameTiming timing;
  double steps = 0, evals = 0, cloudReads = 0, cloudVoxelReads = 0;
  Errors errors;
};

double passMs(const FrameTiming& t, const char* name) {
  for (auto& [n, ms] : t.passes)
    if (n == name) return ms;
  return 0;
}

std::string csv(const std::vector<Point>& points, const std::string& param) {
  std::ostringstream out;
  out << "method,param,value,total_ms,sdf_ms,lighting_ms,rmse_srgb,psnr_db,rmse,depth_err_mean,depth_err_max,"
         "depth_rel_err_max,hit_mismatch,steps_per_pixel,evals_per_pixel\n";
  for (const Point& p : points) {
    char line[512];
    std::snprintf(line, sizeof line, "%s,%s,%s,%.4f,%.4f,%.4f,%.6g,%.4f,%.6g,%.6g,%.6g,%.6g,%.6g,%.4f,%.2f\n",
                  p.method.c_str(), param.c_str(), p.value.c_str(), p.timing.totalMs, passMs(p.timing, "sdf"),
                  passMs(p.timing, "lighting"), p.errors.display.rmse, std::min(p.errors.display.psnrDb, 99.0),
                  p.errors.rmse, p.errors.depthMean, p.errors.depthMax, p.errors.depthRelMax, p.errors.hitMismatch,
                  p.steps, p.evals);
    out << line;
  }
  return out.str();
}

// The cheapest point of each method at the smallest error level every method reaches, the error
// being `metric` of a point (display-referred colour, or depth).
nlohmann::ordered_json atEqualError(const std::vector<Point>& points, const std::vector<std::string>& methods,
                                    double (*metric)(const Errors&), const char* name) {
  nlohmann::ordered_json j;
  double level = 0;
  for (const std::string& m : methods) {
    double best = INFINITY;
    for (const Point& p : points)
      if (p.method == m && p.errors.hitMismatch <= kMaxHitMismatch) best = std::min(best, metric(p.errors));
    level = std::max(level, best);
  }
  j["metric"] = std::string(name) + ", with hit_mismatch <= 0.001";
  if (!std::isfinite(level)) {
    j["error"] = nullptr;  // some method never gets its hits right in this sweep
    return j;
  }
  j["error"] = level;
  j["methods"] = nlohmann::ordered_json::object();
  for (const std::string& m : methods) {
    const Point* cheapest = nullptr;
    for (const Point& p : points)
      if (p.method == m && p.errors.hitMismatch <= kMaxHitMismatch && metric(p.errors) <= level &&
          (!cheapest || p.steps < cheapest->steps))
        cheapest = &p;
    j["methods"][m] = {{"value", std::stod(cheapest->value)},
                       {"steps_per_pixel", cheapest->steps},
                       {"total_ms", cheapest->timing.totalMs},
                       {"sdf_ms", passMs(cheapest->timing, "sdf")}};
  }
  if (methods.size() == 2) {
    auto& a = j["methods"][methods[0]];
    auto& b = j["methods"][methods[1]];
    j["steps_ratio"] = a["steps_per_pixel"].get<double>() / b["steps_per_pixel"].get<double>();
    j["total_ms_ratio"] = a["total_ms"].get<double>() / b["total_ms"].get<double>();
  }
  return j;
}

}  // namespace

nlohmann::ordered_json imageErrors(const FrameOutputs& reference, const FrameOutputs& out) {
  return errorsJson(compare(reference, out));
}

Expected<SweepSpec> parseSweep(const std::string& text) {
  Error bad{"", "--sweep " + text, "expected PARAM=A:B:N or PARAM=A:B:N:log (N values from A to B)"};
  size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) return bad;
  SweepSpec s;
  s.param = text.substr(0, eq);
  std::vector<std::string> parts;
  std::stringstream ss(text.substr(eq + 1));
  for (std::string part; std::getline(ss, part, ':');) parts.push_back(part);
  if (parts.size() != 3 && !(parts.size() == 4 && parts[3] == "log")) return bad;
  char* end;
  double a = std::strtod(parts[0].c_str(), &end);
  if (*end || parts[0].empty() || !std::isfinite(a)) return bad;
  double b = std::strtod(parts[1].c_str(), &end);
  if (*end || parts[1].empty() || !std::isfinite(b)) return bad;
  long n = std::strtol(parts[2].c_str(), &end, 10);
  if (*end || n < 1 || n > 64) return Error{"", "--sweep " + text, "N must be an integer in [1, 64]"};
  bool geometric = parts.size() == 4;
  if (geometric && (a <= 0 || b <= 0)) return Error{"", "--sweep " + text, "a log sweep needs A and B above 0"};
  bool found = false;
  for (const SettingInfo& info : settingsTable())
    if (s.param == info.key) {
      found = true;
      if (std::string(info.kind) != "int" && std::string(info.kind) != "float")
        return Error{"", "--sweep " + text, s.param + " is not a numeric setting"};
      for (long i = 0; i < n; ++i) {
        double f = n == 1 ? 0 : double(i) / double(n - 1);
        double v = geometric ? a * std::pow(b / a, f) : a + (b - a) * f;
        char buf[64];
        if (std::string(info.kind) == "int") std::snprintf(buf, sizeof buf, "%ld", std::lround(v));
        else std::snprintf(buf, sizeof buf, "%.6g", v);
        if (s.values.empty() || s.values.back() != buf) s.values.push_back(buf);
      }
    }
  if (!found) return Error{"", "--sweep " + text, "unknown setting " + s.param + " (see hybrid inspect --settings)"};
  return s;
}

Expected<nlohmann::ordered_json> runSweep(Frame& frame, const Scene& scene, const SweepOptions& options) {
  // Every value must be a valid setting before anything renders.
  for (const std::string& v : options.spec.values) {
    Scene probe = scene;
    if (Status e = setOrFail(probe, options.spec.param, v)) return *e;
  }
  auto render = [&](const Scene& s, Point& p) -> Status {
    if (Status e = frame.setScene(s)) return e;
    p.timing = timeFrames(frame, options.frames);
    return std::nullopt;
  };

  Scene refScene = scene;
  for (auto [key, value] : kReferenceQuality)
    if (Status e = setOrFail(refScene, key, value)) return *e;
  Point ref;
  if (Status e = render(refScene, ref)) return *e;
  FrameOutputs reference = frame.readback();
  ref.steps = meanOf(reference.steps);

  std::vector<Point> points;
  for (const std::string& method : options.methods)
    for (const std::string& value : options.spec.values) {
      Scene s = scene;
      if (Status e = setOrFail(s, "sdf.method", method)) return *e;
      if (Status e = setOrFail(s, options.spec.param, value)) return *e;
      Point p{method, value, {}, 0, 0, {}};
      if (Status e = render(s, p)) return *e;
      FrameOutputs out = frame.readback();
      p.steps = meanOf(out.steps);
      p.evals = meanOf(out.evals);
      p.cloudReads = meanOf(out.cloudReads);
      p.cloudVoxelReads = meanOf(out.cloudVoxelReads);
      p.errors = compare(reference, out);
      points.push_back(p);
      if (options.progress)
        std::fprintf(stderr, "  %s %s=%s: %.2f ms, %.2f steps/px, PSNR %.2f dB, depth rel err max %.3g, hit mismatch %.4f\n",
                     method.c_str(), options.spec.param.c_str(), value.c_str(), p.timing.totalMs, p.steps,
                     p.errors.display.psnrDb, p.errors.depthRelMax, p.errors.hitMismatch);
    }

  nlohmann::ordered_json j;
  j["param"] = options.spec.param;
  nlohmann::ordered_json refJson = {{"total_ms", ref.timing.totalMs}, {"steps_per_pixel", ref.steps}};
  for (auto [key, value] : kReferenceQuality) refJson["settings"][key] = value;
  j["reference"] = refJson;
  j["points"] = nlohmann::ordered_json::array();
  for (const Point& p : points) {
    nlohmann::ordered_json pj;
    pj["value"] = std::stod(p.value);
    pj["method"] = p.method;
    pj["total_ms"] = p.timing.totalMs;
    pj["passes"] = nlohmann::ordered_json::object();
    for (auto& [name, ms] : p.timing.passes) pj["passes"][name] = ms;
    pj.update(errorsJson(p.errors));
    pj["steps_per_pixel"] = p.steps;
    pj["evals_per_pixel"] = p.evals;
    if (!scene.volumes.empty()) pj["cloud_reads_per_pixel"] = p.cloudReads, pj["cloud_voxel_reads_per_pixel"] = p.cloudVoxelReads;
    j["points"].push_back(pj);
  }
  j["at_equal_error"] = atEqualError(points, options.methods, [](const Errors& e) { return e.display.rmse; }, "rmse_srgb");
  j["at_equal_depth_error"] =
      atEqualError(points, options.methods, [](const Errors& e) { return e.depthRelMax; }, "depth_rel_err_max");
  if (!options.csvPath.empty()) {
    std::string text = csv(points, options.spec.param);
    if (Status e = writeFileAtomic(options.csvPath, text.data(), text.size())) return *e;
  }
  return j;
}

}  // namespace hybrid
