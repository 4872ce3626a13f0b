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
                      GoldenCase{"domain", "content/scenes/domain.json", {}},
                      GoldenCase{"csg_splat_disc", "content/scenes/csg.json", {"mode=splat"}},
                      GoldenCase{"csg_splat_brush", "content/scenes/csg.json", {"mode=splat", "splat.style=brush"}}),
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

namespace hybrid::test {
// Mesh distance fields (render/mesh_fields.h): shadow and reflection rays see meshes and SDFs
// alike. Each case is a golden, and against the same scene without the thing that should show
// (mesh.distance_fields off, or without the SDF shape), pixels of the layer that should change
// must change that way.
namespace {
std::string fieldScene(const std::string& sdf, const std::string& meshes, const std::string& camera) {
  return R"({"camera": )" + camera + R"(, "lights": [{"type": "directional", "direction": [0.35, -1, -0.25], "intensity": 3, "radius": 0.02}],
    "sky": {"zenith": [0.3, 0.45, 0.8], "horizon": [0.85, 0.9, 1.0]},
    "sdf": [)" + sdf + R"(], "meshes": [)" + meshes + "]}";
}
std::string gltf(const std::string& sharedOrData, glm::vec3 at, float scale) {
  char place[128];
  std::snprintf(place, sizeof place, R"(, "position": [%g, %g, %g], "scale": %g})", at.x, at.y, at.z, scale);
  return R"({"file": ")" + sharedOrData + "\"" + place;
}
const std::string kBox = std::string(HYBRID_SOURCE_DIR) + "/../shared/assets/gltf/khronos-sample-models/Box/glTF-Embedded/Box.gltf";
const std::string kPlane = R"({"shape": "plane", "offset": 0, "material": {"color": [0.7, 0.7, 0.7], "roughness": 0.9}})";
const std::string kLooking = R"({"position": [0, 2.6, 3.4], "target": [0, 0.4, 0], "fov_y_deg": 45})";

// Pixels of `layer` in both images where `changed` is darker (or, with brighter, lighter) by more
// than 30/255, and where it moved the other way by more than 10/255.
struct Change {
  int wanted = 0, against = 0;
};
Change compare(const FrameOutputs& changed, const FrameOutputs& base, float layer, bool brighter) {
  Change c;
  for (int y = 0; y < base.color.height; ++y)
    for (int x = 0; x < base.color.width; ++x) {
      if (changed.layer.at(x, y) != layer || base.layer.at(x, y) != layer) continue;
      size_t i = (size_t(y) * base.color.width + x) * 4;
      int d = 0;
      for (int ch = 0; ch < 3; ++ch) d += int(changed.color.pixels[i + ch]) - int(base.color.pixels[i + ch]);
      d = (brighter ? d : -d) / 3;
      c.wanted += d > 30;
      c.against += d < -10;
    }
  return c;
}
}  // namespace

TEST_F(RenderTest, MeshFieldGoldens) {
  if (!std::filesystem::exists(kBox)) GTEST_SKIP() << "no assets";
  auto setting = [](Scene s, const char* key, const char* value) {
    EXPECT_FALSE(setSetting(s.settings, key, value));
    return s;
  };
  {  // A glTF box casts a soft shadow on the SDF floor.
    Scene s = parse(fieldScene(kPlane, gltf(kBox, {0, 0.9f, 0}, 0.8f), kLooking));
    FrameOutputs on = render(s, 128, 96), off = render(setting(s, "mesh.distance_fields", "false"), 128, 96);
    expectGolden("mesh_field_shadow_on_sdf", on.color);
    Change c = compare(on, off, LAYER_SDF, false);
    EXPECT_GT(c.wanted, 150) << "the box's shadow on the floor";
    EXPECT_LT(c.against, 10) << "a mesh's field only occludes";
  }
  {  // An SDF sphere casts one on a glTF floor.
    std::string floor = gltf(sourcePath("tests/data/gltf/floor_quad.gltf"), {0, 0, 0}, 8);
    Scene with = parse(fieldScene(R"({"shape": "sphere", "radius": 0.5, "position": [0, 0.9, 0]})", floor, kLooking));
    Scene without = parse(fieldScene(R"({"shape": "sphere", "radius": 0.5, "position": [0, 30, -80]})", floor, kLooking));
    FrameOutputs on = render(with, 128, 96), base = render(without, 128, 96);
    expectGolden("mesh_field_sdf_shadow_on_mesh", on.color);
    EXPECT_GT(compare(on, base, LAYER_MESH, false).wanted, 100) << "the sphere's shadow on the glTF floor";
  }
  {  // A mirror SDF sphere reflects a mesh.
    std::string chrome = R"({"shape": "sphere", "radius": 0.6, "position": [-0.5, 0.6, 0], "material": {"color": [0.95, 0.95, 0.95], "metallic": 1, "roughness": 0}})";
    Scene s = parse(fieldScene(kPlane + ", " + chrome, gltf(kBox, {0.9f, 0.5f, 0.4f}, 0.9f),
                               R"({"position": [0, 1.2, 3.2], "target": [0, 0.5, 0], "fov_y_deg": 40})"));
    FrameOutputs on = render(s, 128, 96), off = render(setting(s, "mesh.distance_fields", "false"), 128, 96);
    expectGolden("mesh_field_mirror_sphere", on.color);
    Change darker = compare(on, off, LAYER_SDF, false), lighter = compare(on, off, LAYER_SDF, true);
    EXPECT_GT(darker.wanted + lighter.wanted, 40) << "the box in the sphere, where sky and floor were";
  }
  {  // A metal glTF floor reflects an SDF sphere.
    std::string mirror = gltf(sourcePath("tests/data/gltf/mirror_quad.gltf"), {0, 0, 0}, 8);
    std::string red = R"({"shape": "sphere", "radius": 0.5, "position": [0, 0.7, 0], "material": {"color": [0.9, 0.1, 0.1]}})";
    std::string away = R"({"shape": "sphere", "radius": 0.5, "position": [0, 30, -80], "material": {"color": [0.9, 0.1, 0.1]}})";
    FrameOutputs on = render(parse(fieldScene(red, mirror, kLooking)), 128, 96);
    FrameOutputs base = render(parse(fieldScene(away, mirror, kLooking)), 128, 96);
    expectGolden("mesh_field_metal_mesh", on.color);
    Change c = compare(on, base, LAYER_MESH, false), l = compare(on, base, LAYER_MESH, true);
    EXPECT_GT(c.wanted + l.wanted, 60) << "the red sphere in the metal floor";
  }
}
}  // namespace hybrid::test

namespace hybrid::test {
// A glTF mesh as a shape of the SDF tree: smooth-unioned with a sphere, and on its own the same
// surface as the SDF box it is (Box.gltf is the unit cube): hits agree, depths within two voxels.
TEST_F(RenderTest, MeshShapeBlendsAndMatchesTheShapeItIs) {
  if (!std::filesystem::exists(kBox)) GTEST_SKIP() << "no assets";
  const std::string camera = R"({"position": [0.4, 1.6, 3.0], "target": [0, 0.5, 0], "fov_y_deg": 45})";
  std::string blend = R"({"op": "smooth_union", "radius": 0.25, "position": [0, 0.6, 0], "material": {"color": [0.2, 0.5, 0.9]},
      "children": [{"shape": "mesh", "file": ")" + kBox + R"("}, {"shape": "sphere", "radius": 0.4, "position": [0.5, 0.35, 0]}]})";
  FrameOutputs blended = render(parse(fieldScene(kPlane + ", " + blend, "", camera)), 128, 96);
  expectGolden("mesh_shape_smooth_union", blended.color);

  auto alone = [&](const std::string& shape) {
    return render(parse(fieldScene(kPlane + R"(, {"position": [0, 0.6, 0], "rotation_deg": [0, 25, 0], )" + shape + "}", "", camera)), 128, 96);
  };
  FrameOutputs mesh = alone(R"("shape": "mesh", "file": ")" + kBox + "\"");
  FrameOutputs box = alone(R"("shape": "box", "half_size": [0.5, 0.5, 0.5])");
  int both = 0, mismatch = 0, far = 0;
  for (int y = 0; y < 96; ++y)
    for (int x = 0; x < 128; ++x) {
      float a = mesh.depth.at(x, y), b = box.depth.at(x, y);
      bool ha = a < 2.5f, hb = b < 2.5f;  // the box is nearer than the floor behind it
      if (ha != hb) ++mismatch;
      if (!(ha && hb)) continue;
      ++both;
      if (std::abs(a - b) > 2.0f / 64) ++far;  // two voxels at 64 across the unit cube
    }
  EXPECT_GT(both, 800);
  EXPECT_LT(mismatch, 60) << "only at the silhouette";
  EXPECT_LT(far, both / 100);
}
}  // namespace hybrid::test


namespace hybrid::test {
// The generated cumulus (content/clouds/cumulus.vdb) lit from two sun angles: from beside and
// above the camera (its sunlit face) and from behind it (backlit: the silver lining of the forward
// lobe), over a floor it shadows.
static std::string cloudScene(const char* sun) {
  return R"({"camera": {"position": [0, 4, 26], "target": [0, 9, 0], "fov_y_deg": 50, "far": 500},
    "lights": [{"type": "directional", "direction": )" + std::string(sun) + R"(, "intensity": 4, "radius": 0.02}],
    "sdf": [{"shape": "plane", "material": {"color": [0.45, 0.5, 0.42], "roughness": 0.9}}],
    "volumes": [{"file": ")" + sourcePath("content/clouds/cumulus.vdb") + R"(", "position": [0, 6, 0], "density": 6, "albedo": 0.95, "phase_g": 0.5}]})";
}

TEST_F(RenderTest, CloudGoldens) {
  expectGolden("cloud_cumulus_sunlit", render(parse(cloudScene("[0.4, -0.6, -0.7]")), 128, 96).color);
  expectGolden("cloud_cumulus_backlit", render(parse(cloudScene("[-0.2, -0.35, 0.9]")), 128, 96).color);
}
}  // namespace hybrid::test
