// The scene compiles to what it needs: value changes upload without a new shader; a structural
// change compiles off the render thread while the old pipelines keep drawing; custom GLSL errors
// name their node and line.
#include <chrono>
#include <filesystem>
#include <thread>

#include "render/render_fixture.h"

namespace hybrid::test {

static const char* kSphere = R"({"sdf": [{"shape": "sphere", "radius": 1, "position": [0, 0.5, 0]}]})";

static double meanDepth(const FrameOutputs& out) {
  double sum = 0;
  int n = 0;
  for (float d : out.depth.pixels)
    if (std::isfinite(d)) sum += d, ++n;
  return n ? sum / n : 0;
}

static void waitForBuild(Frame& f) {
  auto start = std::chrono::steady_clock::now();
  while (f.compiling()) {
    auto error = f.poll();
    ASSERT_FALSE(error) << error->message();
    ASSERT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(60));
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

TEST_F(RenderTest, ValueChangeNeedsNoNewPipeline) {
  auto f = frame(64, 64);
  ASSERT_FALSE(f->setScene(parse(kSphere), false));
  f->renderOnce();
  double before = meanDepth(f->readback());
  Scene moved = parse(R"({"sdf": [{"shape": "sphere", "radius": 1, "position": [0, 0.5, -1.5]}]})");
  ASSERT_FALSE(f->requestScene(moved));
  EXPECT_FALSE(f->compiling());  // no compile for a value change
  f->renderOnce();
  EXPECT_NEAR(meanDepth(f->readback()) - before, 1.5, 0.2);
}

// One compile per change: a glTF file drawn and used as a mesh shape is imported once, and changes
// that keep the files (an instance moved, a mesh shape added) import nothing.
TEST_F(RenderTest, AGltfFileIsImportedOncePerFrame) {
  const std::string box = sourcePath("../shared/assets/gltf/khronos-sample-models/Box/glTF-Embedded/Box.gltf");
  auto sceneWith = [&](double x, bool secondShape) {
    std::string shapes = R"({"shape": "mesh", "file": ")" + box + R"(", "position": [-1, 0.5, 0]})";
    if (secondShape) shapes += R"(, {"shape": "mesh", "file": ")" + box + R"(", "position": [1, 0.5, 0], "scale": 0.5})";
    return parse(R"({"sdf": [)" + shapes + R"(], "meshes": [{"file": ")" + box + R"(", "position": [)" +
                 std::to_string(x) + R"(, 0.5, -1]}]})");
  };
  auto f = frame(64, 48);
  ASSERT_FALSE(f->setScene(sceneWith(0, false)));
  EXPECT_EQ(f->gltfImports(), 1);
  ASSERT_FALSE(f->setScene(sceneWith(0.5, false)));
  ASSERT_FALSE(f->setScene(sceneWith(0.5, true)));
  EXPECT_EQ(f->gltfImports(), 1);
  f->renderOnce();
  EXPECT_GT(meanDepth(f->readback()), 0.0);
}

TEST_F(RenderTest, StructuralChangeKeepsTheOldPipelineDrawing) {
  auto f = frame(64, 64);
  ASSERT_FALSE(f->setScene(parse(kSphere), false));
  f->renderOnce();
  FrameOutputs sphere = f->readback();
  Scene boxes = parse(R"({"sdf": [{"op": "union", "children": [{"shape": "box", "half_size": [0.2, 0.2, 0.2]},
      {"shape": "torus", "major_radius": 1.5, "minor_radius": 0.1}]}]})");
  ASSERT_FALSE(f->requestScene(boxes));
  ASSERT_TRUE(f->compiling());
  f->renderOnce();  // still the sphere while the new pipelines compile
  FrameOutputs during = f->readback();
  EXPECT_EQ(during.depth.pixels, sphere.depth.pixels);
  waitForBuild(*f);
  f->renderOnce();
  EXPECT_NE(f->readback().depth.pixels, sphere.depth.pixels);
}

// The demo's first frames: the sky alone, then the scene with its meshes requested (a structural
// change). Until its pipelines are built the frame draws the new meshes with the old SDF pipelines:
// the mesh passes must index the new scene's instances (they read the old one's and crashed).
TEST_F(RenderTest, MeshesAddedByAStructuralChangeDrawWhileItCompiles) {
  const std::string box = sourcePath("../shared/assets/gltf/khronos-sample-models/Box/glTF-Embedded/Box.gltf");
  auto f = frame(64, 64);
  ASSERT_FALSE(f->setScene(parse(R"({"sdf": []})"), false));
  f->renderOnce();
  Scene withBox = parse(R"({"sdf": [{"shape": "torus", "major_radius": 1.5, "minor_radius": 0.1}],
                            "meshes": [{"file": ")" + box + R"(", "position": [0, 0.5, 0]}]})");
  ASSERT_FALSE(f->requestScene(withBox));
  ASSERT_TRUE(f->compiling());
  f->renderOnce();
  FrameOutputs during = f->readback();
  EXPECT_GT(std::count(during.layer.pixels.begin(), during.layer.pixels.end(), 1.0f), 100);  // the box, drawn
  waitForBuild(*f);
  f->renderOnce();
  FrameOutputs after = f->readback();
  EXPECT_GT(std::count(after.layer.pixels.begin(), after.layer.pixels.end(), 2.0f), 10);  // and the torus
}

// The game's frames: a dynamic node (SdfNode::dynamic, the marble) moves without a new shader, and
// the baked pipelines keep drawing, reading it from the uniform buffer: the image is a fresh
// frame's. Moving any other node puts the live variant back.
TEST_F(RenderTest, MovingADynamicNodeKeepsTheBakedPipelines) {
  auto sceneAt = [&](double marbleX, double otherX) {
    Scene s = parse(R"({"sdf": [{"shape": "box", "half_size": [0.4, 0.4, 0.4]}, {"shape": "sphere", "radius": 0.5}]})");
    s.sdf[0].position = {otherX, 0.4, -1};
    s.sdf[1].position = {marbleX, 0.5, 0};
    s.sdf[1].dynamic = true;
    return s;
  };
  auto f = frame(64, 48);
  ASSERT_FALSE(f->setScene(sceneAt(-1, 1), true));
  ASSERT_TRUE(f->drawingBaked());
  ASSERT_FALSE(f->requestScene(sceneAt(0.5, 1)));
  EXPECT_TRUE(f->lastRequestMovedOnlyDynamicNodes());
  EXPECT_FALSE(f->compiling());
  EXPECT_TRUE(f->drawingBaked());
  f->renderOnce();
  FrameOutputs moved = f->readback();
  FrameOutputs expected = render(sceneAt(0.5, 1), 64, 48, false);  // (live: every value from the buffer)
  EXPECT_GT(std::count(expected.layer.pixels.begin(), expected.layer.pixels.end(), 2.0f), 50);
  int differ = 0;
  for (size_t i = 0; i < moved.depth.pixels.size(); ++i)
    differ += std::fabs(moved.depth.pixels[i] - expected.depth.pixels[i]) > 1e-4f ||
              (std::isfinite(moved.depth.pixels[i]) != std::isfinite(expected.depth.pixels[i]));
  EXPECT_EQ(differ, 0);
  ASSERT_FALSE(f->requestScene(sceneAt(0.5, 1.2)));  // the box is not dynamic
  EXPECT_FALSE(f->lastRequestMovedOnlyDynamicNodes());
  EXPECT_FALSE(f->drawingBaked());
  // Baked again: the marble moving is values only (no shader text made: Frame::shaderInputsKey),
  // but not with a setting that the shaders' text holds (ao.mode, a #define), however little else
  // changed.
  auto g = frame(64, 48);
  ASSERT_FALSE(g->setScene(sceneAt(-1, 1), true));
  ASSERT_FALSE(g->requestScene(sceneAt(0.6, 1)));
  EXPECT_TRUE(g->lastRequestMovedOnlyDynamicNodes());
  EXPECT_TRUE(g->drawingBaked());
  Scene noAo = sceneAt(0.6, 1);
  noAo.settings.ao = "off";
  ASSERT_FALSE(g->requestScene(noAo));
  EXPECT_FALSE(g->lastRequestMovedOnlyDynamicNodes());
  EXPECT_FALSE(g->drawingBaked());
}

// A dynamic top-level node turning as a whole (a spinning twisted pillar): only its transform is
// the uniform buffer's (its twist and its child's box stay constants the compiler folds), the baked
// pipelines keep drawing, and the image is a fresh frame's at every turn. A dynamic node below a
// top-level one: every value of that top-level node is the buffer's.
TEST_F(RenderTest, ATurningDynamicNodeKeepsTheBakedPipelines) {
  auto sceneAt = [&](float degrees) {
    Scene s = parse(R"({"sdf": [{"shape": "plane", "normal": [0, 1, 0], "offset": -0.5},
      {"op": "twist", "rate": 1.5, "position": [0, 0.2, -1], "children": [
        {"shape": "box", "half_size": [0.3, 0.6, 0.2], "position": [0.1, 0, 0]}]}]})");
    s.sdf[1].rotationDeg = {0, degrees, 0};
    s.sdf[1].animation.spinDegPerS = {0, 40, 0};  // (a rigid transform from the start, as the game's)
    s.sdf[1].dynamic = true;
    return s;
  };
  auto program = buildSdfProgram(sceneAt(0), glm::dvec3(0.0));
  ASSERT_TRUE(program);
  const FlatNode& twist = program->nodes[program->roots[1]];
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(program->dynamic(twist.slots.base + k)) << "transform row " << k;
  EXPECT_FALSE(program->dynamic(twist.slots.base + 3));
  EXPECT_FALSE(program->dynamic(twist.slots.a)) << "its amount is baked";
  EXPECT_FALSE(program->dynamic(program->nodes[twist.children[0]].slots.base)) << "its child is baked";
  Scene nested = sceneAt(0);
  nested.sdf[1].dynamic = false, nested.sdf[1].children[0].dynamic = true;
  auto whole = buildSdfProgram(nested, glm::dvec3(0.0));
  ASSERT_TRUE(whole);
  EXPECT_TRUE(whole->dynamic(whole->nodes[whole->roots[1]].slots.a));

  auto f = frame(64, 48);
  ASSERT_FALSE(f->setScene(sceneAt(0), true));
  ASSERT_TRUE(f->drawingBaked());
  std::vector<float> lastDepth;
  for (float degrees : {25.0f, 70.0f}) {
    ASSERT_FALSE(f->requestScene(sceneAt(degrees)));
    EXPECT_TRUE(f->lastRequestMovedOnlyDynamicNodes());
    EXPECT_TRUE(f->drawingBaked());
    f->renderOnce();
    FrameOutputs turned = f->readback();
    FrameOutputs expected = render(sceneAt(degrees), 64, 48, false);
    int differ = 0, turnedSince = 0;  // (pixels unlike the fresh frame's; pixels the turn changed)
    for (size_t i = 0; i < turned.depth.pixels.size(); ++i) {
      differ += std::fabs(turned.depth.pixels[i] - expected.depth.pixels[i]) > 1e-4f ||
                (std::isfinite(turned.depth.pixels[i]) != std::isfinite(expected.depth.pixels[i]));
      turnedSince += !lastDepth.empty() && std::fabs(lastDepth[i] - expected.depth.pixels[i]) > 1e-3f;
    }
    EXPECT_EQ(differ, 0) << degrees;
    if (!lastDepth.empty()) {
      EXPECT_GT(turnedSince, 20) << "the pillar turned";
    }
    lastDepth = expected.depth.pixels;
  }
}

// A node whose material alone changes (SdfNode::dynamicMaterial, a checkpoint passed): the baked
// pipelines keep drawing, its material read from the uniform buffer (its shape and transform are
// constants), and the image is a fresh frame's.
TEST_F(RenderTest, ADynamicMaterialChangesUnderTheBakedPipelines) {
  auto sceneWith = [&](int material) {
    Scene s = parse(R"({"materials": {"red": {"color": [0.9, 0.1, 0.1]}, "blue": {"color": [0.1, 0.2, 0.9]}},
      "sdf": [{"shape": "box", "half_size": [0.4, 0.4, 0.4], "position": [1, 0.4, -1], "rotation_deg": [0, 30, 0],
               "material": "red"}, {"shape": "sphere", "radius": 0.5, "position": [-0.4, 0.5, 0], "material": "red"}]})");
    s.sdf[1].material = material;
    s.sdf[1].dynamicMaterial = true;
    return s;
  };
  auto program = buildSdfProgram(sceneWith(0), glm::dvec3(0.0));
  ASSERT_TRUE(program);
  int base = program->nodes[program->roots[1]].slots.base;
  EXPECT_FALSE(program->dynamic(base)) << "its transform is baked";
  EXPECT_TRUE(program->dynamic(base + 3)) << "its material is the buffer's";
  EXPECT_FALSE(program->dynamic(program->nodes[program->roots[0]].slots.base + 3));
  auto f = frame(64, 48);
  ASSERT_FALSE(f->setScene(sceneWith(0), true));
  ASSERT_TRUE(f->drawingBaked());
  ASSERT_FALSE(f->requestScene(sceneWith(1)));
  EXPECT_TRUE(f->lastRequestMovedOnlyDynamicNodes());
  EXPECT_FALSE(f->compiling());
  EXPECT_TRUE(f->drawingBaked());
  f->renderOnce();
  FrameOutputs changed = f->readback();
  FrameOutputs expected = render(sceneWith(1), 64, 48, false);
  // The sphere's pixels are blue now, as the fresh frame draws them.
  int blue = 0, differ = 0;
  for (size_t i = 0; i < expected.color.pixels.size() / 4; ++i) {
    const uint8_t *e = &expected.color.pixels[4 * i], *c = &changed.color.pixels[4 * i];
    blue += e[2] > 2 * e[0] + 20;
    for (int k = 0; k < 3; ++k) differ += std::abs(int(e[k]) - int(c[k])) > 1;
  }
  EXPECT_GT(blue, 50);
  EXPECT_EQ(differ, 0);
}

TEST_F(RenderTest, CustomFunctionRendersLikeTheBuiltIn) {
  FrameOutputs builtin = render(parse(kSphere), 64, 64);
  FrameOutputs custom = render(parse(R"({"sdf": [{"shape": "custom", "position": [0, 0.5, 0],
      "glsl": "float r = 1.0;\nreturn length(p) - r;"}]})"), 64, 64);
  ASSERT_EQ(builtin.depth.pixels.size(), custom.depth.pixels.size());
  for (size_t i = 0; i < builtin.depth.pixels.size(); ++i)
    if (std::isfinite(builtin.depth.pixels[i])) {
      EXPECT_NEAR(custom.depth.pixels[i], builtin.depth.pixels[i], 1e-5);
    }
}

// debug.define reaches the scene's generated shaders: the name a structural setting defines
// (lighting.model phong: LIGHTING_PHONG) draws what that setting draws, and not the default.
TEST_F(RenderTest, DebugDefineReachesTheGeneratedShaders) {
  const char* json = R"({"lights": [{"type": "directional", "direction": [-0.4, -0.8, -0.5], "intensity": 3}],
      "sdf": [{"shape": "plane"}, {"shape": "sphere", "radius": 0.5, "position": [0, 0.5, 0],
      "material": {"color": [0.9, 0.3, 0.2], "roughness": 0.3}}], "settings": {SETTING}})";
  auto with = [&](const std::string& setting) {
    std::string text = json;
    text.replace(text.find("SETTING"), 7, setting);
    return parse(text);
  };
  Rgba8Image defined = render(with(R"("debug.define": "LIGHTING_PHONG")"), 64, 64).color;
  Rgba8Image phong = render(with(R"("lighting.model": "phong")"), 64, 64).color;
  Rgba8Image ggx = render(with(R"("debug.define": "")"), 64, 64).color;
  ASSERT_EQ(defined.pixels.size(), phong.pixels.size());
  EXPECT_EQ(defined.pixels, phong.pixels);
  int differ = 0;
  for (size_t i = 0; i < ggx.pixels.size(); ++i) differ += std::abs(int(ggx.pixels[i]) - int(defined.pixels[i])) > 1;
  EXPECT_GT(differ, 200) << "channels more than a level apart: Phong's lit sphere is not GGX's";
}

TEST_F(RenderTest, CustomFunctionErrorNamesNodeAndLine) {
  Scene scene = parse(R"({"sdf": [{"shape": "plane"}, {"op": "union", "children": [
      {"shape": "custom", "glsl": "float r = 1.0;\nreturn length(p) - radius;"}]}]})");
  auto f = frame(32, 32);
  Status e = f->setScene(scene);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->where, "/sdf/1/children/0/glsl");
  EXPECT_EQ(e->what.rfind("line 2: ", 0), 0u) << e->what;
  EXPECT_NE(e->what.find("radius"), std::string::npos) << e->what;
  // A failed request leaves the last good scene drawing.
  ASSERT_FALSE(f->setScene(parse(kSphere), false));
  // The build's error, once it is done (none: it compiled).
  auto buildError = [&] {
    auto start = std::chrono::steady_clock::now();
    std::optional<Error> error;
    while (f->compiling() && !error) {
      error = f->poll();
      if (std::chrono::steady_clock::now() - start > std::chrono::seconds(60)) break;
    }
    return error;
  };
  ASSERT_FALSE(f->requestScene(scene));
  std::optional<Error> error = buildError();
  ASSERT_TRUE(error);
  EXPECT_EQ(error->where, "/sdf/1/children/0/glsl");
  f->renderOnce();
  double sphereDepth = meanDepth(f->readback());
  EXPECT_GT(sphereDepth, 0);
  // The same scene requested again (the window reads the file again) fails again, and the good
  // scene's pipelines, baked meanwhile, are not handed the failed scene's values.
  f->settle();
  waitForBuild(*f);
  ASSERT_TRUE(f->drawingBaked());
  ASSERT_FALSE(f->requestScene(scene));
  EXPECT_TRUE(f->compiling()) << "the failed scene is compiled again, so its error is reported again";
  error = buildError();
  ASSERT_TRUE(error);
  EXPECT_EQ(error->where, "/sdf/1/children/0/glsl");
  f->renderOnce();
  EXPECT_NEAR(meanDepth(f->readback()), sphereDepth, 1e-6);
}

// Values compiled in as constants draw the same image as values read from the uniform buffer.
TEST_F(RenderTest, BakedValuesDrawTheSameImageAsLiveValues) {
  Scene scene = load("content/scenes/default.json");
  auto f = frame(96, 64);
  ASSERT_FALSE(f->setScene(scene, false));
  f->renderOnce();
  FrameOutputs live = f->readback();
  // An edit, then settling: the baked variant compiles in the background and takes over.
  scene.sdf[2].position.x += 0.25f;
  ASSERT_FALSE(f->requestScene(scene));
  EXPECT_FALSE(f->compiling());
  f->settle();
  ASSERT_TRUE(f->compiling());
  waitForBuild(*f);
  EXPECT_TRUE(f->drawingBaked());
  f->renderOnce();
  FrameOutputs baked = f->readback();
  ASSERT_FALSE(f->setScene(scene, false));  // live again, same values
  EXPECT_FALSE(f->drawingBaked());
  f->renderOnce();
  FrameOutputs liveMoved = f->readback();
  int differ = 0;
  for (size_t i = 0; i < baked.depth.pixels.size(); ++i) {
    float a = baked.depth.pixels[i], b = liveMoved.depth.pixels[i];
    if (std::isinf(a) != std::isinf(b) || (!std::isinf(a) && std::abs(a - b) > 1e-3f * a)) ++differ;
  }
  EXPECT_LE(differ, int(baked.depth.pixels.size() / 200)) << "constant folding changed the march";
  EXPECT_NE(live.depth.pixels, liveMoved.depth.pixels);  // the edit did move the sphere
}

TEST_F(RenderTest, EveryContentSceneRendersWithoutValidationMessages) {
  int scenes = 0;
  for (auto& entry : std::filesystem::directory_iterator(sourcePath("content/scenes"))) {
    if (entry.path().extension() != ".json") continue;
    Scene scene = load("content/scenes/" + entry.path().filename().string());
    bool assetsMissing = false;  // scenes that show the shared glTF samples need ../shared/assets
    for (const MeshInstance& m : scene.meshes) assetsMissing |= !std::filesystem::exists(m.file);
    if (assetsMissing && !std::filesystem::exists(sourcePath("../shared/assets"))) continue;
    FrameOutputs out = render(scene, 64, 48);
    EXPECT_EQ(out.color.width, 64) << entry.path();
    ++scenes;
  }
  EXPECT_GE(scenes, 7);
}

}  // namespace hybrid::test
