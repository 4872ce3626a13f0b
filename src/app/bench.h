#pragma once
// Pieces of `hybrid bench`: timing frames, and the speed-against-error sweep (bench_sweep.cpp).
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "render/frame.h"

namespace hybrid {

struct FrameTiming {
  std::vector<std::pair<std::string, double>> passes;  // median GPU ms per pass, in frame order
  double totalMs = 0;                                  // median of the per-frame sums
  // Every timed frame's GPU ms per pass and their sums, in frame order (--compare pairs frame f of
  // this run with frame f of the baseline's, drawn just before or after it).
  std::map<std::string, std::vector<double>> frameMs;
  std::vector<double> frameTotals;
  // What the first warm-up frame built once for the frames after it (the light maps: *_maps
  // passes), GPU ms: not the frame's cost, but what a change of light or object costs again.
  std::vector<std::pair<std::string, double>> builds;
};
// Warm-up frames (first-use costs are not the frame's; below render scale 1, one per phase, so the
// history is full), then the medians of `frames` frames. `before(f)` runs before timed frame f is
// recorded (a camera path), `after(f)` once it is drawn (its image compared).
FrameTiming timeFrames(Frame& frame, int frames, const std::function<void(int)>& before = {},
                       const std::function<void(int)>& after = {});
// The same for several frames at once, their timed frames interleaved (frame f of each in turn):
// on a shared machine the noise falls on all of them alike, so their ratios hold.
std::vector<FrameTiming> timeFramesInterleaved(const std::vector<Frame*>& frames, int count,
                                              const std::function<void(int, size_t)>& before = {},
                                              const std::function<void(int, size_t)>& after = {});
double meanOf(const FloatImage& image);
double median(std::vector<double> values);  // (0 for none; the mean of the middle two for an even count)
double quantile(std::vector<double> values, double q);  // linear between the sorted values (0 for none)

// Display-referred error of an 8-bit image against a reference (RGB): RMSE in [0, 1] units and
// PSNR in dB (infinite when equal).
struct DisplayError {
  double rmse = 0, psnrDb = 0;
};
DisplayError displayError(const Rgba8Image& reference, const Rgba8Image& image);

// `--path`: the camera of timed frame f of n, from the scene's camera: orbit:DEGREES (about the
// target, around the camera's up axis), fly:METRES (towards the target, target moving along), or a
// file: {"cameras": [{"position": [x, y, z], "target": [x, y, z]}, ...]}, at least two, passed
// through at even intervals (linearly between them; the first is where the warm-up stands).
struct CameraPath {
  enum class Kind { still, orbit, fly, file } kind = Kind::still;
  double amount = 0;
  std::string text;
  std::vector<std::pair<glm::dvec3, glm::dvec3>> keys;  // a file's (position, target)
};
Expected<CameraPath> parseCameraPath(const std::string& text);  // (a file's errors name the file)
Camera cameraOnPath(const CameraPath& path, const Camera& start, int frame, int frames);

// Colour RMSE (linear), depth errors and hit mismatch of `out` against `reference`, off the
// silhouettes of either (the sweep's measures, as JSON).
nlohmann::ordered_json imageErrors(const FrameOutputs& reference, const FrameOutputs& out);

// `--sweep PARAM=A:B:N[:log]`: N values of one numeric setting, evenly (or geometrically) spaced.
struct SweepSpec {
  std::string param;
  std::vector<std::string> values;
};
Expected<SweepSpec> parseSweep(const std::string& text);

struct SweepOptions {
  SweepSpec spec;
  std::vector<std::string> methods = {"enhanced", "plain"};  // values of sdf.method, each swept
  int frames = 5;
  std::string csvPath;  // written (atomically) when not empty
  bool progress = true;  // a line per point on stderr
};
// Renders a reference at reference quality, then every value with every method; returns the
// JSON of DESIGN.md's "sweep" object (plus the comparison at equal error).
Expected<nlohmann::ordered_json> runSweep(Frame& frame, const Scene& scene, const SweepOptions& options);

// `--bake`: every mesh of the scene's glTF files baked afresh (no cache) at the scene's
// mesh.field_resolution: triangles, bake ms (and per 100k triangles), bricks, MiB, closed or not.
Expected<nlohmann::ordered_json> benchBakes(const Scene& scene);

}  // namespace hybrid
