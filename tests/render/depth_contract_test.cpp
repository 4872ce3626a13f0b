// DESIGN.md's depth contract against an analytic reference in double precision, per pixel: a glTF
// box (the Khronos sample, a unit cube) and analytic SDF shapes, composited by depth. Away from a
// one-pixel band around silhouettes and intersection curves: no pixel with the wrong layer, and
// depth within 1e-5 relative of the reference.
#include <cmath>
#include <filesystem>
#include <functional>
#include <optional>

#include "render/render_fixture.h"
#include "scene/camera.h"

namespace hybrid::test {

namespace {

struct Ray {
  glm::dvec3 o, d;  // d unit
};

// The nearest hit of a ray with an axis-aligned box (centre c, half size h): slab test.
std::optional<double> hitBox(const Ray& r, glm::dvec3 c, glm::dvec3 h) {
  double t0 = -1e300, t1 = 1e300;
  for (int i = 0; i < 3; ++i) {
    double inv = 1.0 / r.d[i];
    double a = (c[i] - h[i] - r.o[i]) * inv, b = (c[i] + h[i] - r.o[i]) * inv;
    t0 = std::max(t0, std::min(a, b));
    t1 = std::min(t1, std::max(a, b));
  }
  if (t1 < t0 || t1 < 0) return std::nullopt;
  return t0 > 0 ? t0 : 0.0;
}

std::optional<double> hitSphere(const Ray& r, glm::dvec3 c, double radius) {
  glm::dvec3 oc = r.o - c;
  double b = glm::dot(oc, r.d), q = glm::dot(oc, oc) - radius * radius, disc = b * b - q;
  if (disc < 0) return std::nullopt;
  double t = -b - std::sqrt(disc);
  if (t < 0) t = -b + std::sqrt(disc) >= 0 && q < 0 ? 0.0 : -1.0;
  if (t < 0) return std::nullopt;
  return t;
}

std::optional<double> hitPlaneY(const Ray& r, double y) {
  if (std::abs(r.d.y) < 1e-12) return std::nullopt;
  double t = (y - r.o.y) / r.d.y;
  if (t < 0) return std::nullopt;
  return t;
}

struct Case {
  const char* name;
  const char* json;  // scene (the box mesh at `box`)
  glm::dvec3 boxCentre;
  double boxHalf;
  std::function<std::optional<double>(const Ray&)> sdf;  // the SDF layer's analytic hit
};

std::string boxFile() {
  return std::string(HYBRID_SOURCE_DIR) + "/../shared/assets/gltf/khronos-sample-models/Box/glTF-Embedded/Box.gltf";
}

}  // namespace

// The cases at render scale 1, at 0.5 in one frame with no history (the SDF layer from a quarter
// of the output's pixels, the mesh exact at every one), and at 0.5 once a still view has shaded
// every pixel (temporal reuse: then exactly as at scale 1).
enum class Config { reference, halfOneFrame, halfConverged };
class DepthContract : public RenderTest, public ::testing::WithParamInterface<std::tuple<int, Config>> {};

static const std::vector<Case>& cases() {
  static const std::vector<Case> all = {
      {"sphere_intersects_box",
       R"({"camera": {"position": [0.6, 0.9, 3], "target": [0, 0, 0], "near": 0.05, "far": 100},
           "sdf": [{"shape": "sphere", "radius": 0.55, "position": [0.45, 0.1, 0.2]}],
           "meshes": [{"file": "BOX", "position": [0, 0, 0]}]})",
       {0, 0, 0}, 0.5, [](const Ray& r) { return hitSphere(r, {0.45, 0.1, 0.2}, 0.55); }},
      {"plane_cuts_box",
       R"({"camera": {"position": [1.2, 1.6, 2.5], "target": [0, 0, 0], "near": 0.05, "far": 100},
           "sdf": [{"shape": "plane", "normal": [0, 1, 0], "offset": 0.1}],
           "meshes": [{"file": "BOX", "position": [0, 0, 0]}]})",
       {0, 0, 0}, 0.5, [](const Ray& r) { return hitPlaneY(r, 0.1); }},
      {"near_plane",
       R"({"camera": {"position": [0, 0, 0.3], "target": [0, 0, 0], "near": 0.01, "far": 100},
           "sdf": [{"shape": "sphere", "radius": 0.03, "position": [0.02, 0.01, 0.2]}],
           "meshes": [{"file": "BOX", "position": [0, 0, 0], "scale": 0.1}]})",
       {0, 0, 0}, 0.05, [](const Ray& r) { return hitSphere(r, {0.02, 0.01, 0.2}, 0.03); }},
      {"far_plane",
       R"({"camera": {"position": [0, 20, 480], "target": [0, 0, 0], "near": 0.5, "far": 500},
           "sdf": [{"shape": "sphere", "radius": 20, "position": [16, 4, 5]}],
           "meshes": [{"file": "BOX", "position": [0, 0, 0], "scale": 40}]})",
       {0, 0, 0}, 20, [](const Ray& r) { return hitSphere(r, {16, 4, 5}, 20); }},
      {"grazing",
       R"({"camera": {"position": [-3, 0.12, 2.5], "target": [1, 0.0, -1], "near": 0.05, "far": 100},
           "sdf": [{"shape": "plane", "normal": [0, 1, 0], "offset": -0.02}],
           "meshes": [{"file": "BOX", "position": [0, 0.3, 0], "scale": 0.6}]})",
       {0, 0.3, 0}, 0.3, [](const Ray& r) { return hitPlaneY(r, -0.02); }},
      {"camera_inside_sdf",
       R"({"camera": {"position": [0, 0, 2], "target": [0, 0, 0], "near": 0.05, "far": 100},
           "sdf": [{"shape": "sphere", "radius": 3, "position": [0, 0, 0]}],
           "meshes": [{"file": "BOX", "position": [0, 0, 0]}]})",
       {0, 0, 0}, 0.5, [](const Ray& r) { return hitSphere(r, {0, 0, 0}, 3); }},
  };
  return all;
}

TEST_P(DepthContract, MatchesAnalyticReference) {
  if (!std::filesystem::exists(boxFile())) GTEST_SKIP() << "no ../shared/assets";
  const Case& c = cases()[std::get<0>(GetParam())];
  Config config = std::get<1>(GetParam());
  std::string json = c.json;
  json.replace(json.find("BOX"), 3, boxFile());
  Scene scene = parse(json);
  scene.settings.ao = "off";
  const int W = 160, H = 120;
  FrameOutputs out;
  bool oneFrame = config == Config::halfOneFrame;
  if (config == Config::reference) {
    out = render(scene, W, H);
  } else {
    scene.settings.renderScale = 0.5f;
    scene.settings.temporal = oneFrame ? "off" : "on";
    auto f = frame(W, H);
    ASSERT_FALSE(f->setScene(scene));
    for (int i = 0; i < (oneFrame ? 1 : 4); ++i) f->renderOnce();
    out = f->readback();
  }
  CameraBasis cam = cameraBasis(scene.camera, W, H);

  // Reference layer and view depth per pixel.
  std::vector<float> layer(W * H), depth(W * H);
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      glm::dvec3 ray = pixelRay(cam, i, j, W, H);
      double len = glm::length(ray);
      Ray r{cam.position, ray / len};
      double tNear = cam.near * len, tFar = cam.far * len;
      auto m = hitBox(r, c.boxCentre, glm::dvec3(c.boxHalf));
      auto s = c.sdf(r);
      if (s && *s < tNear) s = tNear;  // inside the solid: the near plane is its surface
      if (m && (*m < tNear || *m > tFar)) m.reset();
      if (s && *s > tFar) s.reset();
      int k = j * W + i;
      if (s && (!m || *s <= *m)) layer[k] = 2, depth[k] = float(*s / len);
      else if (m) layer[k] = 1, depth[k] = float(*m / len);
      else layer[k] = 0, depth[k] = INFINITY;
    }
  int wrongLayer = 0, badDepth = 0, compared = 0;
  double worst = 0;
  for (int j = 1; j < H - 1; ++j)
    for (int i = 1; i < W - 1; ++i) {
      int k = j * W + i;
      // A silhouette or intersection curve within one pixel; from one frame at scale 0.5, within
      // three where it is the SDF's (the one pixel of scale 1 and the two between its samples).
      bool band = false;
      for (int dj = -3; dj <= 3; ++dj)
        for (int di = -3; di <= 3; ++di) {
          int n = std::clamp(j + dj, 0, H - 1) * W + std::clamp(i + di, 0, W - 1);
          bool near = std::abs(di) <= 1 && std::abs(dj) <= 1;
          bool sdfEdge = oneFrame && (layer[n] == 2 || layer[k] == 2);
          if ((near || sdfEdge) && layer[n] != layer[k]) band = true;
        }
      if (band) continue;
      ++compared;
      if (out.layer.at(i, j) != layer[k]) {
        ++wrongLayer;
        continue;
      }
      if (layer[k] == 0) continue;
      double rel = std::abs(out.depth.at(i, j) - depth[k]) / depth[k];
      // Below scale 1 an SDF pixel between samples is on a sample's tangent plane: off by the
      // surface's curvature over a pixel or two. Mesh pixels and sampled pixels stay exact.
      bool between = oneFrame && layer[k] == 2 && (i % 2 != 0 || j % 2 != 0);
      double tolerance = between ? 1e-2 : 1e-5;
      worst = std::max(worst, rel / tolerance);
      if (rel > tolerance) ++badDepth;
    }
  EXPECT_GT(compared, W * H / 2);
  EXPECT_EQ(wrongLayer, 0) << c.name;
  EXPECT_EQ(badDepth, 0) << c.name << ": worst relative depth error " << worst << " times its tolerance";
}

INSTANTIATE_TEST_SUITE_P(Cases, DepthContract,
                         ::testing::Combine(::testing::Range(0, int(cases().size())),
                                            ::testing::Values(Config::reference, Config::halfOneFrame,
                                                              Config::halfConverged)),
                         [](const auto& info) {
                           Config c = std::get<1>(info.param);
                           return std::string(cases()[std::get<0>(info.param)].name) +
                                  (c == Config::halfOneFrame ? "_half_scale_one_frame"
                                   : c == Config::halfConverged ? "_half_scale_converged" : "");
                         });

// A mesh and an SDF surface at the same world point get depths within a few ulp: the same box
// as a glTF mesh and as an SDF box, rendered apart.
TEST_F(RenderTest, CoincidentMeshAndSdfSurfacesAgree) {
  if (!std::filesystem::exists(boxFile())) GTEST_SKIP() << "no ../shared/assets";
  std::string camera = R"("camera": {"position": [0.7, 0.8, 2.2], "target": [0, 0, 0], "near": 0.05, "far": 100})";
  FrameOutputs mesh = render(parse("{" + camera + R"(, "meshes": [{"file": ")" + boxFile() + R"("}]})"), 128, 96);
  FrameOutputs sdf = render(parse("{" + camera + R"(, "sdf": [{"shape": "box", "half_size": [0.5, 0.5, 0.5]}]})"), 128, 96);
  int compared = 0;
  double worst = 0;
  for (int j = 1; j < 95; ++j)
    for (int i = 1; i < 127; ++i) {
      bool inside = true;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) inside &= mesh.layer.at(i + di, j + dj) == 1 && sdf.layer.at(i + di, j + dj) == 2;
      if (!inside) continue;
      double a = mesh.depth.at(i, j), b = sdf.depth.at(i, j);
      worst = std::max(worst, std::abs(a - b) / a);
      ++compared;
    }
  EXPECT_GT(compared, 2000);
  // Reversed-Z depth near 0.02 has a float ulp of 8.5e-8 relative; lavapipe's interpolated raster
  // depth over a face spanning the view is off by up to ~15 of them (measured 1.46e-6 against the
  // analytic depth, where the SDF layer is within 6e-8), so the bar is 2e-6.
  EXPECT_LT(worst, 2e-6) << "a few depth ulp";
}

}  // namespace hybrid::test

namespace hybrid::test {

// glTF lines (glTF-Asset-Generator's Mesh_PrimitiveMode_01: a quadrilateral's four edges, no
// normals, the default white material) are drawn by the mesh passes, unlit as glTF asks (their
// base colour exactly, though a sun shines on them), composited by depth like any mesh: in front
// of an SDF plane behind them, hidden by an SDF sphere in front of their lower left corner. The
// same in the interactive configuration once the view has converged.
TEST_F(RenderTest, GltfLinesDrawUnlitAndCompositeByDepth) {
  const std::string lines = std::string(HYBRID_SOURCE_DIR) +
                            "/../shared/assets/gltf/assimp-glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_01.gltf";
  if (!std::filesystem::exists(lines)) GTEST_SKIP() << "no ../shared/assets";
  auto scene = [&](const std::string& quality) {
    return parse(R"({"camera": {"position": [0, 0, 2], "target": [0, 0, 0], "fov_y_deg": 45, "near": 0.05, "far": 100},
        "lights": [{"type": "directional", "direction": [0.2, -0.3, -1], "intensity": 3}],
        "sdf": [{"shape": "plane", "normal": [0, 0, 1], "offset": -0.3, "material": {"color": [0.3, 0.3, 0.3]}},
                {"shape": "sphere", "radius": 0.15, "position": [-0.5, -0.5, 0.3]}],
        "meshes": [{"file": ")" + lines + R"("}], "settings": {"quality": ")" + quality + R"("}})");
  };
  const int W = 192, H = 192;
  FrameOutputs ref = render(scene("reference"), W, H);
  int linePixels = 0;
  double worst = 0;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      if (ref.layer.at(i, j) != 1) continue;
      ++linePixels;
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(double(ref.linear.at(i, j, c)) - 1.0));
    }
  // Four edges about 50 to 60 pixels long each, less the corner the sphere hides.
  EXPECT_GT(linePixels, 150);
  EXPECT_LT(worst, 2e-3) << "unlit: the base colour exactly";
  // The corner (-0.5, -0.5, 0) projects to pixel (38.05, 153.95); the sphere in front covers it.
  const double t = std::tan(glm::radians(22.5));
  double ci = (1 - 0.25 / t) * W / 2, cj = (1 + 0.25 / t) * H / 2;
  EXPECT_NEAR(ci, 38.05, 0.01);
  for (int dj = -3; dj <= 3; ++dj)
    for (int di = -3; di <= 3; ++di)
      EXPECT_EQ(ref.layer.at(int(ci) + di, int(cj) + dj), 2) << "the sphere hides the corner at " << di << ", " << dj;
  // The edges' middles are in front of the plane: mesh pixels there (the left edge at x = -0.5).
  double li = (1 - 0.25 / t) * W / 2;
  bool seen = false;
  for (int di = -1; di <= 1; ++di) seen |= ref.layer.at(int(std::lround(li)) + di, H / 2) == 1;
  EXPECT_TRUE(seen) << "the left edge's middle";

  auto f = frame(W, H);
  ASSERT_FALSE(f->setScene(scene("interactive")));
  for (int k = 0; k < 8; ++k) f->renderOnce();
  FrameOutputs inter = f->readback();
  int differing = 0;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i)
      if (ref.layer.at(i, j) == 1)
        for (int c = 0; c < 3; ++c) {
          size_t k = (size_t(j) * W + i) * 4 + c;
          differing += std::abs(int(inter.color.pixels[k]) - int(ref.color.pixels[k])) > 2;
        }
  EXPECT_EQ(differing, 0) << "the converged interactive view's lines";
}

}  // namespace hybrid::test

namespace hybrid::test {

// glTF POINTS (the Asset Generator's Mesh_PrimitiveMode_00: 1024 points along a square's edges, no
// normals, no material): splatted as discs mesh.point_size pixels across into the mesh G-buffer,
// unlit in glTF's default white; hidden by an SDF sphere in front, in front of an SDF plane behind,
// hidden by a glTF box in front (the raster depth), the same in march and splat mode.
TEST_F(RenderTest, GltfPointsSplatAndCompositeByDepth) {
  const std::string dir = std::string(HYBRID_SOURCE_DIR) + "/../shared/assets/gltf/";
  const std::string points = dir + "assimp-glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_00.gltf";
  const std::string box = dir + "khronos-sample-models/Box/glTF-Embedded/Box.gltf";
  if (!std::filesystem::exists(points) || !std::filesystem::exists(box)) GTEST_SKIP() << "no ../shared/assets";
  Scene scene = parse(R"({"camera": {"position": [0, 0, 2], "target": [0, 0, 0], "fov_y_deg": 45, "near": 0.05, "far": 100},
      "lights": [{"type": "directional", "direction": [0.2, -0.3, -1], "intensity": 3}],
      "sdf": [{"shape": "plane", "normal": [0, 0, 1], "offset": -0.3, "material": {"color": [0.3, 0.3, 0.3]}},
              {"shape": "sphere", "radius": 0.15, "position": [-0.5, -0.5, 0.3]}],
      "meshes": [{"file": ")" + points + R"("}, {"file": ")" + box + R"(", "position": [0.5, 0, 0.5], "scale": 0.3}]})");
  const int W = 192, H = 192;
  const double t = std::tan(glm::radians(22.5));
  auto pixelOf = [&](double x, double y, double z) {  // (the camera looks down -z from z = 2)
    return glm::ivec2(int((1 + x / ((2 - z) * t)) * W / 2), int((1 - y / ((2 - z) * t)) * H / 2));
  };
  auto check = [&](const FrameOutputs& o, const char* mode, float sdfLayer) {
    int pointPixels = 0;
    double worst = 0;
    for (int j = 0; j < H; ++j)
      for (int i = 0; i < W; ++i)
        if (o.layer.at(i, j) == 1 && std::abs(o.depth.at(i, j) - 2.0f) < 0.01f) {  // (the box's depth is nearer)
          ++pointPixels;
          for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(double(o.linear.at(i, j, c)) - 1.0));
        }
    EXPECT_GT(pointPixels, 300) << mode;  // three edges of about 55 pixels and a slanted one, two pixels wide
    EXPECT_LT(worst, 2e-3) << mode << ": unlit, glTF's default white exactly";
    glm::ivec2 corner = pixelOf(-0.5, -0.5, 0);  // behind the sphere
    for (int dj = -3; dj <= 3; ++dj)
      for (int di = -3; di <= 3; ++di) EXPECT_EQ(o.layer.at(corner.x + di, corner.y + dj), sdfLayer) << mode << ": the sphere hides the corner";
    glm::ivec2 left = pixelOf(-0.5, 0, 0);  // in front of the plane
    bool seen = false;
    for (int di = -1; di <= 1; ++di) seen |= o.layer.at(left.x + di, left.y) == 1 && std::abs(o.depth.at(left.x + di, left.y) - 2.0f) < 0.01f;
    EXPECT_TRUE(seen) << mode << ": the left edge's middle";
    glm::ivec2 right = pixelOf(0.5, 0, 0);  // behind the box (0.3 across at z = 0.5)
    for (int di = -1; di <= 1; ++di) {
      EXPECT_EQ(o.layer.at(right.x + di, right.y), 1) << mode;
      EXPECT_LT(o.depth.at(right.x + di, right.y), 1.7) << mode << ": the box hides the right edge";
    }
    return pointPixels;
  };
  FrameOutputs march = render(scene, W, H);
  int small = check(march, "march", 2);
  scene.settings.mode = "splat";
  FrameOutputs splat = render(scene, W, H);
  check(splat, "splat", 3);
  int differ = 0;
  for (size_t i = 0; i < march.layer.pixels.size(); ++i)
    differ += (march.layer.pixels[i] == 1) != (splat.layer.pixels[i] == 1);
  EXPECT_LE(differ, 10) << "the points' and meshes' pixels, march against splat mode";
  scene.settings.mode = "march";
  scene.settings.meshPointSize = 4;
  int large = check(render(scene, W, H), "march, point size 4", 2);
  std::printf("point pixels: %d at size 2, %d at size 4\n", small, large);
  EXPECT_GT(large, small * 3 / 2);
}

}  // namespace hybrid::test
