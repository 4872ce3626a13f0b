// Golden images, one per feature, 128x96. Tolerance: 99% of pixels within 10/255 per channel and a
// mean difference below 1.5/255 (lavapipe is deterministic; the slack absorbs LLVM code-generation
// differences between CPUs). HYBRID_UPDATE_GOLDENS=1 rewrites them (tools/update_goldens.sh).
#include <cstdlib>
#include <filesystem>

#include "core/image_io.h"
#include "render/render_fixture.h"

namespace hybrid::test {

// Compares `image` with tests/render/golden/NAME.png (or rewrites it under HYBRID_UPDATE_GOLDENS);
// on failure writes NAME.actual.png beside the test for a look.
static void expectGolden(const std::string& name, const Rgba8Image& image) {
  std::string golden = sourcePath("tests/render/golden/" + name + ".png");
  if (std::getenv("HYBRID_UPDATE_GOLDENS")) {
    ASSERT_FALSE(writePng(golden, image));
    return;
  }
  auto expected = readImage(golden);
  ASSERT_TRUE(expected) << expected.error().message();
  ASSERT_EQ(expected->width, image.width);
  ASSERT_EQ(expected->height, image.height);
  size_t far = 0, pixels = size_t(image.width) * image.height;
  double sum = 0;
  for (size_t p = 0; p < pixels; ++p) {
    int worst = 0;
    for (int ch = 0; ch < 3; ++ch) {
      int d = std::abs(int(image.pixels[4 * p + ch]) - int(expected->pixels[4 * p + ch]));
      worst = std::max(worst, d);
      sum += d;
    }
    if (worst > 10) ++far;
  }
  double mean = sum / (3.0 * pixels);
  if (far > pixels / 100 || mean > 1.5) {
    writePng(name + ".actual.png", image);
    ADD_FAILURE() << name << ": " << far << " pixels differ by more than 10/255, mean difference " << mean
                  << "; wrote " << name << ".actual.png";
  }
}

struct GoldenCase {
  const char* name;
  const char* scene;
  std::vector<std::string> sets;
};

class Golden : public RenderTest, public ::testing::WithParamInterface<GoldenCase> {};

TEST_P(Golden, MatchesGoldenImage) {
  const GoldenCase& c = GetParam();
  Scene scene = load(c.scene);
  for (const std::string& kv : c.sets) {
    size_t eq = kv.find('=');
    ASSERT_FALSE(setSetting(scene.settings, kv.substr(0, eq), kv.substr(eq + 1)));
  }
  FrameOutputs out = render(scene, 128, 96);
  expectGolden(c.name, out.color);
}

INSTANTIATE_TEST_SUITE_P(
    Features, Golden,
    ::testing::Values(GoldenCase{"default_ggx", "content/scenes/default.json", {}},
                      GoldenCase{"default_phong", "content/scenes/default.json", {"lighting.model=phong"}},
                      GoldenCase{"default_no_shadows", "content/scenes/default.json", {"shadow.enabled=false"}},
                      GoldenCase{"default_no_reflections", "content/scenes/default.json", {"reflection.enabled=false"}},
                      GoldenCase{"cornell1_normal_ao", "content/scenes/cornell1.json", {}},
                      GoldenCase{"cornell1_fast_ao", "content/scenes/cornell1.json", {"ao.mode=fast"}},
                      GoldenCase{"cornell2_mirror", "content/scenes/cornell2.json", {}},
                      GoldenCase{"cornell3_rough_metals", "content/scenes/cornell3.json", {}},
                      GoldenCase{"fractals", "content/scenes/fractals.json", {}},
                      GoldenCase{"csg", "content/scenes/csg.json", {}},
                      GoldenCase{"domain", "content/scenes/domain.json", {}}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace hybrid::test

namespace hybrid::test {
// glTF materials as the models should look: textures (BoxTextured), vertex colours, the Damaged
// Helmet with all five maps, composited with SDF shapes.
static std::string meshScene(const std::string& file, const std::string& camera) {
  return R"({"camera": )" + camera + R"(, "lights": [{"type": "directional", "direction": [-0.5, -0.8, -0.6], "intensity": 3}],
    "sdf": [{"shape": "plane", "offset": -0.6, "material": {"color": [0.4, 0.4, 0.42]}}],
    "meshes": [{"file": ")" + std::string(HYBRID_SOURCE_DIR) + "/../shared/assets/gltf/" + file + R"("}]})";
}

TEST_F(RenderTest, MeshGoldens) {
  if (!std::filesystem::exists(std::string(HYBRID_SOURCE_DIR) + "/../shared/assets/gltf")) GTEST_SKIP() << "no assets";
  struct { const char* name; std::string json; } cases[] = {
      {"mesh_box_textured", meshScene("assimp-glTF2/BoxTextured-glTF/BoxTextured.gltf",
                                      R"({"position": [1.2, 1.0, 1.8], "target": [0, 0, 0]})")},
      {"mesh_box_vertex_colors", meshScene("khronos-sample-models/BoxVertexColors/glTF-Embedded/BoxVertexColors.gltf",
                                           R"({"position": [1.2, 1.0, 1.8], "target": [0, 0, 0]})")},
      {"mesh_damaged_helmet", meshScene("other/DamagedHelmet-mjurczyk/damaged_helmet.glb",
                                        R"({"position": [0.3, 0.4, 2.6], "target": [0, 0, 0]})")},
  };
  for (auto& c : cases) expectGolden(c.name, render(parse(c.json), 128, 96).color);
}
}  // namespace hybrid::test
