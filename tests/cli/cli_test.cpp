// The hybrid command on bad input: one line `error: <file>: <where>: <what>`, exit code 2, no
// output file; and on good input, the files it promises.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/editor_tools.h"
#include "core/file_io.h"
#include "core/image_io.h"
#include "scene/scene_json.h"

namespace {

struct Result {
  int code;
  std::string output;  // stdout and stderr
};

// `wrapper`: what runs the binary (xvfb-run for a window), "" for nothing.
Result run(const std::string& args, const std::string& wrapper = "") {
  std::string cmd = wrapper + std::string(HYBRID_BINARY) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::string data(const std::string& rel) { return std::string(HYBRID_SOURCE_DIR) + "/tests/data/" + rel; }
std::string tmp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("hybrid-cli-" + name)).string();
}

TEST(Cli, BadSceneFilesGiveOneLineAndExitTwo) {
  std::ifstream table(data("bad_scenes/expected.txt"));
  std::string line;
  int cases = 0;
  while (std::getline(table, line)) {
    size_t tab = line.find('\t');
    std::string file = data("bad_scenes/" + line.substr(0, tab));
    std::string out = tmp("bad.png");
    std::filesystem::remove(out);
    Result r = run("render " + file + " --size 32x32 --out " + out);
    EXPECT_EQ(r.code, 2) << file << "\n" << r.output;
    std::string expected = line.substr(tab + 1);
    size_t dir = expected.find("{dir}");  // the folder of the bad files, wherever the checkout is
    if (dir != std::string::npos) expected.replace(dir, 5, data("bad_scenes"));
    size_t root = expected.find("{root}");  // the checkout's
    if (root != std::string::npos) expected.replace(root, 6, HYBRID_SOURCE_DIR);
    EXPECT_EQ(r.output, "error: " + file + ": " + expected + "\n");
    EXPECT_FALSE(std::filesystem::exists(out)) << "a failed render must not leave " << out;
    ++cases;
  }
  EXPECT_GE(cases, 16);
}

TEST(Cli, BadArgumentsExitTwo) {
  std::string scene = std::string(HYBRID_SOURCE_DIR) + "/content/scenes/default.json";
  struct Case {
    std::string args, message;
  } cases[] = {
      {"render", "error: render needs a SCENE file (see `hybrid --help`)\n"},
      {"render " + scene, "error: render needs --out FILE.png (see `hybrid --help`)\n"},
      {"demo " + scene + " --out", "error: --out needs a value (see `hybrid --help`)\n"},
      {"render " + scene + " --out x.png --size 10by10", "error: --size: 10by10: expected WxH, e.g. 640x360\n"},
      {"render " + scene + " --out x.png --size 0x10", "error: --size: 0x10: each side must be in [1, 8192]\n"},
      {"render " + scene + " --out x.png --aov colour=x.pfm", "error: unknown AOV \"colour\" (depth, layer, normal, steps, transmittance) (see `hybrid --help`)\n"},
      {"render " + scene + " --out x.png --set sdf.max_steps=-1", "error: --set: sdf.max_steps: must be in [1, 4096]\n"},
      {"render " + scene + " --out x.png --set nosuch=1", "error: --set: nosuch: unknown setting\n"},
      {"render /no/such/scene.json --out x.png", "error: /no/such/scene.json: No such file or directory\n"},
      {"render " + std::string(HYBRID_SOURCE_DIR) + " --out x.png", "error: " + std::string(HYBRID_SOURCE_DIR) + ": is a directory, not a file\n"},
      {"bench " + scene + " --frames 0", "error: --frames must be an integer in [1, 10000] (see `hybrid --help`)\n"},
      {"bench " + scene + " --sweep sdf.max_steps=1:8", "error: --sweep sdf.max_steps=1:8: expected PARAM=A:B:N or PARAM=A:B:N:log (N values from A to B) (see `hybrid --help`)\n"},
      {"bench " + scene + " --sweep nosuch=1:8:2", "error: --sweep nosuch=1:8:2: unknown setting nosuch (see hybrid inspect --settings) (see `hybrid --help`)\n"},
      {"bench " + scene + " --sweep sdf.method=1:2:2", "error: --sweep sdf.method=1:2:2: sdf.method is not a numeric setting (see `hybrid --help`)\n"},
      {"bench " + scene + " --sweep sdf.max_steps=0:8:100", "error: --sweep sdf.max_steps=0:8:100: N must be an integer in [1, 64] (see `hybrid --help`)\n"},
      {"bench " + scene + " --sweep sdf.epsilon_scale=0:1:3:log", "error: --sweep sdf.epsilon_scale=0:1:3:log: a log sweep needs A and B above 0 (see `hybrid --help`)\n"},
      {"bench " + scene + " --size 8x8 --sweep sdf.max_steps=0:8:2", "error: " + scene + ": --sweep sdf.max_steps=0: must be in [1, 4096]\n"},
      {"bench " + scene + " --sweep sdf.max_steps=1:8:2 --methods enhanced,fast", "error: --methods: unknown method fast (enhanced, plain) (see `hybrid --help`)\n"},
      {"bench " + scene + " --csv x.csv", "error: --csv and --methods go with --sweep (see `hybrid --help`)\n"},
      {"bench " + scene + " --path spiral:3", "error: --path spiral:3: expected orbit:DEGREES, fly:METRES or FILE.json (see `hybrid --help`)\n"},
      {"bench " + scene + " --path orbit:", "error: --path orbit:: expected orbit:DEGREES, fly:METRES or FILE.json (see `hybrid --help`)\n"},
      {"bench " + scene + " --path /no/such/path.json", "error: /no/such/path.json: No such file or directory\n"},
      {"bench " + scene + " --set render.scale=0.3", "error: --set: render.scale: must be one of 0, 0.25, 0.5, 1\n"},
      {"bench " + scene + " --set quality=fast", "error: --set: quality: must be one of reference|interactive\n"},
      {"render " + scene + " --out x.png --set mode=raster", "error: --set: mode: must be one of march|splat\n"},
      {"render " + scene + " --out x.png --set splat.style=paint", "error: --set: splat.style: must be one of disc|brush\n"},
      {"render " + scene + " --out x.png --set splat.budget=10", "error: --set: splat.budget: must be in [1024, 16777216]\n"},
      {"frobnicate", "error: unknown command \"frobnicate\" (see `hybrid --help`)\n"},
      {"demo " + scene + " --script x.json", "error: --script needs --frames N (how many frames to run) (see `hybrid --help`)\n"},
      {"demo " + scene + " --frames 2.5", "error: --frames must be a whole number of frames from 1, not \"2.5\" (see `hybrid --help`)\n"},
      {"demo " + scene + " --frames 3 --fixed-dt 0", "error: --fixed-dt must be seconds a frame in [0.0001, 1], not \"0\" (see `hybrid --help`)\n"},
      {"demo " + scene + " --headless --frames 3 --script /no/such/script.json", "error: /no/such/script.json: No such file or directory\n"},
      {"demo " + scene + " --headless --frames 3 --reference 0", "error: --reference must be a whole number of frames from 1, not \"0\" (see `hybrid --help`)\n"},
      {"demo " + scene + " --headless --reference 4", "error: --reference needs --frames N and an offscreen run (--headless) (see `hybrid --help`)\n"},
  };
  for (const Case& c : cases) {
    Result r = run(c.args);
    EXPECT_EQ(r.code, 2) << c.args;
    EXPECT_EQ(r.output, c.message) << c.args;
  }
}

// The interactive configuration on a moving camera: every timed frame against the reference render
// at its camera, the last frame written.
// Every command answers --help with its own usage, wherever the flag is, and exits 0 without
// doing anything else; `hybrid --help` lists every command's synopsis.
TEST(Cli, EveryCommandAnswersHelp) {
  for (const char* command : {"demo", "render", "inspect", "bench"}) {
    for (const std::string& args : {std::string(command) + " --help", std::string(command) + " nosuch.json -h"}) {
      Result r = run(args);
      EXPECT_EQ(r.code, 0) << args << ": " << r.output;
      EXPECT_EQ(r.output.rfind(std::string("usage:\n  hybrid ") + command, 0), 0u) << args << ": " << r.output;
      EXPECT_EQ(r.output.find("error:"), std::string::npos) << args;
    }
  }
  Result all = run("--help");
  EXPECT_EQ(all.code, 0);
  for (const char* command : {"hybrid demo", "hybrid render", "hybrid inspect FILE", "hybrid inspect --settings", "hybrid bench"})
    EXPECT_NE(all.output.find(command), std::string::npos) << command;
  EXPECT_NE(run("render --help").output.find("--aov NAME=FILE.pfm"), std::string::npos);
}

TEST(Cli, BenchMeasuresTheInteractiveConfigurationOnACameraPath) {
  std::string scene = std::string(HYBRID_SOURCE_DIR) + "/content/scenes/default.json", out = tmp("bench-last.png");
  std::filesystem::remove(out);
  Result r = run("bench " + scene + " --size 96x54 --frames 4 --json --path orbit:20 --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["quality"]["config"], "interactive");
  EXPECT_EQ(j["quality"]["render_scale"], 0.5);
  EXPECT_EQ(j["path"], "orbit:20");
  EXPECT_TRUE(j["passes"].contains("temporal"));
  double worst = j["psnr_db"]["worst"].get<double>(), mean = j["psnr_db"]["mean"].get<double>();
  EXPECT_GT(worst, 20.0);
  EXPECT_LT(worst, 60.0) << "a moving camera reuses reprojected pixels: not the reference exactly";
  EXPECT_GE(mean, worst);
  EXPECT_GT(j["rmse_srgb"]["worst"].get<double>(), 0.0);
  EXPECT_TRUE(std::filesystem::exists(out));
  // A path file: the cameras it lists; its errors name the file and the camera.
  std::string path = tmp("path.json");
  {
    std::ofstream f(path);
    f << R"({"cameras": [{"position": [0, 1.6, 6.5], "target": [0, 0.8, 0]}, {"position": [2, 1.6, 6], "target": [0, 0.8, 0]},
                         {"position": [3, 2, 4], "target": [0, 0.5, 0]}]})";
  }
  Result moved = run("bench " + scene + " --size 64x36 --frames 3 --json --path " + path);
  ASSERT_EQ(moved.code, 0) << moved.output;
  EXPECT_EQ(nlohmann::json::parse(moved.output)["path"], path);
  {
    std::ofstream f(path);
    f << R"({"cameras": [{"position": [0, 1, 5], "target": [0, 0, 0]}, {"position": [1, 1, 5], "target": [0, "up", 0]}]})";
  }
  Result bad = run("bench " + scene + " --size 64x36 --frames 3 --path " + path);
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(bad.output, "error: " + path + ": /cameras/1/target: must be three finite numbers\n");
  // The reference configuration compares with nothing: it is the reference.
  Result ref = run("bench " + scene + " --size 32x18 --frames 1 --json --set quality=reference");
  ASSERT_EQ(ref.code, 0) << ref.output;
  EXPECT_FALSE(nlohmann::json::parse(ref.output).contains("psnr_db"));
}

// --compare: the baseline's frames interleaved with this run's; each ratio is the median of the
// frame pairs' baseline / this, with its quartiles around it. The same settings twice: ratios near 1.
TEST(Cli, BenchComparesFramePairsWithTheirQuartiles) {
  std::string scene = std::string(HYBRID_SOURCE_DIR) + "/content/scenes/default.json";
  Result r = run("bench " + scene + " --size 64x36 --frames 6 --json --compare ao.mode=off");
  ASSERT_EQ(r.code, 0) << r.output;
  auto c = nlohmann::json::parse(r.output)["compare"];
  for (const char* key : {"total_ms", "sdf_ms", "lighting_ms", "primary_ms"}) {
    ASSERT_TRUE(c["ratios"].contains(key) && c["ratio_quartiles"].contains(key)) << key << ": " << c.dump();
    double ratio = c["ratios"][key], q1 = c["ratio_quartiles"][key][0], q3 = c["ratio_quartiles"][key][1];
    EXPECT_GT(ratio, 0.0) << key;
    EXPECT_LE(q1, ratio) << key;
    EXPECT_GE(q3, ratio) << key;
  }
  EXPECT_GT(c["errors"]["rmse"].get<double>(), 0.0) << "AO off changes the image";
}

// primary_ms: the SDF layer's primary visibility frame by frame, whichever of the cone prepass,
// the splat and the SDF pass a run has: splat mode (splat + resolve) against march (its SDF pass).
TEST(Cli, BenchComparesThePrimaryVisibilityOfSplatAndMarch) {
  std::string scene = std::string(HYBRID_SOURCE_DIR) + "/content/scenes/default.json";
  Result r = run("bench " + scene + " --size 64x36 --frames 6 --json --set quality=reference --set mode=splat --compare mode=march");
  ASSERT_EQ(r.code, 0) << r.output;
  auto j = nlohmann::json::parse(r.output);
  auto c = j["compare"];
  ASSERT_TRUE(j["passes"].contains("splat") && !c["baseline"]["passes"].contains("splat")) << j.dump();
  ASSERT_TRUE(c["ratios"].contains("primary_ms")) << c.dump();
  double ratio = c["ratios"]["primary_ms"], q1 = c["ratio_quartiles"]["primary_ms"][0], q3 = c["ratio_quartiles"]["primary_ms"][1];
  EXPECT_LE(q1, ratio);
  EXPECT_GE(q3, ratio);
  // Each pair's this-run side is its splat and its resolve. Compared on one timed frame, where the
  // passes' medians are that frame's own: the ratio is march's SDF pass over their sum exactly.
  // (Over several frames, a median of the frames' ratios against the medians' ratios: noise.)
  Result one = run("bench " + scene + " --size 64x36 --frames 1 --json --set quality=reference --set mode=splat --compare mode=march");
  ASSERT_EQ(one.code, 0) << one.output;
  auto o = nlohmann::json::parse(one.output);
  auto primary = [](const nlohmann::json& passes) {
    double ms = 0;
    for (const char* pass : {"cone", "splat", "sdf"}) ms += passes.contains(pass) ? passes[pass].get<double>() : 0.0;
    return ms;
  };
  double march = primary(o["compare"]["baseline"]["passes"]), splatMode = primary(o["passes"]);
  ASSERT_GT(o["passes"]["splat"].get<double>(), 0.0);
  EXPECT_NEAR(o["compare"]["ratios"]["primary_ms"].get<double>(), march / splatMode, 1e-9 * march / splatMode)
      << "the splat is part of splat mode's primary visibility, with the resolve";
  EXPECT_LT(o["compare"]["ratios"]["primary_ms"].get<double>(), march / o["passes"]["sdf"].get<double>());
}

// bench --lighting-variants: the tiled lighting's variant draws timed apart, within "lighting",
// and not counted twice in the total.
TEST(Cli, BenchTimesTheLightingVariantsWithinTheLighting) {
  std::string scene = std::string(HYBRID_SOURCE_DIR) + "/content/scenes/default.json";
  Result plain = run("bench " + scene + " --size 64x36 --frames 4 --json");
  Result r = run("bench " + scene + " --size 64x36 --frames 8 --json --lighting-variants");
  ASSERT_EQ(plain.code, 0) << plain.output;
  ASSERT_EQ(r.code, 0) << r.output;
  auto j = nlohmann::json::parse(r.output), p = nlohmann::json::parse(plain.output);
  double lighting = j["passes"]["lighting"], variants = 0, topLevel = 0;
  int drawn = 0;
  for (auto& [name, ms] : j["passes"].items()) {
    if (name.rfind("lighting[", 0) == 0) variants += ms.get<double>(), ++drawn;
    else topLevel += ms.get<double>();
  }
  for (auto& [name, ms] : p["passes"].items()) EXPECT_EQ(name.find('['), std::string::npos) << name << ": only when asked";
  EXPECT_EQ(drawn, 2) << "the default scene's tiles: with reflection rays and without";
  EXPECT_GT(variants, 0.0);
  EXPECT_LE(variants, 1.1 * lighting + 0.1) << "the variants are drawn within the lighting";
  // The total is the median of the frames' sums and the passes' the medians of their own, so only
  // one timed frame makes them comparable: its total is the sum of its top-level passes exactly.
  // (Compared over 8 frames, the noise of a loaded machine was larger than the variants.)
  Result one = run("bench " + scene + " --size 64x36 --frames 1 --json --lighting-variants");
  ASSERT_EQ(one.code, 0) << one.output;
  auto o = nlohmann::json::parse(one.output);
  double oneTopLevel = 0, oneVariants = 0;
  for (auto& [name, ms] : o["passes"].items())
    (name.find('[') == std::string::npos ? oneTopLevel : oneVariants) += ms.get<double>();
  ASSERT_GT(oneVariants, 0.0);
  EXPECT_NEAR(o["total_ms"].get<double>(), oneTopLevel, 1e-9 * oneTopLevel)
      << "the total counts each variant once, in the lighting (variants " << oneVariants << " ms)";
}

TEST(Cli, UnwritableOutputIsAFailureWithoutPartialFiles) {
  std::string scene = std::string(HYBRID_SOURCE_DIR) + "/content/scenes/default.json";
  Result r = run("render " + scene + " --size 16x16 --out /no/such/dir/x.png");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.output.rfind("error: /no/such/dir/x.png: cannot write: ", 0), 0u) << r.output;
}

// A full disk, as a write sees it: the file-size limit (RLIMIT_FSIZE, SIGXFSZ ignored) makes the
// write fail partway with EFBIG, as ENOSPC would. One line, exit 1, and neither the file nor its
// temporary left behind.
TEST(Cli, AFullDiskLeavesNoPartialFile) {
  std::string scene = std::string(HYBRID_SOURCE_DIR) + "/content/scenes/default.json";
  std::string out = tmp("full-disk.png"), aov = tmp("full-disk.pfm");
  std::filesystem::remove(out);
  std::filesystem::remove(aov);
  std::string limited = "bash -c 'trap \"\" XFSZ; ulimit -f 2; MESA_SHADER_CACHE_DISABLE=true exec " +
                        std::string(HYBRID_BINARY) + " render " + scene + " --size 128x72 --out " + out +
                        " --aov depth=" + aov + "' 2>&1";
  FILE* p = popen(limited.c_str(), "r");
  std::string text;
  char buf[4096];
  for (size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) text.append(buf, n);
  int status = pclose(p);
  ASSERT_TRUE(WIFEXITED(status)) << text;
  EXPECT_EQ(WEXITSTATUS(status), 1) << text;
  EXPECT_EQ(text.rfind("error: ", 0), 0u) << text;
  EXPECT_NE(text.find("write failed: File too large"), std::string::npos) << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(aov));
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::temp_directory_path()))
    EXPECT_EQ(e.path().filename().string().find("hybrid-cli-full-disk"), std::string::npos) << e.path();
}

TEST(Cli, RenderWritesPngAndAovs) {
  std::string scene = std::string(HYBRID_SOURCE_DIR) + "/content/scenes/default.json";
  std::string png = tmp("ok.png"), depth = tmp("depth.pfm"), normal = tmp("normal.pfm");
  Result r = run("render " + scene + " --size 48x32 --out " + png + " --aov depth=" + depth + " --aov normal=" + normal);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_GT(std::filesystem::file_size(png), 100u);
  // PFM: header, then W*H*channels float32 values.
  EXPECT_EQ(std::filesystem::file_size(depth), std::string("Pf\n48 32\n-1.0\n").size() + 48 * 32 * 4);
  EXPECT_EQ(std::filesystem::file_size(normal), std::string("PF\n48 32\n-1.0\n").size() + 48 * 32 * 12);
  // The depth AOV: the sky (top row) at +inf, the floor (bottom row) at a finite view depth.
  auto d = hybrid::readPfm(depth);
  ASSERT_TRUE(d) << d.error().message();
  EXPECT_TRUE(std::isinf(d->at(24, 0)));
  EXPECT_TRUE(std::isfinite(d->at(24, 31)));
  EXPECT_GT(d->at(24, 31), 0.05f);
  auto n = hybrid::readPfm(normal);
  ASSERT_TRUE(n);
  EXPECT_NEAR(n->at(24, 31, 1), 1.0f, 1e-2f) << "the floor faces up";
}

// Splat mode from the command line: the layer AOV holds splats (3) where the SDF layer is, and the
// bench reports the points.
TEST(Cli, RenderAndBenchInSplatMode) {
  std::string scene = std::string(HYBRID_SOURCE_DIR) + "/content/scenes/csg.json";
  std::string png = tmp("splat.png"), layer = tmp("splat_layer.pfm");
  Result r = run("render " + scene + " --size 64x36 --set mode=splat --out " + png + " --aov layer=" + layer);
  ASSERT_EQ(r.code, 0) << r.output;
  auto l = hybrid::readPfm(layer);
  ASSERT_TRUE(l) << l.error().message();
  int splats = 0, sdf = 0;
  for (float v : l->pixels) splats += v == 3.0f, sdf += v == 2.0f;
  EXPECT_GT(splats, 64 * 36 / 3);
  EXPECT_EQ(sdf, 0);
  Result b = run("bench " + scene + " --size 64x36 --frames 2 --set mode=splat --json");
  ASSERT_EQ(b.code, 0) << b.output;
  auto j = nlohmann::json::parse(b.output, nullptr, false);
  ASSERT_TRUE(j.is_object()) << b.output;
  EXPECT_GT(j["splat"]["points"].get<int>(), 1000);
  EXPECT_EQ(j["splat"]["dropped_points"].get<int>(), 0);
  EXPECT_TRUE(j["passes"].contains("splat"));
}

// The sweep's error measures move the way they must: one step per ray finds almost nothing the
// reference finds, 64 steps nearly everything, and more allowed steps are more steps taken.
TEST(Cli, BenchSweepMeasuresErrorAgainstTheReference) {
  std::string scene = std::string(HYBRID_SOURCE_DIR) + "/content/scenes/default.json", csv = tmp("sweep.csv");
  std::filesystem::remove(csv);
  Result r = run("bench " + scene + " --size 64x48 --frames 1 --json --sweep sdf.max_steps=1:64:2 --csv " + csv);
  ASSERT_EQ(r.code, 0) << r.output;
  auto j = nlohmann::json::parse(r.output);
  const auto& points = j["sweep"]["points"];
  ASSERT_EQ(points.size(), 4u);  // two values, two methods
  for (const auto& p : points) {
    bool one = p["value"] == 1.0;
    if (one) {
      EXPECT_GT(p["hit_mismatch"].get<double>(), 0.3) << p.dump();
      // (A ray that can meet nothing, out of the scene's extent at once, takes no step.)
      EXPECT_LE(p["steps_per_pixel"].get<double>(), 1.0) << p.dump();
      EXPECT_GT(p["steps_per_pixel"].get<double>(), 0.9) << p.dump();
    } else {
      EXPECT_LT(p["hit_mismatch"].get<double>(), 0.01) << p.dump();
    }
    EXPECT_GT(p["total_ms"].get<double>(), 0.0);
  }
  EXPECT_LT(points[0]["steps_per_pixel"].get<double>(), points[1]["steps_per_pixel"].get<double>());
  // Display-referred beside linear: one step finds half the surfaces, 64 steps all of them.
  EXPECT_GT(points[0]["rmse_srgb"].get<double>(), 1.3 * points[1]["rmse_srgb"].get<double>()) << points.dump();
  EXPECT_LT(points[0]["psnr_db"].get<double>(), points[1]["psnr_db"].get<double>());
  EXPECT_EQ(j["sweep"]["at_equal_error"]["metric"], "rmse_srgb, with hit_mismatch <= 0.001");
  EXPECT_TRUE(j["sweep"]["at_equal_error"]["methods"].contains("plain")) << j["sweep"]["at_equal_error"].dump();
  std::ifstream in(csv);
  std::string line;
  int lines = 0;
  while (std::getline(in, line)) ++lines;
  EXPECT_EQ(lines, 5) << "a header and one line per point";
}

TEST(Cli, InspectDescribesAScene) {
  Result r = run("inspect " + std::string(HYBRID_SOURCE_DIR) + "/content/scenes/csg.json --json");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("\"sdf_nodes\": 20"), std::string::npos) << r.output;
}

}  // namespace

namespace {
TEST(Cli, InspectGltfJson) {
  std::string assets = std::string(HYBRID_SOURCE_DIR) + "/../shared/assets/gltf/";
  if (!std::filesystem::exists(assets)) GTEST_SKIP() << "no ../shared/assets";
  Result r = run("inspect " + assets + "khronos-sample-models/Box/glTF-Embedded/Box.gltf --json");
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* key : {"\"nodes\": 2", "\"materials\": 1", "\"textures\": 0", "\"mode\": \"triangles\"",
                          "\"vertices\": 24", "\"indices\": 36", "\"material\": 0", "\"bounds\""})
    EXPECT_NE(r.output.find(key), std::string::npos) << key << "\n" << r.output;
  Result bad = run("inspect " + assets + "assimp-glTF2/RecursiveNodes/RecursiveNodes.gltf");
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(bad.output, "error: " + assets + "assimp-glTF2/RecursiveNodes/RecursiveNodes.gltf: /nodes/0: is part of a cycle in the node hierarchy\n");
}

TEST(Cli, InspectVdb) {
  std::string assets = std::string(HYBRID_SOURCE_DIR) + "/../shared/assets/vdb/";
  if (!std::filesystem::exists(assets)) GTEST_SKIP() << "no ../shared/assets";
  Result r = run("inspect " + assets + "openvdb-org-samples/smoke.vdb --json");
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* key : {"\"name\": \"density\"", "\"value_type\": \"float\"", "\"class\": \"fog volume\"",
                          "\"active_voxels\": 1049275", "\"bricks\": 3117", "\"max\": 5.71484"})
    EXPECT_NE(r.output.find(key), std::string::npos) << key << "\n" << r.output;
  // A file OpenVDB asks gigabytes for, one it loops on for ever, and one it only half reads.
  std::string regressions = std::string(HYBRID_SOURCE_DIR) + "/tests/fuzz/regressions/vdb/";
  Result oom = run("inspect " + regressions + "oom-string.vdb");
  EXPECT_EQ(oom.code, 2);
  // (How the reader's child ends differs under the sanitizers, which cannot cap its address space.)
  EXPECT_EQ(oom.output.rfind("error: " + regressions + "oom-string.vdb: OpenVDB", 0), 0u) << oom.output;
  EXPECT_EQ(std::count(oom.output.begin(), oom.output.end(), '\n'), 1) << oom.output;
#ifndef HYBRID_SANITIZE
  EXPECT_EQ(oom.output, "error: " + regressions + "oom-string.vdb: OpenVDB ran out of memory reading it (a corrupt size in the file?)\n");
#endif
  Result hang = run("inspect " + regressions + "inprocess-hang.vdb");
  EXPECT_EQ(hang.code, 2);
  EXPECT_EQ(hang.output, "error: " + regressions + "inprocess-hang.vdb: OpenVDB's reader did not finish in 10 s (stopped)\n");
  Result points = run("inspect " + assets + "arnold-usd/pointgrid.vdb");
  EXPECT_EQ(points.code, 0) << points.output;
  EXPECT_NE(points.output.find("'points': ptdataidx32"), std::string::npos) << points.output;
}
}  // namespace

// The shipped course, scripted: W held from the first frame reaches the goal within its par time,
// past both checkpoints, rolling on the floor at the marble's radius; the log has a line per frame.
// The same script twice gives the same run (--fixed-dt).
TEST(Cli, DemoScriptedRunWinsTheShippedCourse) {
  std::string course = std::string(HYBRID_SOURCE_DIR) + "/content/game/course.json";
  std::string script = std::string(HYBRID_SOURCE_DIR) + "/content/game/course_run.json";
  std::vector<std::vector<nlohmann::json>> runs;
  for (int k = 0; k < 2; ++k) {
    std::string log = tmp("course" + std::to_string(k) + ".jsonl"), png = tmp("course.png");
    std::filesystem::remove(log);
    std::filesystem::remove(png);
    // (The second run also draws every 40th frame in the reference configuration: the game is the same.)
    Result r = run("demo " + course + " --headless --size 96x54 --script " + script + " --frames 160 --fixed-dt 0.05 --log " +
                   log + " --out " + png + (k == 1 ? " --reference 40" : ""));
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("game: won after"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("frames 160: GPU median "), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("against the reference at 4 frames") != std::string::npos, k == 1) << r.output;
    EXPECT_TRUE(std::filesystem::exists(png));
    std::ifstream in(log);
    std::vector<nlohmann::json> rows;
    std::string line;
    while (std::getline(in, line)) rows.push_back(nlohmann::json::parse(line));
    ASSERT_EQ(rows.size(), 160u);
    runs.push_back(rows);
  }
  const auto& rows = runs[0];
  int won = -1;
  for (size_t i = 0; i < rows.size(); ++i) {
    const auto& row = rows[i];
    for (const char* key : {"frame", "time", "frame_ms", "state", "marble", "mode"}) ASSERT_TRUE(row.contains(key)) << key;
    EXPECT_EQ(row["frame"], int(i));
    EXPECT_NEAR(row["time"].get<double>(), 0.05 * (i + 1), 1e-9);
    EXPECT_EQ(row["mode"], "march");
    if (won < 0 && row["state"] == "won") won = int(i);
    if (won < 0) {
      EXPECT_EQ(row["state"], "playing") << "frame " << i;
    }
    EXPECT_EQ(rows[i]["marble"], runs[1][i]["marble"]) << "frame " << i << ": the runs differ";
  }
  // Every frame's GPU time; the reference's error on the frames it drew: finite (the interactive
  // image is not the reference's) and near it (a frame compared with another camera's is ~12 dB).
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_GT(runs[1][i]["gpu_ms"].get<double>(), 0.0) << "frame " << i;
    double passes = 0;  // (each pass's time, which add up to the frame's)
    for (auto& [pass, ms] : runs[1][i]["passes_ms"].items()) passes += ms.get<double>();
    EXPECT_NEAR(passes, runs[1][i]["gpu_ms"].get<double>(), 0.01) << "frame " << i;
    EXPECT_TRUE(runs[1][i]["passes_ms"].contains("lighting")) << "frame " << i;
    EXPECT_EQ(runs[1][i].contains("psnr_db"), i % 40 == 0) << "frame " << i;
    EXPECT_FALSE(rows[i].contains("psnr_db"));
    if (i % 40 == 0) {
      EXPECT_GT(runs[1][i]["psnr_db"].get<double>(), 20.0) << "frame " << i;
      EXPECT_LT(runs[1][i]["psnr_db"].get<double>(), 60.0) << "frame " << i;
      EXPECT_GT(runs[1][i]["rmse_srgb"].get<double>(), 0.0) << "frame " << i;
      EXPECT_GT(runs[1][i]["reference_gpu_ms"].get<double>(), 0.0) << "frame " << i;
    }
  }
  ASSERT_GE(won, 0) << "never reached the goal";
  EXPECT_LE(rows[won]["timer"].get<double>(), 15.0);  // the course's par
  EXPECT_EQ(rows[won]["checkpoints"], 2);
  EXPECT_EQ(rows.back()["state"], "won");
  EXPECT_EQ(rows.back()["timer"], rows[won]["timer"]);  // the timer stopped
  // On the bridge (frames 20 to 50): on the floor, height = radius within 1 %.
  for (int i = 20; i < 50; ++i) EXPECT_NEAR(rows[i]["marble"]["position"][1].get<double>(), 0.3, 0.003) << "frame " << i;
}

TEST(Cli, DemoBadScriptsAreRefusedInOneLineWithoutALog) {
  std::string course = std::string(HYBRID_SOURCE_DIR) + "/content/game/course.json";
  struct Case {
    std::string script, message;
  } cases[] = {
      {R"({"events": [{"frame": 0, "down": ["X"]}]})",
       "/events/0/down/0: unknown key \"X\" (W A S D Q E R M UP DOWN LEFT RIGHT SPACE TAB F1 SHIFT P CTRL Z Y N DELETE 1 2 3 L)"},
      {R"({"events": [{"frame": -1, "down": ["W"]}]})", "/events/0/frame: must be a frame number (an integer from 0)"},
      {R"({"events": [{"frame": 2, "mouse": [1], "button": "left"}]})", "/events/0/mouse: must be [x, y] in window pixels"},
      {R"({"events": [{"frame": 2, "mouse": [1, 2], "action": "click"}]})", "/events/0/action: must be press, release or move"},
      {R"({"events": [{"frame": 2, "keys": ["W"]}]})", "/events/0/keys: unknown key"},
      {R"({"events": {}})", "/events: must be an array of events"},
      {R"({"events": [)", "invalid JSON"},
  };
  for (const Case& c : cases) {
    std::string script = tmp("bad-script.json"), log = tmp("bad-script.jsonl");
    std::ofstream(script) << c.script;
    std::filesystem::remove(log);
    Result r = run("demo " + course + " --headless --size 32x32 --frames 3 --script " + script + " --log " + log);
    EXPECT_EQ(r.code, 2) << c.script;
    EXPECT_EQ(r.output, "error: " + script + ": " + c.message + "\n") << c.script;
    EXPECT_FALSE(std::filesystem::exists(log));
    EXPECT_FALSE(std::filesystem::exists(log + ".tmp"));
  }
}

// The editor in a real window (Xvfb), driven by scripts: N adds a sphere 3 m ahead (the image
// changes), Ctrl+S saves, Ctrl+Z undoes (the saved file comes back byte for byte), and a drag of the
// gizmo's x handle moves the node by the dragged amount.
namespace {
// A window run (under xvfb-run when there is no display); returns the scene file afterwards.
std::string windowRun(const std::string& scene, const std::string& events, int frames, const std::string& png) {
  std::string script = tmp("editor-script.json");
  std::ofstream(script) << R"({"events": [)" << events << "]}";
  std::string display = std::getenv("DISPLAY") ? "" : "xvfb-run -a -s '-screen 0 1280x720x24' ";
  Result r = run("demo " + scene + " --script " + script + " --frames " + std::to_string(frames) + " --out " + png, display);
  EXPECT_EQ(r.code, 0) << r.output;
  auto text = hybrid::readTextFile(scene);
  return text ? *text : "";
}
std::string press(int frame, const char* keys) {
  return R"({"frame": )" + std::to_string(frame) + R"(, "down": [)" + keys + R"(]}, {"frame": )" + std::to_string(frame + 1) +
         R"(, "up": [)" + keys + "]}";
}
}  // namespace

TEST(Cli, EditorScriptsAddUndoAndDragInAWindow) {
  std::string scene = tmp("editor-scene.json");
  std::filesystem::copy_file(std::string(HYBRID_SOURCE_DIR) + "/content/scenes/csg.json", scene,
                             std::filesystem::copy_options::overwrite_existing);
  // Saved once as the editor writes it: the file later states are compared with.
  std::string saved = windowRun(scene, press(10, R"("CTRL", "S")"), 16, tmp("editor-0.png"));
  ASSERT_FALSE(saved.empty());
  std::string afterUndo = windowRun(scene, press(10, R"("N")") + ", " + press(15, R"("CTRL", "S")") + ", " +
                                               press(20, R"("CTRL", "Z")") + ", " + press(25, R"("CTRL", "S")"),
                                    30, tmp("editor-1.png"));
  EXPECT_EQ(afterUndo, saved) << "undo gives back the saved file byte for byte";
  std::string added = windowRun(scene, press(10, R"("N")") + ", " + press(15, R"("CTRL", "S")"), 24, tmp("editor-2.png"));
  EXPECT_NE(added, saved);
  auto before = hybrid::readImage(tmp("editor-0.png")), after = hybrid::readImage(tmp("editor-2.png"));
  ASSERT_TRUE(before && after);
  ASSERT_EQ(before->pixels.size(), after->pixels.size());
  int changed = 0;
  for (size_t i = 0; i < before->pixels.size(); i += 4) changed += std::abs(int(before->pixels[i]) - int(after->pixels[i])) > 8;
  EXPECT_GT(changed, 1000) << "the added sphere is drawn";
  // Another sphere, its x handle dragged 80 pixels right (the added node is selected).
  auto loaded = hybrid::parseScene(added, scene);
  ASSERT_TRUE(loaded);
  hybrid::Camera cam = loaded->camera;
  glm::dvec3 p = cam.position + glm::normalize(cam.target - cam.position) * 3.0;
  glm::dvec3 tip = p + glm::dvec3(0.15 * 3.0, 0, 0);
  glm::dvec2 from = hybrid::projectToView(cam, 1280, 720, tip), to = from + glm::dvec2(80, 0);
  double expected = hybrid::axisDragDistance(cam, 1280, 720, p, {1, 0, 0}, from, to);
  auto at = [](int frame, glm::dvec2 m, const char* action) {
    return R"({"frame": )" + std::to_string(frame) + R"(, "mouse": [)" + std::to_string(m.x) + ", " + std::to_string(m.y) +
           R"(], "button": "left", "action": ")" + action + "\"}";
  };
  std::string dragged = windowRun(scene, press(10, R"("N")") + ", " + at(14, from, "move") + ", " + at(16, from, "press") + ", " +
                                             at(20, (from + to) * 0.5, "move") + ", " + at(24, to, "move") + ", " +
                                             at(28, to, "release") + ", " + press(32, R"("CTRL", "S")"),
                                  38, tmp("editor-3.png"));
  auto moved = hybrid::parseScene(dragged, scene);
  ASSERT_TRUE(moved) << dragged;
  ASSERT_EQ(moved->sdf.size(), loaded->sdf.size() + 1);
  const hybrid::SdfNode& sphere = moved->sdf.back();
  EXPECT_GT(expected, 0.2);
  EXPECT_NEAR(sphere.position.x - p.x, expected, 0.01) << "dragged " << expected << " m";
  EXPECT_NEAR(sphere.position.y, p.y, 1e-3);
  // Scale mode (3): the handle dragged to 1.5 times its distance from the centre scales by 1.5.
  glm::dvec2 centre = hybrid::projectToView(cam, 1280, 720, p);
  glm::dvec2 farther = centre + (from - centre) * 1.5;
  std::string scaled = windowRun(scene, press(10, R"("N")") + ", " + press(12, R"("3")") + ", " + at(14, from, "move") + ", " +
                                            at(16, from, "press") + ", " + at(20, farther, "move") + ", " +
                                            at(24, farther, "release") + ", " + press(28, R"("CTRL", "S")"),
                                 34, tmp("editor-4.png"));
  auto bigger = hybrid::parseScene(scaled, scene);
  ASSERT_TRUE(bigger);
  ASSERT_EQ(bigger->sdf.size(), moved->sdf.size() + 1);
  EXPECT_NEAR(bigger->sdf.back().scale, 1.5, 1e-3);
  EXPECT_NEAR(glm::length(bigger->sdf.back().position - p), 0.0, 1e-4);
  // Rotate mode (2): the z ring's point at 45 degrees dragged along the ring to 85 turns the node
  // 40 degrees about z; the ring is the gizmo's length (0.15 of the distance) around the centre.
  auto onRing = [&](double deg) {
    double a = glm::radians(deg);
    return hybrid::projectToView(cam, 1280, 720, p + 0.45 * glm::dvec3(std::cos(a), std::sin(a), 0));
  };
  std::string turned = windowRun(scene, press(10, R"("N")") + ", " + press(12, R"("2")") + ", " + at(14, onRing(45), "move") + ", " +
                                            at(16, onRing(45), "press") + ", " + at(19, onRing(65), "move") + ", " +
                                            at(22, onRing(85), "move") + ", " + at(25, onRing(85), "release") + ", " +
                                            press(28, R"("CTRL", "S")"),
                                 34, tmp("editor-5.png"));
  auto rotated = hybrid::parseScene(turned, scene);
  ASSERT_TRUE(rotated);
  ASSERT_EQ(rotated->sdf.size(), bigger->sdf.size() + 1);
  EXPECT_NEAR(rotated->sdf.back().rotationDeg.z, 40.0, 0.5) << "the ring turned by the angle dragged along it";
  EXPECT_NEAR(rotated->sdf.back().rotationDeg.x, 0.0, 0.01);
  EXPECT_NEAR(rotated->sdf.back().rotationDeg.y, 0.0, 0.01);
}

// What the window shows (--window-out): the frame scaled to the window, the panel over it. Halved
// back to the frame's size, the window's pixels right of the panel are the frame's (a bilinear
// doubling averaged back: near, not equal); under the panel they are not.
TEST(Cli, TheWindowShowsTheFrameScaledWithThePanelOverIt) {
  std::string scene = std::string(HYBRID_SOURCE_DIR) + "/content/scenes/csg.json";
  std::string frame = tmp("shown-frame.png"), shown = tmp("shown-window.png");
  std::string display = std::getenv("DISPLAY") ? "" : "xvfb-run -a -s '-screen 0 1280x720x24' ";
  Result r = run("demo " + scene + " --frames 6 --out " + frame + " --window-out " + shown, display);
  ASSERT_EQ(r.code, 0) << r.output;
  auto f = hybrid::readImage(frame), w = hybrid::readImage(shown);
  ASSERT_TRUE(f && w);
  ASSERT_EQ(std::to_string(w->width) + "x" + std::to_string(w->height), "1280x720");
  ASSERT_EQ(std::to_string(f->width) + "x" + std::to_string(f->height), "640x360");
  auto halved = [&](int x, int y, int c) {
    int sum = 0;
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx) sum += w->pixels[(size_t(2 * y + dy) * w->width + 2 * x + dx) * 4 + c];
    return sum / 4.0;
  };
  double squared = 0, panel = 0;
  int n = 0, m = 0;
  for (int y = 0; y < 360; ++y)
    for (int x = 0; x < 640; ++x)
      for (int c = 0; c < 3; ++c) {
        double d = halved(x, y, c) - f->pixels[(size_t(y) * 640 + x) * 4 + c];
        if (x >= 240) squared += d * d, ++n;               // right of the panel (the panel is 430 window pixels wide)
        if (x >= 20 && x < 200 && y >= 20 && y < 200) panel += std::abs(d), ++m;  // under it
      }
  double psnr = 10 * std::log10(255.0 * 255.0 / (squared / n));
  EXPECT_GT(psnr, 35.0) << "the window's picture is not the frame";
  EXPECT_GT(panel / m, 10.0) << "no panel over the frame";
  r = run("demo " + scene + " --headless --frames 2 --window-out " + shown);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.output, "error: --window-out needs --frames N and a window (a display, not --headless) (see `hybrid --help`)\n");
}

// The window's other paths under a script, validation on: a resize (the swapchain and the frame
// follow: the log says both sizes), P (the reference configuration drawn at this camera and
// compared: its error in that frame's log line), and a resize back; the last frame written at the
// last size. Offscreen, a resize is the frame's.
TEST(Cli, TheWindowResizesAndComparesWithTheReference) {
  std::string scene = std::string(HYBRID_SOURCE_DIR) + "/content/scenes/csg.json";
  std::string script = tmp("window-script.json"), log = tmp("window.jsonl"), png = tmp("window.png");
  std::ofstream(script) << R"({"events": [{"frame": 6, "resize": [800, 450]}, {"frame": 16, "down": ["P"]},
      {"frame": 17, "up": ["P"]}, {"frame": 24, "resize": [1280, 720]}]})";
  std::string display = std::getenv("DISPLAY") ? "" : "xvfb-run -a -s '-screen 0 1280x720x24' ";
  Result r = run("demo " + scene + " --script " + script + " --frames 34 --log " + log + " --out " + png, display);
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream in(log);
  std::vector<nlohmann::json> rows;
  for (std::string line; std::getline(in, line);) rows.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(rows.size(), 34u);
  auto size = [](const nlohmann::json& v) { return std::to_string(v[0].get<int>()) + "x" + std::to_string(v[1].get<int>()); };
  EXPECT_EQ(size(rows[2]["window"]), "1280x720");
  EXPECT_EQ(size(rows[2]["render_size"]), "640x360");  // (the window's output scale, 0.5)
  EXPECT_EQ(size(rows[14]["window"]), "800x450") << "resized at frame 6";
  EXPECT_EQ(size(rows[14]["render_size"]), "400x225");
  int compared = 0;
  for (const auto& row : rows)
    if (row.contains("reference_psnr_db")) {
      ++compared;
      EXPECT_GT(row["reference_psnr_db"].get<double>(), 25.0);  // (interactive against reference: near, not equal)
      EXPECT_LT(row["reference_psnr_db"].get<double>(), 99.0);
      EXPECT_EQ(size(row["render_size"]), "400x225");
    }
  EXPECT_EQ(compared, 1) << "P pressed once";
  EXPECT_EQ(size(rows.back()["window"]), "1280x720");
  auto image = hybrid::readImage(png);
  ASSERT_TRUE(image);
  EXPECT_EQ(std::to_string(image->width) + "x" + std::to_string(image->height), "640x360");

  std::ofstream(script) << R"({"events": [{"frame": 2, "resize": [96, 64]}]})";
  r = run("demo " + scene + " --headless --size 64x48 --script " + script + " --frames 4 --out " + png);
  ASSERT_EQ(r.code, 0) << r.output;
  image = hybrid::readImage(png);
  ASSERT_TRUE(image);
  EXPECT_EQ(std::to_string(image->width) + "x" + std::to_string(image->height), "96x64");
  std::ofstream(script) << R"({"events": [{"frame": 2, "resize": [8, 64]}]})";
  r = run("demo " + scene + " --headless --script " + script + " --frames 4 --out " + png);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.output, "error: " + script + ": /events/0/resize: must be [width, height] in pixels, each 16 to 8192\n");
}
