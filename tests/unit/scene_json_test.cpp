#include <gtest/gtest.h>

#include <filesystem>

#include "core/file_io.h"
#include "scene/scene_json.h"

using namespace hybrid;

TEST(SceneJson, ParsesTheDesignExample) {
  auto s = parseScene(R"({
    "camera": {"position": [0, 1.5, 6], "target": [0, 0.5, 0], "fov_y_deg": 50},
    "materials": {"red": {"color": [0.8, 0.1, 0.1], "metallic": 0, "roughness": 0.5}},
    "sdf": [
      {"op": "smooth_union", "radius": 0.3, "children": [
        {"shape": "sphere", "radius": 1, "position": [0, 1, 0], "material": "red"},
        {"shape": "box", "half_size": [0.5, 0.5, 0.5], "position": [1, 1, 0], "rotation_deg": [0, 45, 0]}]},
      {"shape": "plane", "normal": [0, 1, 0], "offset": 0}],
    "settings": {"sdf.max_steps": 64}})",
                      "a.json");
  ASSERT_TRUE(s) << s.error().message();
  ASSERT_EQ(s->sdf.size(), 2u);
  EXPECT_EQ(s->sdf[0].kind, NodeKind::smooth_union);
  EXPECT_EQ(s->sdf[0].children[0].material, 1);
  EXPECT_EQ(s->settings.sdfMaxSteps, 64);
}

struct BadCase {
  const char* json;
  const char* message;
};

class SceneJsonErrors : public ::testing::TestWithParam<BadCase> {};

TEST_P(SceneJsonErrors, NameTheJsonPath) {
  auto s = parseScene(GetParam().json, "scenes/a.json");
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().message(), GetParam().message);
}

INSTANTIATE_TEST_SUITE_P(
    All, SceneJsonErrors,
    ::testing::Values(
        BadCase{R"({"sdf": [{"shape": "sphere", "radius": -1}]})", "scenes/a.json: /sdf/0/radius: must be a positive number"},
        BadCase{R"({"sdf": [{"shape": "blob"}]})", "scenes/a.json: /sdf/0/shape: unknown shape \"blob\""},
        BadCase{R"({"sdf": [{"shape": "box"}]})", "scenes/a.json: /sdf/0: missing \"half_size\""},
        BadCase{R"({"sdf": [{"shape": "sphere", "radius": "1"}]})", "scenes/a.json: /sdf/0/radius: must be a positive number"},
        BadCase{R"({"sdf": [{"op": "union", "children": [{"shape": "sphere", "radius": 1e999}]}]})",
                "scenes/a.json: invalid JSON: number overflow parsing '1e999'"},
        BadCase{R"({"sdf": [{"op": "twist", "rate": 1, "children": []}]})",
                "scenes/a.json: /sdf/0/children: must be a non-empty array of nodes"},
        BadCase{R"({"sdf": [{"shape": "sphere", "radius": 1, "position": [0, NaN, 0]}]})",
                "scenes/a.json: line 1, column 59: invalid JSON: syntax error while parsing value - invalid literal; last read: '0, N'"},
        BadCase{R"({"camera": {"near": 1, "far": 0.5}})", "scenes/a.json: /camera/far: must be greater than near"},
        BadCase{R"({"sdf": [{"shape": "sphere", "radius": 1, "material": "nope"}]})",
                "scenes/a.json: /sdf/0/material: no material named \"nope\""},
        BadCase{R"({"sdf": [{"shape": "sphere", "radius": 1, "colour": [1, 0, 0]}]})", "scenes/a.json: /sdf/0/colour: unknown key"},
        BadCase{R"({"settings": {"sdf.max_steps": -3}})", "scenes/a.json: /settings/sdf.max_steps: must be in [1, 4096]"},
        BadCase{R"([1, 2])", "scenes/a.json: /: must be an object"}));

TEST(SceneJson, SaveThenLoadKeepsTheScene) {
  for (const char* name : {"default", "csg", "domain", "fractals", "cornell3"}) {
    std::string path = std::string(HYBRID_SOURCE_DIR) + "/content/scenes/" + name + ".json";
    auto a = loadScene(path);
    ASSERT_TRUE(a) << a.error().message();
    auto b = parseScene(sceneToJson(*a), path);
    ASSERT_TRUE(b) << b.error().message();
    EXPECT_EQ(sceneToJson(*b), sceneToJson(*a)) << name;
    EXPECT_EQ(b->sdf.size(), a->sdf.size());
    EXPECT_EQ(b->materials.size(), a->materials.size());
  }
}

// Inputs the fuzzer once crashed on (tools/fuzz.sh), replayed.
TEST(SceneJson, FuzzRegressions) {
  for (auto& e : std::filesystem::directory_iterator(std::string(HYBRID_SOURCE_DIR) + "/tests/fuzz/regressions/scene")) {
    auto text = readTextFile(e.path().string());
    ASSERT_TRUE(text);
    auto s = parseScene(*text, e.path().string());
    if (!s) {
      EXPECT_EQ(s.error().message().find('\n'), std::string::npos);
    }
  }
}

// A saved file reads like one a person writes: short arrays and small objects on one line, keys
// in the order they are written, 2 not 2.0, and it loads back to the same scene.
TEST(SceneJson, SavedFilesReadLikeWrittenOnes) {
  std::string path = std::string(HYBRID_SOURCE_DIR) + "/content/game/course.json";
  auto scene = loadScene(path);
  ASSERT_TRUE(scene) << scene.error().message();
  std::string text = sceneToJson(*scene);
  std::istringstream lines(text);
  std::string line;
  int count = 0;
  while (std::getline(lines, line)) {
    ++count;
    EXPECT_LE(line.size(), 120u) << line;
    std::string t = line.substr(line.find_first_not_of(' '));
    EXPECT_FALSE(!t.empty() && (std::isdigit(t[0]) || t[0] == '-')) << "a number on its own line: " << line;
  }
  EXPECT_LT(count, 200);  // (one value a line: over 600)
  EXPECT_NE(text.find(R"(    "position": [0, 1.6, 3.2],)"), std::string::npos);
  EXPECT_NE(text.find(R"({ "name": "start pad", "shape": "box", "position": [0, -0.5, 0], "material": "pad",)"), std::string::npos);
  auto again = parseScene(text, path);
  ASSERT_TRUE(again) << again.error().message();
  EXPECT_EQ(sceneToJson(*again), text);
  EXPECT_EQ(again->sdf[0].name, "start pad");
  EXPECT_EQ(again->meshes.size(), 3u);
  EXPECT_EQ(again->volumes.size(), 2u);
  ASSERT_TRUE(again->game);
  EXPECT_EQ(again->game->checkpoints.size(), 2u);
}
