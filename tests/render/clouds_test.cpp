// The clouds pass against analytic answers: a uniform density of 1 in a sphere or a box
// (tools/make_cloud.cpp writes them, boundary voxels holding the fraction inside) seen through
// transmittance exp(-sigma L), L the chord from a double-precision ray/shape intersection; hidden
// behind surfaces; fogging a surface inside it by the part in front only. Every .vdb of the shared
// assets renders or is refused with one line.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "assets/vdb_import.h"
#include "render/render_fixture.h"
#include "scene/camera.h"
#include "scene/sdf_node.h"

namespace hybrid::test {

namespace {

constexpr double kVoxel = 0.02;  // the tool's default for the analytic shapes

// A .vdb written by the tool once per build folder.
std::string cloudFile(const std::string& name, const std::string& kind, const std::string& options) {
  std::string dir = std::string(HYBRID_BINARY_DIR) + "/test-cache/clouds";
  std::filesystem::create_directories(dir);
  std::string path = dir + "/" + name + ".vdb";
  if (!std::filesystem::exists(path)) {
    std::string cmd = std::string(HYBRID_MAKE_CLOUD) + " " + kind + " " + path + " " + options + " > /dev/null";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  return path;
}

// The chord of a unit-direction ray (local space) through a sphere (radius r at the origin) or a
// box (half sizes h at the origin); false when it misses. [t0, t1] along the ray.
bool sphereChord(glm::dvec3 o, glm::dvec3 d, double r, double& t0, double& t1) {
  double b = glm::dot(o, d), q = glm::dot(o, o) - r * r, disc = b * b - q;
  if (disc < 0) return false;
  t0 = -b - std::sqrt(disc), t1 = -b + std::sqrt(disc);
  return t1 > 0;
}
// (faces: which axes' slabs the ray enters and leaves by, as entry * 3 + exit.)
bool boxChord(glm::dvec3 o, glm::dvec3 d, glm::dvec3 h, double& t0, double& t1, int* faces = nullptr) {
  t0 = -1e300, t1 = 1e300;
  int in = -1, out = -1;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-300) {
      if (std::abs(o[k]) > h[k]) return false;
      continue;
    }
    double a = (-h[k] - o[k]) / d[k], b = (h[k] - o[k]) / d[k];
    if (std::min(a, b) > t0) t0 = std::min(a, b), in = k;
    if (std::max(a, b) < t1) t1 = std::max(a, b), out = k;
  }
  if (faces) *faces = in * 3 + out;
  return t0 <= t1 && t1 > 0;
}

struct Placement {
  glm::dvec3 position;
  glm::vec3 rotationDeg;
  double scale;
};

// A ray in the world to the shape's local space: (origin, unit direction, metres per local unit).
void toLocal(const Placement& p, glm::dvec3 o, glm::dvec3 d, glm::dvec3& lo, glm::dvec3& ld) {
  glm::dmat3 rt = glm::transpose(glm::dmat3(rotationFromDegrees(p.rotationDeg)));
  lo = rt * (o - p.position) / p.scale;
  ld = rt * d;  // unit: t in local units is t_world / scale
}

std::string volumeScene(const std::string& file, const Placement& p, double density, const std::string& extra = "") {
  char buf[2048];
  std::snprintf(buf, sizeof buf, R"({"camera": {"position": [0.3, 2.4, 4.5], "target": [0, 2, 0], "fov_y_deg": 40, "near": 0.05, "far": 100},
    "lights": [], %s
    "volumes": [{"file": "%s", "position": [%.6f, %.6f, %.6f], "rotation_deg": [%g, %g, %g], "scale": %g, "density": %g}],
    "settings": {"clouds.steps": 1024, "clouds.light_steps": 1, "shadow.enabled": false, "ao.mode": "off", "reflection.enabled": false}})",
                extra.c_str(), file.c_str(), p.position.x, p.position.y, p.position.z, p.rotationDeg.x, p.rotationDeg.y,
                p.rotationDeg.z, p.scale, density);
  return buf;
}

// The shipped cumulus (or another file) seen from 16 m in the sun, with `settings` (JSON members).
Scene cumulusScene(const std::string& settings, const std::string& file = "") {
  const std::string cumulus = file.empty() ? sourcePath("content/clouds/cumulus.vdb") : file;
  auto s = parseScene(R"({"camera": {"position": [0, 3, 16], "target": [0, 3.5, 0], "fov_y_deg": 50, "near": 0.05, "far": 200},
      "lights": [{"type": "directional", "direction": [0.5, -0.6, -0.4], "intensity": 3}],
      "volumes": [{"file": ")" + cumulus + R"(", "position": [0, 3, 0], "density": 3}],
      "settings": {)" + settings + "}}",
                      "inline.json");
  EXPECT_TRUE(s) << s.error().message();
  return s ? *s : Scene{};
}

}  // namespace

// Transmittance through a uniform sphere and box, placed at scale 1, scaled, and rotated and
// scaled: within 1e-3 of exp(-sigma L) on every pixel whose ray crosses the boundary voxels
// steeply (the chords of the shape grown and shrunk by three voxels differ by under 16 voxels),
// and exactly 1 where the ray misses the shape grown by three voxels (the trilinear field reaches
// 2.6 voxels out).
TEST_F(RenderTest, CloudTransmittanceMatchesTheAnalyticChord) {
  const std::string sphere = cloudFile("uniform_sphere_r1", "sphere", "--radius 1 --voxel 0.02");
  const std::string box = cloudFile("uniform_box", "box", "--half 1,0.5,0.75 --voxel 0.02");
  const Placement placements[] = {{{0, 2, 0}, {0, 0, 0}, 1.0}, {{0.2, 2, -1}, {0, 0, 0}, 1.6}, {{0, 2.1, 0}, {20, 35, 10}, 0.7}};
  const double sigma = 0.8;
  const int W = 128, H = 96;
  for (bool isBox : {false, true})
    for (const Placement& p : placements) {
      Scene scene = parse(volumeScene(isBox ? box : sphere, p, sigma));
      FrameOutputs out = render(scene, W, H);
      ASSERT_EQ(out.transmittance.width, W);
      CameraBasis cam = cameraBasis(scene.camera, W, H);
      int checked = 0, missed = 0, wrong = 0;
      double worst = 0;
      for (int j = 0; j < H; ++j)
        for (int i = 0; i < W; ++i) {
          glm::dvec3 d = glm::normalize(pixelRay(cam, i, j, W, H)), lo, ld;
          toLocal(p, cam.position, d, lo, ld);
          auto chord = [&](double grow, double& len, int& faces) {
            double t0, t1;
            faces = 0;
            bool hit = isBox ? boxChord(lo, ld, glm::dvec3(1, 0.5, 0.75) + grow, t0, t1, &faces)
                             : sphereChord(lo, ld, 1 + grow, t0, t1);
            len = hit ? (t1 - std::max(t0, 0.0)) * p.scale : 0;
            return hit;
          };
          double exact, grown, shrunk;
          int faces, grownFaces, shrunkFaces;
          chord(0, exact, faces);
          bool outer = chord(3 * kVoxel, grown, grownFaces), inner = chord(-3 * kVoxel, shrunk, shrunkFaces);
          float t = out.transmittance.at(i, j);
          if (!outer) {
            ++missed;
            EXPECT_EQ(t, 1.0f) << "pixel (" << i << ", " << j << ") misses the shape";
            continue;
          }
          // Off the boundary voxels: through the same faces of the grown and shrunk box (not near an
          // edge, where a ray leaving by one face runs inside the next face's boundary voxels), within
          // about 40 degrees of their normals.
          if (!inner || grownFaces != shrunkFaces || grown - shrunk > 16 * kVoxel * p.scale) continue;
          double e = std::abs(t - std::exp(-sigma * exact));
          if (e > worst && getenv("CLOUD_DEBUG")) std::printf("  (%d, %d): T %.5f, exp %.5f, L %.4f, grown %.4f, shrunk %.4f\n", i, j, t, std::exp(-sigma * exact), exact, grown, shrunk);
          worst = std::max(worst, e);
          ++checked;
          wrong += e > 1e-3;
        }
      std::printf("%s at scale %g, rotation (%g, %g, %g): %d pixels checked, worst |T - exp(-sigma L)| %.2g\n",
                  isBox ? "box" : "sphere", p.scale, p.rotationDeg.x, p.rotationDeg.y, p.rotationDeg.z, checked, worst);
      EXPECT_GT(checked, 80);
      EXPECT_GT(missed, 400);
      EXPECT_EQ(wrong, 0) << (isBox ? "box" : "sphere") << " at scale " << p.scale;
    }
}

// A cloud beside the camera, reaching behind it: the pass covers the part in front of the near
// plane (the box cut by it, not the whole screen), and every pixel whose ray crosses the box is
// fogged, every one that misses it left clear.
TEST_F(RenderTest, ACloudReachingBehindTheCameraIsDrawnWhereItIsSeen) {
  const std::string box = cloudFile("uniform_box", "box", "--half 1,0.5,0.75 --voxel 0.02");
  const Placement p{{1.4, 2.4, 4.0}, {0, 0, 0}, 1.0};  // (x 0.4 to 2.4, z 3.25 to 4.75: the camera at x 0.3, z 4.5)
  Scene scene = parse(volumeScene(box, p, 0.8));
  const int W = 128, H = 96;
  FrameOutputs out = render(scene, W, H);
  CameraBasis cam = cameraBasis(scene.camera, W, H);
  int fogged = 0, clear = 0;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      glm::dvec3 d = glm::normalize(pixelRay(cam, i, j, W, H)), lo, ld;
      toLocal(p, cam.position, d, lo, ld);
      double t0, t1;
      float t = out.transmittance.at(i, j);
      if (!boxChord(lo, ld, glm::dvec3(1, 0.5, 0.75) + 3 * kVoxel, t0, t1)) {
        EXPECT_EQ(t, 1.0f) << "pixel (" << i << ", " << j << ") misses the box";
        ++clear;
      } else if (boxChord(lo, ld, glm::dvec3(1, 0.5, 0.75) - 3 * kVoxel, t0, t1) && t1 - std::max(t0, 0.0) > 0.1) {
        EXPECT_LT(t, 0.97f) << "pixel (" << i << ", " << j << ") crosses 10 cm of the box or more";
        ++fogged;
      }
    }
  EXPECT_GT(fogged, 200);
  EXPECT_GT(clear, 2000);
}

// A grid saved as half floats (OpenVDB's setSaveFloatAsHalf, as many production files are) loads
// as the float grid it was written from, within half's precision: the uniform box (its values, 1
// and multiples of 1/512, are exact in half) draws the float file's transmittance exactly; the
// cumulus (the shipped one's generator and seed) loads rounded values, and since the GPU's bricks
// hold half floats anyway (render/brick_texels.h), draws exactly the float file's image.
TEST_F(RenderTest, AGridSavedAsHalfFloatsDrawsAsItsFloatGrid) {
  const std::string full = cloudFile("uniform_box", "box", "--half 1,0.5,0.75 --voxel 0.02");
  const std::string half = cloudFile("uniform_box_half", "box", "--half 1,0.5,0.75 --voxel 0.02 --store half");
  auto halfInfo = readVdb(half, std::nullopt, true), fullInfo = readVdb(full, std::nullopt, true);
  ASSERT_TRUE(halfInfo && fullInfo);
  EXPECT_TRUE(halfInfo->grids.at(0).savedAsHalf);
  EXPECT_FALSE(fullInfo->grids.at(0).savedAsHalf);
  const Placement p{{0, 2, 0}, {0, 0, 0}, 1.0};
  FrameOutputs a = render(parse(volumeScene(full, p, 0.8)), 128, 96), b = render(parse(volumeScene(half, p, 0.8)), 128, 96);
  double worst = 0;
  int cloud = 0;
  for (size_t k = 0; k < a.transmittance.pixels.size(); ++k) {
    worst = std::max(worst, double(std::abs(a.transmittance.pixels[k] - b.transmittance.pixels[k])));
    cloud += a.transmittance.pixels[k] < 0.9f;
  }
  std::printf("half against float: largest transmittance difference %.6f over %d cloud pixels\n", worst, cloud);
  EXPECT_GT(cloud, 1000);
  EXPECT_EQ(worst, 0.0);

  const std::string cumulusHalf = cloudFile("cumulus_half", "cumulus", "--seed 1 --voxel 0.15 --store half");
  auto rounded = readVdb(cumulusHalf, std::string(), true), exact = readVdb(sourcePath("content/clouds/cumulus.vdb"), std::string(), true);
  ASSERT_TRUE(rounded && rounded->loaded && exact && exact->loaded);
  EXPECT_NE(rounded->loaded->minValue, exact->loaded->minValue) << "the half file should round some values";
  EXPECT_NEAR(rounded->loaded->minValue, exact->loaded->minValue, 1e-3 * exact->loaded->minValue);
  FrameOutputs f = render(cumulusScene(R"("quality": "reference")"), 128, 72);
  FrameOutputs h = render(cumulusScene(R"("quality": "reference")", cumulusHalf), 128, 72);
  double sum = 0, largest = 0;
  for (size_t k = 0; k < f.linear.pixels.size(); ++k) {
    double d = std::abs(double(f.linear.pixels[k] - h.linear.pixels[k]));
    sum += d * d, largest = std::max(largest, d);
  }
  double rmse = std::sqrt(sum / double(f.linear.pixels.size()));
  std::printf("the cumulus saved as half against as float: linear RMSE %.6f, largest difference %.6f\n", rmse, largest);
  EXPECT_EQ(largest, 0.0);
}

// A cloud behind an SDF wall and behind a mesh: transmittance exactly 1 on their pixels; and the
// cloud seen beside them.
TEST_F(RenderTest, CloudsBehindSurfacesAreHidden) {
  const std::string box = cloudFile("uniform_box", "box", "--half 1,0.5,0.75 --voxel 0.02");
  const std::string mesh = sourcePath("../shared/assets/gltf/khronos-sample-models/Box/glTF-Embedded/Box.gltf");
  std::string surfaces = R"("sdf": [{"shape": "box", "half_size": [0.3, 0.6, 0.05], "position": [-0.45, 2, 1.5]}],
    "meshes": [{"file": ")" + mesh + R"(", "position": [0.45, 2, 1.5], "scale": 0.5}],)";
  for (std::string quality : {"reference", "interactive"}) {
    Scene scene = parse(volumeScene(box, {{0, 2, 0}, {0, 0, 0}, 1.0}, 3.0, surfaces));
    scene.settings.quality = quality;
    auto f = frame(128, 96);
    ASSERT_FALSE(f->setScene(scene));
    for (int k = 0; k < 4; ++k) f->renderOnce();  // (interactive: a converged still view)
    FrameOutputs out = f->readback();
    int covered[3] = {0, 0, 0}, seen = 0, leaks = 0;
    for (int j = 0; j < 96; ++j)
      for (int i = 0; i < 128; ++i) {
        int layer = int(out.layer.at(i, j));
        covered[layer]++;
        if (layer != 0) leaks += out.transmittance.at(i, j) != 1.0f;
        else seen += out.transmittance.at(i, j) < 0.5f;
      }
    EXPECT_GT(covered[1], 300) << quality;  // mesh pixels
    EXPECT_GT(covered[2], 300) << quality;  // SDF pixels
    EXPECT_GT(seen, 500) << quality;
    EXPECT_EQ(leaks, 0) << quality << ": surface pixels fogged by a cloud behind them";
  }
}

// An SDF sphere inside a uniform cloud: its pixels fogged by the part of the cloud in front of it
// only, exp(-sigma (t_hit - t_entry)).
TEST_F(RenderTest, ASurfaceInsideACloudIsFoggedByTheFrontPartOnly) {
  const std::string box = cloudFile("uniform_box", "box", "--half 1,0.5,0.75 --voxel 0.02");
  const double sigma = 1.5;
  Scene scene = parse(volumeScene(box, {{0, 2, 0}, {0, 0, 0}, 1.0}, sigma,
                                  R"("sdf": [{"shape": "sphere", "radius": 0.3, "position": [0, 2, 0]}],)"));
  const int W = 128, H = 96;
  FrameOutputs out = render(scene, W, H);
  CameraBasis cam = cameraBasis(scene.camera, W, H);
  int checked = 0, wrong = 0;
  double worst = 0;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      if (out.layer.at(i, j) != 2) continue;
      glm::dvec3 d = glm::normalize(pixelRay(cam, i, j, W, H)), o = cam.position - glm::dvec3(0, 2, 0);
      double s0, s1, b0, b1, s0in, s1in;
      // Off the sphere's silhouette (its hit well defined) and off the box's boundary voxels.
      if (!sphereChord(o, d, 0.3, s0, s1) || !sphereChord(o, d, 0.27, s0in, s1in)) continue;
      if (!boxChord(o, d, glm::dvec3(1, 0.5, 0.75), b0, b1)) continue;
      double e = std::abs(out.transmittance.at(i, j) - std::exp(-sigma * (s0 - b0)));
      worst = std::max(worst, e);
      ++checked;
      wrong += e > 2e-3;
    }
  std::printf("sphere inside a cloud: %d pixels checked, worst |T - exp(-sigma (t_hit - t_entry))| %.2g\n", checked, worst);
  EXPECT_GT(checked, 150);
  EXPECT_EQ(wrong, 0);
}

// The same below clouds.scale 1 (the interactive configuration): the grid's blocks take the depth
// of their farthest pixel, and a pixel whose depth no grid sample around it shares (the sphere's
// rim against the cloud behind it) marches its own ray, so every sphere pixel, rim included, is
// fogged by about the part in front of it: a grid sample matches a pixel within 2 % of its depth,
// which here is up to about 0.1 of sigma's optical depth (measured worst 0.062, mean 0.02; a rim
// left without its own ray would be off by about 0.6).
TEST_F(RenderTest, ASurfaceInsideACloudIsFoggedByTheFrontPartOnlyBelowCloudScaleOne) {
  const std::string box = cloudFile("uniform_box", "box", "--half 1,0.5,0.75 --voxel 0.02");
  const double sigma = 1.5;
  Scene scene = parse(volumeScene(box, {{0, 2, 0}, {0, 0, 0}, 1.0}, sigma,
                                  R"("sdf": [{"shape": "sphere", "radius": 0.3, "position": [0, 2, 0]}],)"));
  scene.settings.quality = "interactive";
  const int W = 128, H = 96;
  auto f = frame(W, H);
  ASSERT_FALSE(f->setScene(scene));
  ASSERT_EQ(f->sampling().cloudStride, 4);
  f->renderOnce();
  FrameOutputs out = f->readback();
  CameraBasis cam = cameraBasis(scene.camera, W, H);
  int checked = 0;
  double worst = 0, sum = 0;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      glm::dvec3 d = glm::normalize(pixelRay(cam, i, j, W, H)), o = cam.position - glm::dvec3(0, 2, 0);
      double s0, s1, b0, b1;
      if (!sphereChord(o, d, 0.3, s0, s1) || !boxChord(o, d, glm::dvec3(1, 0.5, 0.75), b0, b1)) continue;
      if (out.layer.at(i, j) != 2) continue;  // (a rim pixel that the sampled march missed)
      double e = std::abs(out.transmittance.at(i, j) - std::exp(-sigma * (s0 - b0)));
      worst = std::max(worst, e), sum += e, ++checked;
    }
  std::printf("clouds.scale 0.25: sphere inside a cloud, %d pixels, worst |T - exp(-sigma (t_hit - t_entry))| %.3g, mean %.2g\n",
              checked, worst, sum / checked);
  EXPECT_GT(checked, 200);
  EXPECT_LT(worst, 0.1);
  EXPECT_LT(sum / checked, 0.04);
}

// A uniform cloud 1 m thick between the sun (straight down) and the floor: the floor under it
// receives exp(-sigma) of the direct light that the floor beside it receives (no sky light; the
// camera below the cloud, so that no pixel's ray crosses it).
TEST_F(RenderTest, CloudsShadowTheSurfacesUnderThem) {
  const std::string box = cloudFile("uniform_box", "box", "--half 1,0.5,0.75 --voxel 0.02");
  const double sigma = 0.9;
  // Marched toward the light from every floor pixel, and looked up in the cloud's light map.
  for (const char* lightMap : {"off", "on"}) {
    char json[1400];
    std::snprintf(json, sizeof json, R"({"camera": {"position": [0, 0.6, 3.5], "target": [0, 0, 0], "fov_y_deg": 50, "near": 0.05, "far": 100},
      "lights": [{"type": "directional", "direction": [0, -1, 0], "intensity": 3, "radius": 0.01}],
      "sky": {"type": "gradient", "zenith": [0, 0, 0], "horizon": [0, 0, 0], "ground": [0, 0, 0]},
      "sdf": [{"shape": "plane"}],
      "volumes": [{"file": "%s", "position": [0, 3, 0], "density": %g}],
      "settings": {"clouds.light_steps": 64, "clouds.light_map": "%s", "ao.mode": "off", "reflection.enabled": false,
                   "lighting.ambient": 0}})",
                  box.c_str(), sigma, lightMap);
    Scene scene = parse(json);
    const int W = 128, H = 96;
    FrameOutputs out = render(scene, W, H);
    CameraBasis cam = cameraBasis(scene.camera, W, H);
    double under = 0, beside = 0;
    int nUnder = 0, nBeside = 0;
    for (int j = 0; j < H; ++j)
      for (int i = 0; i < W; ++i) {
        if (out.layer.at(i, j) != 2) continue;
        glm::dvec3 ray = pixelRay(cam, i, j, W, H);
        glm::dvec3 p = cam.position + ray * double(out.depth.at(i, j));  // on the floor
        double g = out.linear.at(i, j, 1);
        // Under the footprint, clear of its boundary voxels by 0.1 m; beside it by 0.3 m.
        if (std::abs(p.x) < 0.9 && std::abs(p.z) < 0.65) under += g, ++nUnder;
        else if (std::abs(p.x) > 1.3 || std::abs(p.z) > 1.05) beside += g, ++nBeside;
      }
    ASSERT_GT(nUnder, 200);
    ASSERT_GT(nBeside, 200);
    double ratio = (under / nUnder) / (beside / nBeside);
    std::printf("light map %s: floor under a cloud 1 m thick (sigma %g): %.4f of the light beside it (exp(-sigma) = %.4f)\n",
                lightMap, sigma, ratio, std::exp(-sigma));
    EXPECT_NEAR(ratio, std::exp(-sigma), 0.01 * std::exp(-sigma)) << "light map " << lightMap;
  }
}

// The light maps follow the sun: a frame whose sun turned after its first image draws what a new
// frame draws for the new sun (its maps rebuilt, not the old sun's reused), and no map is rebuilt
// when only the camera moves.
TEST_F(RenderTest, CloudLightMapsAreRebuiltWhenTheSunTurns) {
  const std::string cumulus = sourcePath("content/clouds/cumulus.vdb");
  auto scene = [&](double sunX, double cameraX) {
    char json[1400];
    std::snprintf(json, sizeof json, R"({"camera": {"position": [%g, 2, 16], "target": [0, 2, 0], "fov_y_deg": 60, "near": 0.05, "far": 200},
      "lights": [{"type": "directional", "direction": [%g, -1, -0.3], "intensity": 3}],
      "sdf": [{"shape": "plane"}],
      "volumes": [{"file": "%s", "position": [0, 4, 0], "density": 3}],
      "settings": {"quality": "reference", "clouds.light_map": "on", "ao.mode": "off", "reflection.enabled": false}})",
                  cameraX, sunX, cumulus.c_str());
    return parse(json);
  };
  const int W = 128, H = 96;
  auto f = frame(W, H);
  ASSERT_FALSE(f->setScene(scene(0.8, 0)));
  f->renderOnce();
  FrameOutputs before = f->readback();
  ASSERT_FALSE(f->setScene(scene(-0.8, 0)));
  f->renderOnce();
  FrameOutputs turned = f->readback();
  FrameOutputs fresh = render(scene(-0.8, 0), W, H);
  double changed = 0, differs = 0;
  for (size_t k = 0; k < fresh.linear.pixels.size(); ++k) {
    changed = std::max(changed, double(std::abs(before.linear.pixels[k] - fresh.linear.pixels[k])));
    differs = std::max(differs, double(std::abs(turned.linear.pixels[k] - fresh.linear.pixels[k])));
  }
  EXPECT_GT(changed, 0.05) << "the sun's turn should change the image";
  EXPECT_EQ(differs, 0.0) << "the turned frame should draw what a new frame draws";
  EXPECT_EQ(f->cloudLightMapsBuilt(), 2) << "one map per sun direction";
  ASSERT_FALSE(f->setScene(scene(-0.8, 3)));
  f->renderOnce();
  EXPECT_EQ(f->cloudLightMapsBuilt(), 2) << "a camera move rebuilds no map";
}

// Speed against error, the reason for the light maps: the cumulus lit from its light maps is
// nearer a fine march toward the sun (128 steps a sample) than the 6-step march it replaces is,
// for fewer density lookups.
TEST_F(RenderTest, CloudLightMapsAreNearerAFineLightMarchThanTheCoarseOne) {
  auto scene = [&](const std::string& settings) { return cumulusScene(R"("quality": "reference", "clouds.steps": 256, )" + settings); };
  const int W = 128, H = 72;
  FrameOutputs fine = render(scene(R"("clouds.light_map": "off", "clouds.light_steps": 128)"), W, H);
  FrameOutputs coarse = render(scene(R"("clouds.light_map": "off", "clouds.light_steps": 6)"), W, H);
  FrameOutputs mapped = render(scene(R"("clouds.light_map": "on")"), W, H);
  auto rmse = [&](const FrameOutputs& a) {
    double sum = 0;
    for (size_t k = 0; k < a.linear.pixels.size(); ++k) sum += std::pow(double(a.linear.pixels[k] - fine.linear.pixels[k]), 2);
    return std::sqrt(sum / double(a.linear.pixels.size()));
  };
  auto reads = [](const FrameOutputs& a) {
    double sum = 0;
    for (float r : a.cloudReads.pixels) sum += r;
    return sum / double(a.cloudReads.pixels.size());
  };
  double eMap = rmse(mapped), eCoarse = rmse(coarse);
  std::printf("against a 128-step light march: light map RMSE %.5f (%.1f lookups/px), 6-step march %.5f (%.1f lookups/px)\n",
              eMap, reads(mapped), eCoarse, reads(coarse));
  EXPECT_LT(eMap, 0.5 * eCoarse);
  EXPECT_LT(reads(mapped), 0.5 * reads(coarse));
}

// NanoVDB's tree (clouds.layout nanovdb, read through PNanoVDB) draws the cumulus the bricks draw:
// the same values, looked up another way (measured 57 dB between the two at 640x360; its empty
// nodes are crossed at once but keep no gap to the nearest voxel, and its lookups cost more, which
// docs/clouds.md measures).
TEST_F(RenderTest, NanoVdbGridsDrawWhatTheBricksDraw) {
  const int W = 128, H = 72;
  FrameOutputs bricks = render(cumulusScene(R"("quality": "reference")"), W, H);
  FrameOutputs nano = render(cumulusScene(R"("quality": "reference", "clouds.layout": "nanovdb")"), W, H);
  double sum = 0, cloud = 0;
  for (size_t k = 0; k < bricks.linear.pixels.size(); ++k) sum += std::pow(double(nano.linear.pixels[k] - bricks.linear.pixels[k]), 2);
  for (float t : bricks.transmittance.pixels) cloud += t < 0.5;
  double rmse = std::sqrt(sum / double(bricks.linear.pixels.size()));
  std::printf("NanoVDB against the bricks: linear RMSE %.5f over %g cloud pixels\n", rmse, cloud);
  EXPECT_GT(cloud, 500);
  EXPECT_LT(rmse, 0.01);
}

// Empty space skipped (clouds.skip_empty, on: the cells without a brick and the bricks' empty
// octants crossed at once) draws the cumulus the dense march of its box draws, with fewer density
// lookups, and far fewer of them read voxels (the dense march reads the grid at every step, the
// sparse one only where a value can be other than 0): only the samples' places change (a skip
// restarts the steps where it lands).
TEST_F(RenderTest, SkippingEmptySpaceDrawsWhatTheDenseMarchDrawsWithFewerLookups) {
  const int W = 128, H = 72;
  FrameOutputs sparse = render(cumulusScene(R"("quality": "reference", "clouds.light_map": "on")"), W, H);
  FrameOutputs dense = render(cumulusScene(R"("quality": "reference", "clouds.light_map": "on", "clouds.skip_empty": false)"), W, H);
  double sum = 0, readsSparse = 0, readsDense = 0, voxelsSparse = 0, voxelsDense = 0, cloud = 0;
  for (size_t k = 0; k < sparse.linear.pixels.size(); ++k) sum += std::pow(double(dense.linear.pixels[k] - sparse.linear.pixels[k]), 2);
  for (size_t k = 0; k < sparse.cloudReads.pixels.size(); ++k) {
    readsSparse += sparse.cloudReads.pixels[k], readsDense += dense.cloudReads.pixels[k];
    voxelsSparse += sparse.cloudVoxelReads.pixels[k], voxelsDense += dense.cloudVoxelReads.pixels[k];
    EXPECT_LE(sparse.cloudVoxelReads.pixels[k], sparse.cloudReads.pixels[k]);
    EXPECT_EQ(dense.cloudVoxelReads.pixels[k], dense.cloudReads.pixels[k]) << "the dense march reads voxels at every lookup";
  }
  for (float t : sparse.transmittance.pixels) cloud += t < 0.5;
  double rmse = std::sqrt(sum / double(sparse.linear.pixels.size()));
  std::printf("sparse against dense: linear RMSE %.5f over %g cloud pixels; lookups %.0f against %.0f (%.2fx), voxel reads %.0f "
              "against %.0f (%.2fx)\n",
              rmse, cloud, readsSparse, readsDense, readsDense / readsSparse, voxelsSparse, voxelsDense, voxelsDense / voxelsSparse);
  EXPECT_GT(cloud, 500);
  EXPECT_LT(rmse, 0.002);
  EXPECT_LT(readsSparse, 0.65 * readsDense);
  EXPECT_LT(voxelsSparse, 0.45 * voxelsDense);
}

// clouds.steps counts a ray's steps across its own chord of the box, not the box diagonal's: a
// ray that crosses a corner of a uniform box is sampled as often as one through its middle. With
// no sun and no ray stopped early, each crossing ray reads the density once a step, give or take
// the lookups that cross the empty cells around the shape (a skip may land past a step's end).
TEST_F(RenderTest, ACloudRayTakesItsStepsAcrossItsOwnChord) {
  const std::string box = cloudFile("uniform_box", "box", "--half 1,0.5,0.75 --voxel 0.02");
  const Placement p{{0, 2, 0}, {0, 0, 0}, 1.0};
  const int W = 128, H = 96, steps = 12;
  std::string json = volumeScene(box, p, 0.8);
  json.replace(json.find(R"("clouds.steps": 1024)"), 20, R"("clouds.steps": 12, "clouds.min_transmittance": 0)");
  Scene scene = parse(json);
  FrameOutputs out = render(scene, W, H);
  CameraBasis cam = cameraBasis(scene.camera, W, H);
  int crossing = 0, shortChords = 0, wrong = 0;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      glm::dvec3 d = glm::normalize(pixelRay(cam, i, j, W, H)), lo, ld;
      toLocal(p, cam.position, d, lo, ld);
      double t0, t1;
      // (Rays well inside the shape: every step of theirs in its bricks.)
      if (!boxChord(lo, ld, glm::dvec3(1, 0.5, 0.75) - 4 * kVoxel, t0, t1)) continue;
      ++crossing;
      shortChords += t1 - t0 < 0.5;  // (the longest chords here are about 2.4)
      float reads = out.cloudReads.at(i, j);
      if (reads < steps - 2 || reads > steps + 6) {
        if (++wrong <= 5) ADD_FAILURE() << "pixel (" << i << ", " << j << "), chord " << t1 - t0 << ": " << reads << " lookups";
      }
    }
  std::printf("%d pixels crossing the box, %d of them by a chord under 0.5 m\n", crossing, shortChords);
  EXPECT_GT(crossing, 1500);
  EXPECT_GT(shortChords, 50);
  EXPECT_EQ(wrong, 0);
}

// A cloud ray stops where the transmittance in front of it falls below clouds.min_transmittance:
// what it leaves behind could change the pixel by at most that fraction of the light there, and
// it saves the lookups of the cloud's far side. The cumulus seen in the sun, stopped at 1e-3
// against marched to its end.
TEST_F(RenderTest, ACloudRayStopsWhereItSeesThroughTooLittle) {
  const int W = 128, H = 72;
  FrameOutputs full = render(cumulusScene(R"("quality": "reference", "clouds.light_map": "on", "clouds.min_transmittance": 0)"), W, H);
  FrameOutputs stopped = render(cumulusScene(R"("quality": "reference", "clouds.light_map": "on", "clouds.min_transmittance": 0.001)"), W, H);
  double brightest = 0, worst = 0, readsFull = 0, readsStopped = 0;
  int opaque = 0;
  for (size_t k = 0; k < full.linear.pixels.size(); ++k) {
    brightest = std::max(brightest, double(full.linear.pixels[k]));
    worst = std::max(worst, double(std::abs(full.linear.pixels[k] - stopped.linear.pixels[k])));
  }
  for (size_t k = 0; k < full.cloudReads.pixels.size(); ++k) {
    readsFull += full.cloudReads.pixels[k], readsStopped += stopped.cloudReads.pixels[k];
    if (full.transmittance.pixels[k] < 1e-3f) {
      ++opaque;
      EXPECT_LT(stopped.transmittance.pixels[k], 1e-3f) << "pixel " << k;
    }
  }
  std::printf("stopped at 1e-3: largest change %.5f (brightest %.3f); lookups %.0f against %.0f (%.2fx), %d opaque pixels\n",
              worst, brightest, readsStopped, readsFull, readsFull / readsStopped, opaque);
  EXPECT_GT(opaque, 300);
  EXPECT_LE(worst, 1e-3 * brightest);
  EXPECT_LT(readsStopped, 0.8 * readsFull);
}

// Temporal reuse of the clouds' grid: each frame's steps start at a new offset and the grid is
// blended with the last frame's, so a still view of a cumulus marched in 16 steps comes nearer a
// march of 512 steps frame by frame than its first frame is.
TEST_F(RenderTest, CloudStepsJitteredOverFramesAccumulate) {
  auto scene = [&](const std::string& settings) { return cumulusScene(R"("clouds.light_map": "on", )" + settings); };
  const int W = 128, H = 72;
  // (The same grid, one frame of 512 steps: the error is the steps', not the upsampling's.)
  FrameOutputs fine = render(scene(R"("quality": "interactive", "clouds.steps": 512)"), W, H);
  auto f = frame(W, H);
  ASSERT_FALSE(f->setScene(scene(R"("quality": "interactive", "clouds.steps": 16)")));
  auto rmse = [&](const FrameOutputs& a) {
    double sum = 0;
    for (size_t k = 0; k < a.linear.pixels.size(); ++k) sum += std::pow(double(a.linear.pixels[k] - fine.linear.pixels[k]), 2);
    return std::sqrt(sum / double(a.linear.pixels.size()));
  };
  f->renderOnce();
  double first = rmse(f->readback());
  for (int i = 0; i < 15; ++i) f->renderOnce();
  double later = rmse(f->readback());
  std::printf("16 steps against 512: RMSE %.5f in the first frame, %.5f after 16\n", first, later);
  EXPECT_LT(later, 0.8 * first);
}

// A mirror floor under a cloud that scatters nothing (albedo 0): where the reflected ray crosses
// the cloud, the mirror shows the sky times the cloud's transmittance along that ray (its coarse
// steps: within 0.1 of exp(-sigma L)); where it misses the cloud, exactly the sky.
TEST_F(RenderTest, ReflectionsThatLeaveTheSceneSeeTheClouds) {
  const std::string box = cloudFile("uniform_box", "box", "--half 1,0.5,0.75 --voxel 0.02");
  const double sigma = 0.7;
  auto sceneWith = [&](bool cloud) {
    char json[1600];
    std::snprintf(json, sizeof json, R"({"camera": {"position": [0, 1.2, 4.5], "target": [0, 0, 0], "fov_y_deg": 50, "near": 0.05, "far": 100},
      "lights": [], "materials": {"mirror": {"color": [1, 1, 1], "metallic": 1, "roughness": 0}},
      "sdf": [{"shape": "plane", "material": "mirror"}],
      %s "settings": {"ao.mode": "off", "lighting.ambient": 0}})",
                  cloud ? (R"("volumes": [{"file": ")" + box + R"(", "position": [0, 2.5, -1], "density": 0.7, "albedo": 0}],)").c_str() : "");
    return parse(json);
  };
  const int W = 128, H = 96;
  FrameOutputs with = render(sceneWith(true), W, H), without = render(sceneWith(false), W, H);
  CameraBasis cam = cameraBasis(sceneWith(false).camera, W, H);
  int crossing = 0, clear = 0, wrong = 0;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      if (without.layer.at(i, j) != 2 || without.linear.at(i, j, 2) < 1e-3) continue;
      glm::dvec3 ray = pixelRay(cam, i, j, W, H), d = glm::normalize(ray);
      glm::dvec3 p = cam.position + ray * double(without.depth.at(i, j));  // on the mirror
      glm::dvec3 r(d.x, -d.y, d.z), o = p - glm::dvec3(0, 2.5, -1);
      double t0, t1, g0, g1, s0, s1;
      bool hit = boxChord(o, r, glm::dvec3(1, 0.5, 0.75), t0, t1);
      bool grown = boxChord(o, r, glm::dvec3(1, 0.5, 0.75) + 3 * kVoxel, g0, g1);
      bool shrunk = boxChord(o, r, glm::dvec3(1, 0.5, 0.75) - 0.1, s0, s1);
      double ratio = with.linear.at(i, j, 2) / without.linear.at(i, j, 2);
      if (!grown) {
        ++clear;
        wrong += std::abs(ratio - 1) > 1e-3;  // (half-float images)
      } else if (hit && shrunk) {
        ++crossing;
        wrong += std::abs(ratio - std::exp(-sigma * (t1 - t0))) > 0.1;
      }
    }
  std::printf("mirror under a cloud: %d reflections cross it, %d miss it\n", crossing, clear);
  EXPECT_GT(crossing, 200);
  EXPECT_GT(clear, 200);
  EXPECT_EQ(wrong, 0);
}

// The interactive configuration's reflections of clouds come from the clouds' sky map (one lookup,
// drawn from the camera) instead of a march per reflected ray. On a mirror floor that reflects a
// cumulus 50 m away, the map's image of the cloud is where the march's is: the difference between
// the two is a small part of what the cloud adds to the reflection (0.167 measured: mostly the view,
// the cloud seen from the camera and not from the mirror image of it 3 m lower, since a map of
// 128 x 64 gives 0.146; without the parallax correction, 0.675).
TEST_F(RenderTest, TheCloudsSkyMapReflectsCloudsWhereTheMarchDoes) {
  const std::string cumulus = sourcePath("content/clouds/cumulus.vdb");
  auto scene = [&](bool cloud, const char* skyMap) {
    char json[1600];
    std::snprintf(json, sizeof json, R"({"camera": {"position": [0, 1.5, 0], "target": [0, 0, -20], "fov_y_deg": 50, "near": 0.05, "far": 300},
      "lights": [{"type": "directional", "direction": [0.3, -0.8, -0.5], "intensity": 3}],
      "materials": {"mirror": {"color": [1, 1, 1], "metallic": 1, "roughness": 0}},
      "sdf": [{"shape": "plane", "material": "mirror"}],
      %s%s%s "settings": {"quality": "reference", "clouds.sky_map": "%s", "ao.mode": "off", "lighting.ambient": 0}})",
                  cloud ? R"("volumes": [{"file": ")" : "", cloud ? cumulus.c_str() : "",
                  cloud ? R"(", "position": [0, 9, -50], "scale": 2, "density": 4, "albedo": 0.95}],)" : "", skyMap);
    return parse(json);
  };
  const int W = 160, H = 96;
  FrameOutputs marched = render(scene(true, "off"), W, H), mapped = render(scene(true, "on"), W, H),
               clear = render(scene(false, "off"), W, H);
  double added = 0, differs = 0;
  int reflecting = 0;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      if (marched.layer.at(i, j) != 2) continue;  // the mirror
      double a = 0, d = 0;
      for (int c = 0; c < 3; ++c) {
        a += std::abs(double(marched.linear.at(i, j, c)) - clear.linear.at(i, j, c));
        d += std::abs(double(mapped.linear.at(i, j, c)) - marched.linear.at(i, j, c));
      }
      if (a < 0.03) continue;  // (a reflection that the cloud does not change)
      added += a, differs += d, ++reflecting;
    }
  std::printf("%d mirror pixels reflect the cloud; the sky map differs from the march by %.3f of what the cloud adds\n",
              reflecting, differs / added);
  ASSERT_GT(reflecting, 150);
  EXPECT_LT(differs / added, 0.2);
}

// The sky map is drawn again only when the camera moves by more than 3 % of the clouds' distance
// or what it shows changes: a turn sees the same clouds from the same point, and a step of 1 %
// sees them as the map, read with its own eye's parallax, has them. After a move, the mirror shows
// what a new frame at the new camera shows (the cloud stands outside the view: only its
// reflection, through the map, is drawn); a turned sun draws the map again.
TEST_F(RenderTest, TheCloudsSkyMapIsDrawnAgainWhenTheCameraMovesNotWhenItTurns) {
  const std::string cumulus = sourcePath("content/clouds/cumulus.vdb");
  auto scene = [&](double x, double targetX) {
    char json[1600];
    std::snprintf(json, sizeof json, R"({"camera": {"position": [%g, 1.5, 0], "target": [%g, 0, -3], "fov_y_deg": 50, "near": 0.05, "far": 300},
      "lights": [{"type": "directional", "direction": [0.3, -0.8, -0.5], "intensity": 3}],
      "materials": {"mirror": {"color": [1, 1, 1], "metallic": 1, "roughness": 0}},
      "sdf": [{"shape": "plane", "material": "mirror"}],
      "volumes": [{"file": "%s", "position": [0, 9, -50], "scale": 2, "density": 4, "albedo": 0.95}],
      "settings": {"quality": "interactive", "clouds.sky_map": "on", "ao.mode": "off", "lighting.ambient": 0}})",
                  x, targetX, cumulus.c_str());
    return parse(json);
  };
  const int W = 128, H = 80, converged = 4;  // (render scale 0.5: every pixel shaded in 4 frames)
  auto f = frame(W, H);
  ASSERT_FALSE(f->setScene(scene(0, 0)));
  for (int i = 0; i < 3; ++i) f->renderOnce();
  EXPECT_EQ(f->cloudSkyMapsDrawn(), 1) << "a still camera draws the map once";
  f->setCamera(scene(0, 2).camera);
  f->renderOnce();
  EXPECT_EQ(f->cloudSkyMapsDrawn(), 1) << "a turn draws no map";
  f->setCamera(scene(0.5, 2).camera);  // (the cloud is 50 m away)
  f->renderOnce();
  EXPECT_EQ(f->cloudSkyMapsDrawn(), 1) << "a step of 1 % of the clouds' distance draws no map";
  f->setCamera(scene(6, 6).camera);
  for (int i = 0; i < converged; ++i) f->renderOnce();
  EXPECT_EQ(f->cloudSkyMapsDrawn(), 2) << "a move draws it again";
  FrameOutputs moved = f->readback();
  auto g = frame(W, H);
  ASSERT_FALSE(g->setScene(scene(6, 6)));
  for (int i = 0; i < converged; ++i) g->renderOnce();
  FrameOutputs fresh = g->readback();
  double differs = 0, reflected = 0;
  for (size_t k = 0; k < fresh.linear.pixels.size(); ++k)
    differs = std::max(differs, double(std::abs(moved.linear.pixels[k] - fresh.linear.pixels[k])));
  for (float t : fresh.transmittance.pixels) EXPECT_EQ(t, 1.0f) << "the cloud should be outside the view";
  Scene noCloud = scene(6, 6);
  noCloud.volumes.clear();
  auto h = frame(W, H);
  ASSERT_FALSE(h->setScene(noCloud));
  for (int i = 0; i < converged; ++i) h->renderOnce();
  FrameOutputs clear = h->readback();
  for (size_t k = 0; k < fresh.linear.pixels.size(); ++k)
    reflected = std::max(reflected, double(std::abs(fresh.linear.pixels[k] - clear.linear.pixels[k])));
  EXPECT_GT(reflected, 0.05) << "the mirror should reflect the cloud";
  EXPECT_EQ(differs, 0.0) << "the moved frame should draw what a new frame draws";
  Scene turnedSun = scene(6, 6);
  turnedSun.lights[0].direction = {-0.3f, -0.8f, -0.5f};
  ASSERT_FALSE(f->requestScene(turnedSun));
  f->renderOnce();
  EXPECT_EQ(f->cloudSkyMapsDrawn(), 3) << "a turned sun draws it again";
}

// Clouds far from the origin (issue 16's rule: every value the GPU sees is relative to the render
// origin, composed in double): 10 and 1,000 km out, whole render-origin cells away, the cloud's
// transmittance is the origin's to float rounding.
TEST_F(RenderTest, CloudsFarFromTheOriginRenderAsAtTheOrigin) {
  const std::string box = cloudFile("uniform_box", "box", "--half 1,0.5,0.75 --voxel 0.02");
  auto at = [&](double x) {
    char json[1200];
    std::snprintf(json, sizeof json, R"({"camera": {"position": [%.3f, 2.4, 4.5], "target": [%.3f, 2, 0], "fov_y_deg": 40, "near": 0.05, "far": 100},
      "lights": [], "volumes": [{"file": "%s", "position": [%.3f, 2, 0], "rotation_deg": [0, 30, 0], "density": 0.8}],
      "settings": {"clouds.steps": 256, "shadow.enabled": false, "ao.mode": "off", "reflection.enabled": false}})",
                  x + 0.3, x, box.c_str(), x);
    return parse(json);
  };
  FrameOutputs origin = render(at(0), 96, 72);
  for (double x : {10240.0, 1024000.0}) {
    FrameOutputs far = render(at(x), 96, 72);
    float worst = 0, least = 1;
    for (size_t i = 0; i < origin.transmittance.pixels.size(); ++i) {
      worst = std::max(worst, std::abs(far.transmittance.pixels[i] - origin.transmittance.pixels[i]));
      least = std::min(least, origin.transmittance.pixels[i]);
    }
    EXPECT_LT(least, 0.5f);
    EXPECT_LT(worst, 1e-5f) << x << " m away";
  }
}

// A file with two float grids and no `grid` named: refused, the error listing both.
TEST_F(RenderTest, AnUnnamedGridMustBeTheFilesOnlyFloatGrid) {
  const std::string two = cloudFile("two_grids", "sphere", "--radius 0.5 --voxel 0.05 --also smoke");
  auto f = frame(32, 24);
  Status e = f->setScene(parse(R"({"volumes": [{"file": ")" + two + R"("}]})"));
  ASSERT_TRUE(e);
  std::string m = e->message();
  EXPECT_NE(m.find("/volumes/0/grid"), std::string::npos) << m;
  EXPECT_NE(m.find("'density'"), std::string::npos) << m;
  EXPECT_NE(m.find("'smoke'"), std::string::npos) << m;
  EXPECT_FALSE(f->setScene(parse(R"({"volumes": [{"file": ")" + two + R"(", "grid": "smoke"}]})")));
}

// Every .vdb of the shared assets: drawn (finite colours, transmittance in [0, 1], less than 1
// somewhere), or refused with one line that names the file.
TEST_F(RenderTest, EverySharedVdbRendersOrIsRefusedInOneLine) {
  std::string dir = sourcePath("../shared/assets/vdb");
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "no assets";
  int drawn = 0, refused = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    if (entry.path().extension() != ".vdb") continue;
    std::string file = entry.path().string();
    // Framed by its first float grid's bounds (when it has one): seen from 2.5 extents along +z.
    glm::dvec3 centre(0), extent(1);
    if (auto info = readVdb(file))
      for (const VdbGridInfo& g : info->grids)
        if (g.valueType == "float" && g.indexMax.x >= g.indexMin.x) {
          glm::dvec3 a(g.indexToWorld * glm::dvec4(glm::dvec3(g.indexMin), 1)), b(g.indexToWorld * glm::dvec4(glm::dvec3(g.indexMax), 1));
          centre = 0.5 * (a + b), extent = glm::abs(b - a);
          break;
        }
    double back = 2.5 * std::max({extent.x, extent.y, extent.z});
    char camera[400];
    std::snprintf(camera, sizeof camera, R"({"position": [%g, %g, %g], "target": [%g, %g, %g], "fov_y_deg": 50, "near": %g, "far": %g})",
                  centre.x, centre.y, centre.z + back, centre.x, centre.y, centre.z, back * 1e-3, back * 10);
    Scene scene = parse(std::string(R"({"camera": )") + camera + R"(, "volumes": [{"file": ")" + file +
                        R"("}], "settings": {"clouds.steps": 64}})");
    auto f = frame(64, 48);
    Status e = f->setScene(scene);
    if (e) {
      std::string m = e->message();
      EXPECT_EQ(m.find('\n'), std::string::npos) << m;
      EXPECT_NE(m.find(entry.path().filename().string()), std::string::npos) << m;
      std::printf("%s: refused: %s\n", file.c_str(), m.c_str());
      ++refused;
      continue;
    }
    f->renderOnce();
    FrameOutputs out = f->readback();
    float least = 1;
    for (float t : out.transmittance.pixels) {
      EXPECT_TRUE(t >= 0 && t <= 1) << file;
      least = std::min(least, t);
    }
    for (float c : out.linear.pixels) ASSERT_TRUE(std::isfinite(c)) << file;
    std::printf("%s: drawn, least transmittance %.3f\n", file.c_str(), least);
    EXPECT_LT(least, 0.999f) << file << ": nothing of it was seen";
    ++drawn;
  }
  EXPECT_GE(drawn, 3);
  EXPECT_GE(refused, 1);  // pointgrid.vdb: no float grid
}

}  // namespace hybrid::test
