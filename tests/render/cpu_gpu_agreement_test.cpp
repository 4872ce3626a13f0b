// The GPU march and the CPU evaluator's double-precision march agree on the same rays: hit or miss
// and depth, on sampled pixels away from silhouettes.
#include <cmath>

#include "compile/sdf_eval.h"
#include "render/render_fixture.h"
#include "scene/camera.h"

namespace hybrid::test {

class CpuGpuAgreement : public RenderTest, public ::testing::WithParamInterface<std::tuple<const char*, bool>> {};

TEST_P(CpuGpuAgreement, DepthMatchesCpuSphereTracing) {
  const int W = 160, H = 120;
  auto [path, bake] = GetParam();
  Scene scene = load(path);
  FrameOutputs out = render(scene, W, H, bake);
  ASSERT_EQ(out.depth.width, W);
  auto program = buildSdfProgram(scene);
  ASSERT_TRUE(program);
  SdfEvaluator eval(*program);
  ASSERT_TRUE(eval.supported());
  CameraBasis cam = cameraBasis(scene.camera, W, H);
  double epsPerMetre = scene.settings.sdfEpsilonScale * 2.0 * cam.tanHalfFov / H;

  int compared = 0, mismatched = 0, depthFailures = 0;
  double worstRelative = 0;
  for (int j = 1; j < H - 1; j += 3)
    for (int i = 1; i < W - 1; i += 3) {
      // Skip silhouettes: a one-pixel band where the layer changes.
      float layer = out.layer.at(i, j);
      bool edge = false;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) edge |= out.layer.at(i + di, j + dj) != layer;
      if (edge) continue;
      glm::dvec3 ray = pixelRay(cam, i, j, W, H);
      double len = glm::length(ray);
      TraceParams params;
      params.maxSteps = scene.settings.sdfMaxSteps;
      params.tMin = cam.near * len;
      params.tMax = (scene.settings.sdfFar > 0 ? std::min<double>(scene.settings.sdfFar, cam.far) : cam.far) * len;
      params.epsilonPerMetre = epsPerMetre;
      params.epsilonMin = 1e-6;
      params.relaxation = scene.settings.sdfRelaxation;
      TraceResult cpu = sphereTrace(eval, cam.position, ray / len, params);
      bool gpuHit = layer == 2.0f;
      ++compared;
      if (cpu.hit != gpuHit) {
        ++mismatched;
        continue;
      }
      if (!cpu.hit) {
        EXPECT_TRUE(std::isinf(out.depth.at(i, j)));
        continue;
      }
      double cpuDepth = cpu.t / len;
      double gpuDepth = out.depth.at(i, j);
      // Both stop within the hit epsilon of the surface; allow that, twice, plus float rounding.
      double tolerance = 2.0 * epsPerMetre * cpuDepth * len + 1e-5 * cpuDepth;
      double err = std::abs(gpuDepth - cpuDepth);
      worstRelative = std::max(worstRelative, err / cpuDepth);
      if (err > tolerance) ++depthFailures;
    }
  ASSERT_GT(compared, 500);
  EXPECT_LE(double(mismatched) / compared, 0.005) << mismatched << " of " << compared << " differ in hit/miss";
  EXPECT_LE(double(depthFailures) / compared, 0.005) << depthFailures << " depth failures; worst relative " << worstRelative;
}

// Both variants of the scene shader: values baked in as constants, and live from the uniform buffer.
INSTANTIATE_TEST_SUITE_P(Scenes, CpuGpuAgreement,
                         ::testing::Combine(::testing::Values("content/scenes/default.json", "content/scenes/csg.json",
                                                              "content/scenes/domain.json", "content/scenes/fractals.json",
                                                              "content/scenes/cornell1.json", "content/scenes/cornell2.json"),
                                            ::testing::Bool()),
                         [](const auto& info) {
                           std::string s = std::get<0>(info.param);
                           return s.substr(s.rfind('/') + 1, s.rfind('.') - s.rfind('/') - 1) +
                                  (std::get<1>(info.param) ? "_baked" : "_live");
                         });

// The depth of a plain sphere against the analytic intersection, in double precision.
TEST_F(RenderTest, SphereDepthMatchesAnalyticIntersection) {
  const int W = 128, H = 128;
  Scene scene = parse(R"({"camera": {"position": [0.3, 0.2, 5], "target": [0, 0, 0], "near": 0.1, "far": 100},
                          "sdf": [{"shape": "sphere", "radius": 1.3, "position": [0.1, -0.2, 0.4]}]})");
  FrameOutputs out = render(scene, W, H);
  CameraBasis cam = cameraBasis(scene.camera, W, H);
  glm::dvec3 centre(0.1, -0.2, 0.4);
  double epsPerMetre = scene.settings.sdfEpsilonScale * 2.0 * cam.tanHalfFov / H;
  int hits = 0;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      glm::dvec3 ray = pixelRay(cam, i, j, W, H), dir = glm::normalize(ray);
      glm::dvec3 oc = cam.position - centre;
      double b = glm::dot(oc, dir), c = glm::dot(oc, oc) - 1.3 * 1.3, disc = b * b - c;
      if (disc <= 0) continue;
      double t = -b - std::sqrt(disc);
      double z = t / glm::length(ray);
      double cosine = -glm::dot(glm::normalize(cam.position + dir * t - centre), dir);
      if (cosine < 0.2) continue;  // grazing, at the silhouette
      ASSERT_EQ(out.layer.at(i, j), 2.0f) << i << "," << j;
      // The march stops within the hit epsilon of the surface: along the ray, epsilon / cosine.
      double slack = epsPerMetre * t / cosine;
      EXPECT_LE(out.depth.at(i, j), z + 1e-5 * z) << i << "," << j;
      EXPECT_GE(out.depth.at(i, j), z - slack / glm::length(ray) - 1e-5 * z) << i << "," << j;
      ++hits;
    }
  EXPECT_GT(hits, 3000);
}

}  // namespace hybrid::test
