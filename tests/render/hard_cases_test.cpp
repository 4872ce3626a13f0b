// The hard numerical cases of sphere tracing, each rendered on the GPU and held against a ground
// truth that does not trust the distance bound: a CPU march in double precision with a small
// fixed step h (widened to a quarter of the distance far from any surface, where the bound would
// have to be four times wrong to skip a crossing), then bisection at the sign change.
// Each asserts: no NaN or infinite colour, hit/miss agreeing on all but 0.1 % of the pixels away
// from silhouettes, and depth within the hit epsilon. Fractals (a rough field: a thread thinner
// than a pixel is there at every scale) are held to the pixel's cone rather than its centre ray.
#include <algorithm>
#include <cmath>

#include "compile/sdf_eval.h"
#include "render/render_fixture.h"
#include "scene/camera.h"

namespace hybrid::test {

namespace {

struct Truth {
  bool hit = false;
  double t = 0;
  glm::dvec3 normal{0};
  double tFar = 0;  // cone hits: where the ray then crosses the surface (t when it does not), as the
                    // refinement may take the hit there
};

// `cone` (epsilon per metre, for fractals): the pixel's cone, not its centre ray, is what hits: a
// filament thinner than a pixel that the cone touches is a hit at the first fixed step where the
// distance falls below the footprint, as the engine's hit test has it. The fixed step still never
// trusts the bound to step by.
Truth groundTruth(const SdfEvaluator& eval, glm::dvec3 o, glm::dvec3 dir, double tMin, double tMax, double h,
                  double cone = 0) {
  double t = tMin, d = eval.distance(o + dir * t);
  if (d < 0) return {true, tMin};  // inside a solid: the near plane is its surface
  while (t < tMax) {
    double step = std::max(h, 0.25 * std::abs(d));
    double t1 = std::min(t + step, tMax), d1 = eval.distance(o + dir * t1);
    if (cone > 0 && d1 > 0 && d1 < cone * t1) {
      double lo = t, hi = t1;  // the first point below the footprint
      for (int k = 0; k < 60; ++k) {
        double mid = 0.5 * (lo + hi);
        (eval.distance(o + dir * mid) >= cone * mid ? lo : hi) = mid;
      }
      Truth hit{true, hi, {}, hi};
      // The crossing behind it, within the engine's refinement window (1024 footprints).
      for (double u = hi, end = hi + 1024 * cone * hi; u < end; u += h)
        if (eval.distance(o + dir * u) <= 0) {
          double a = u - h, b = u;
          for (int k = 0; k < 60; ++k) {
            double mid = 0.5 * (a + b);
            (eval.distance(o + dir * mid) > 0 ? a : b) = mid;
          }
          hit.tFar = b;
          break;
        }
      return hit;
    }
    if (d1 <= 0) {
      double lo = t, hi = t1;
      for (int k = 0; k < 60; ++k) {
        double mid = 0.5 * (lo + hi);
        (eval.distance(o + dir * mid) > 0 ? lo : hi) = mid;
      }
      return {true, hi};
    }
    t = t1, d = d1;
  }
  return {};
}

struct HardCase {
  const char* name;
  const char* json;
  double step;  // the ground truth's h (below the thinnest feature)
  bool cone = false;  // the ground truth hits where the distance falls below the pixel footprint
};

const HardCase kCases[] = {
    {"grazing_plane_and_box_face",
     R"({"camera": {"position": [0, 0.04, 4], "target": [0, 0.0, -30], "near": 0.01, "far": 60},
         "sdf": [{"shape": "plane"}, {"shape": "box", "half_size": [1, 0.3, 4], "position": [1.02, 0.3, -6]}]})",
     0.01},
    {"thin_shell_onion_0.001",
     R"({"camera": {"position": [1.2, 0.9, 2.4], "target": [0, 0, 0], "near": 0.05, "far": 20},
         "sdf": [{"op": "subtract", "children": [
           {"op": "onion", "thickness": 0.001, "children": [{"shape": "sphere", "radius": 1}]},
           {"shape": "box", "half_size": [1.2, 1.2, 0.6], "position": [0.4, 0.3, 1.1]}]}]})",
     0.0005},
    {"camera_inside_a_solid",
     R"({"camera": {"position": [0.2, 0.1, 0.3], "target": [0, 0, -1], "near": 0.05, "far": 50},
         "sdf": [{"shape": "sphere", "radius": 2}, {"shape": "box", "half_size": [0.5, 0.5, 0.5], "position": [0, 0, -6]}]})",
     0.01},
    {"stretched_space",
     R"({"camera": {"position": [0, 1.6, 5], "target": [0, 0.5, 0], "near": 0.05, "far": 40},
         "sdf": [{"shape": "plane"},
                 {"op": "twist", "rate": 1.5, "position": [-1.6, 0.8, 0], "children": [{"shape": "box", "half_size": [0.3, 0.8, 0.3]}]},
                 {"op": "bend", "rate": 0.8, "position": [0, 0.5, 0], "children": [{"shape": "box", "half_size": [0.8, 0.15, 0.2]}]},
                 {"op": "repeat", "period": [0.6, 0, 0.6], "count": [5, 0, 3], "position": [0, 0.15, -2.5],
                  "children": [{"shape": "sphere", "radius": 0.15}]},
                 {"op": "smooth_union", "radius": 0.4, "position": [1.6, 0.5, 0], "children": [
                   {"shape": "sphere", "radius": 0.4}, {"shape": "box", "half_size": [0.3, 0.3, 0.3], "position": [0.4, 0.2, 0]}]}]})",
     0.005},
    {"fractals_at_high_iterations",  // mandelbulb 16 iterations, quaternion Julia 24
     R"({"camera": {"position": [0, 0.4, 4.2], "target": [0, 0, 0], "near": 0.05, "far": 40},
         "sdf": [{"shape": "mandelbulb", "power": 8, "iterations": 16, "position": [-1.2, 0, 0]},
                 {"shape": "julia", "c": [-0.2, 0.6, 0.2, 0.2], "iterations": 24, "position": [1.3, 0, 0]}]})",
     0.002, true},
    {"extreme_near_and_far_planes",
     R"({"camera": {"position": [0, 1, 3], "target": [0, 0.5, 0], "near": 0.0001, "far": 1000000},
         "sdf": [{"shape": "plane"}, {"shape": "sphere", "radius": 0.5, "position": [0, 0.5, 0]},
                 {"shape": "sphere", "radius": 2000, "position": [0, 0, -50000]}]})",
     0.01},
};

class HardCases : public RenderTest, public ::testing::WithParamInterface<int> {};

// What the GPU rendered against the ground truth, pixel by pixel.
void expectMatchesGroundTruth(const Scene& scene, const FrameOutputs& out, double step, const std::string& name,
                              bool cone = false) {
  const int W = out.depth.width, H = out.depth.height;
  for (float v : out.linear.pixels) ASSERT_TRUE(std::isfinite(v)) << name << ": a NaN or infinite colour";
  auto program = buildSdfProgram(scene);
  ASSERT_TRUE(program);
  SdfEvaluator eval(*program);
  CameraBasis cam = cameraBasis(scene.camera, W, H);
  double epsPerMetre = scene.settings.sdfEpsilonScale * 2.0 * cam.tanHalfFov / H;
  double marchFar = scene.settings.sdfFar > 0 ? std::min<double>(scene.settings.sdfFar, cam.far) : cam.far;
  std::vector<Truth> truth(size_t(W) * H);
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      glm::dvec3 ray = pixelRay(cam, i, j, W, H);
      double len = glm::length(ray);
      // A hit beyond the march's reach is a miss for the engine too; so is one farther than any
      // hard case needs (the ground truth stops at 200 m: the far plane may be 1000 km away).
      Truth t = groundTruth(eval, cam.position, ray / len, cam.near * len, std::min(marchFar * len, 2e5), step,
                            cone ? epsPerMetre : 0);
      if (t.hit) t.normal = eval.normal(cam.position + ray / len * t.t, 1e-4 * t.t), t.t /= len, t.tFar /= len;
      truth[size_t(j) * W + i] = t;
    }
  int compared = 0, mismatched = 0, badDepth = 0;
  double worst = 0;
  for (int j = 1; j < H - 1; ++j)
    for (int i = 1; i < W - 1; ++i) {
      const Truth& c = truth[size_t(j) * W + i];
      // A silhouette or crease within one pixel: the hit changes, the depth jumps by more than 5 %,
      // or the normal turns by more than 25 degrees (a sphere's outline against the floor behind).
      bool edge = false;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const Truth& n = truth[size_t(j + dj) * W + i + di];
          edge |= n.hit != c.hit || (c.hit && (std::abs(n.t - c.t) > 0.05 * c.t || glm::dot(n.normal, c.normal) < 0.9));
        }
      if (edge) continue;
      ++compared;
      bool gpuHit = out.layer.at(i, j) == 2.0f;
      if (gpuHit != c.hit) {
        ++mismatched;
        continue;
      }
      if (!c.hit) continue;
      double z = out.depth.at(i, j);
      double far = std::max(c.t, c.tFar);
      double err = z < c.t ? c.t - z : z > far ? z - far : 0.0;  // a cone hit: anywhere up to the crossing
      if (cone && z > far) {
        // Past it, the refinement kept the iterate nearest the surface within its window (a rough
        // field need not cross there): right if that point is on the surface at the pixel's scale.
        glm::dvec3 ray = pixelRay(cam, i, j, W, H);
        double along = z * glm::length(ray);
        bool inWindow = z - c.t <= 1024 * epsPerMetre * c.t;
        if (inWindow && std::abs(eval.distance(cam.position + ray / glm::length(ray) * along)) <= 2 * epsPerMetre * along)
          err = 0;
      }
      double eps = std::max(epsPerMetre * c.t, 1e-6) + 2e-6 * c.t;  // the hit epsilon, plus float rounding
      worst = std::max(worst, err / eps);
      if (err > eps) ++badDepth;
    }
  ASSERT_GT(compared, W * H / 3) << name;
  EXPECT_LE(mismatched, 0.001 * compared) << name << ": " << mismatched << " of " << compared << " pixels differ in hit/miss";
  EXPECT_EQ(badDepth, 0) << name << ": worst depth error " << worst << " hit epsilons";
}

}  // namespace

TEST_P(HardCases, MatchGroundTruth) {
  const HardCase& c = kCases[GetParam()];
  Scene scene = parse(c.json);
  FrameOutputs out = render(scene, 96, 72);
  ASSERT_EQ(out.depth.width, 96);
  expectMatchesGroundTruth(scene, out, c.step, c.name, c.cone);
}

INSTANTIATE_TEST_SUITE_P(Cases, HardCases, ::testing::Range(0, int(std::size(kCases))),
                         [](const auto& info) {
                           std::string s = kCases[info.param].name;
                           for (char& ch : s)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return s;
                         });

// The same scene placed 10 km and 100 km from the origin renders as it does at the origin: the
// GPU works relative to the camera (render origin), so float precision is the camera's, not the
// world's. Depths within the hit epsilon of the scene at the origin, colours alike.
TEST_F(RenderTest, FarFromTheOriginRendersAsAtTheOrigin) {
  auto at = [&](double x, double z) {
    char buf[1400];
    std::snprintf(buf, sizeof buf, R"({"camera": {"position": [%.3f, 1.5, %.3f], "target": [%.3f, 0.5, %.3f], "near": 0.05, "far": 100},
      "lights": [{"type": "point", "position": [%.3f, 3, %.3f], "intensity": 20, "radius": 0.1}],
      "sdf": [{"shape": "plane"},
              {"shape": "sphere", "radius": 0.5, "position": [%.3f, 0.5, %.3f]},
              {"shape": "box", "half_size": [0.3, 0.3, 0.3], "position": [%.3f, 0.3, %.3f], "rotation_deg": [0, 30, 0]},
              {"op": "repeat", "period": [0.5, 0, 0], "count": [5, 0, 0], "position": [%.3f, 0.1, %.3f],
               "children": [{"shape": "sphere", "radius": 0.1}]}]})",
                  x + 0.3, z + 4.0, x, z, x + 1, z + 1, x, z, x + 1.2, z - 0.4, x - 0.2, z + 1.3);
    return parse(buf);
  };
  const int W = 128, H = 96;
  Scene origin = at(0, 0);
  FrameOutputs ref = render(origin, W, H);
  expectMatchesGroundTruth(origin, ref, 0.005, "at the origin");
  for (double offset : {1e4, 1e5}) {
    FrameOutputs far = render(at(offset, -offset), W, H);
    int layerDiffers = 0, depthDiffers = 0, colourDiffers = 0;
    for (int j = 0; j < H; ++j)
      for (int i = 0; i < W; ++i) {
        if (far.layer.at(i, j) != ref.layer.at(i, j)) ++layerDiffers;
        double z = ref.depth.at(i, j);
        // Far tighter than the hit epsilon: float rounding of origin-relative coordinates (a float
        // scene 100 km out would be off by its 8 mm spacing).
        bool edge = i == 0 || j == 0 || i == W - 1 || j == H - 1;
        for (int dj = -1; dj <= 1 && !edge; ++dj)
          for (int di = -1; di <= 1; ++di) {
            float n = ref.depth.at(i + di, j + dj);
            edge |= ref.layer.at(i + di, j + dj) != ref.layer.at(i, j) || (std::isfinite(z) && std::abs(n - z) > 0.05 * z);
          }
        if (!edge && std::isfinite(z) && std::abs(far.depth.at(i, j) - z) > 1e-4 + 1e-5 * z) ++depthDiffers;
        for (int c = 0; c < 3; ++c)
          if (std::abs(far.linear.at(i, j, c) - ref.linear.at(i, j, c)) > 0.02f * (1.0f + ref.linear.at(i, j, c))) {
            ++colourDiffers;
            break;
          }
      }
    EXPECT_LE(layerDiffers, W * H / 1000) << offset << " m away";
    EXPECT_LE(depthDiffers, W * H / 1000) << offset << " m away";
    EXPECT_LE(colourDiffers, W * H / 200) << offset << " m away";
  }
}

namespace {

// The nearest entry and exit of a ray with a sphere and an axis-aligned box (unit direction).
bool sphereSpan(glm::dvec3 o, glm::dvec3 d, glm::dvec3 c, double r, double& t0, double& t1) {
  glm::dvec3 oc = o - c;
  double b = glm::dot(oc, d), q = glm::dot(oc, oc) - r * r, disc = b * b - q;
  if (disc < 0) return false;
  t0 = -b - std::sqrt(disc), t1 = -b + std::sqrt(disc);
  return true;
}
bool boxSpan(glm::dvec3 o, glm::dvec3 d, glm::dvec3 c, glm::dvec3 h, double& t0, double& t1) {
  t0 = -1e300, t1 = 1e300;
  for (int k = 0; k < 3; ++k) {
    double a = (c[k] - h[k] - o[k]) / d[k], b = (c[k] + h[k] - o[k]) / d[k];
    t0 = std::max(t0, std::min(a, b)), t1 = std::min(t1, std::max(a, b));
  }
  return t0 <= t1 && t1 > 0;
}

}  // namespace

// Groups written the natural way — operators without a position, their shapes in world
// coordinates — 10, 100 and 1,000 km from the origin, against an analytic reference in double
// precision: every float the GPU sees is relative to the render origin or to its group's centre.
// With the camera at its render origin (offsets of whole 1,024 m cells) exactly as precise as at
// the world origin; elsewhere in the cell the camera's own float position (up to 512 m from it)
// sets a floor, the same at every distance. (Before, a child's position went to float in its
// parent's space: p95 1.2e-4 at 10 km, 1.3e-3 at 100 km, 7e-3 at 1,000 km.)
TEST_F(RenderTest, NestedGroupsFarFromTheOriginKeepTheirPrecision) {
  const int W = 160, H = 96;
  for (double offset : {0.0, 10240.0, 102400.0, 1024000.0, 1e4, 1e5, 1e6}) {
    bool aligned = std::fmod(offset, 1024.0) == 0.0;
    double x = offset, z = -offset;
    char buf[1400];
    std::snprintf(buf, sizeof buf, R"({"camera": {"position": [%.3f, 1.2, %.3f], "target": [%.3f, 0.4, %.3f], "near": 0.05, "far": 100},
      "sdf": [{"op": "subtract", "children": [
                {"shape": "box", "half_size": [0.5, 0.5, 0.5], "position": [%.3f, 0.5, %.3f]},
                {"shape": "sphere", "radius": 0.62, "position": [%.3f, 0.8, %.3f]}]},
              {"op": "union", "children": [{"op": "union", "children": [
                {"shape": "sphere", "radius": 0.3, "position": [%.3f, 0.3, %.3f]},
                {"shape": "box", "half_size": [0.2, 0.3, 0.2], "position": [%.3f, 0.3, %.3f]}]}]}],
      "settings": {"shadow.enabled": false, "ao.mode": "off", "reflection.enabled": false}})",
                  x + 0.2, z + 3.5, x, z, x, z, x, z, x + 1.1, z + 0.3, x + 1.1, z - 0.5);
    Scene scene = parse(buf);
    FrameOutputs out = render(scene, W, H);
    CameraBasis cam = cameraBasis(scene.camera, W, H);
    std::vector<double> depth(W * H, INFINITY);
    for (int j = 0; j < H; ++j)
      for (int i = 0; i < W; ++i) {
        glm::dvec3 ray = pixelRay(cam, i, j, W, H), d = glm::normalize(ray), o = cam.position;
        double best = INFINITY, b0, b1, s0, s1;
        if (boxSpan(o, d, {x, 0.5, z}, glm::dvec3(0.5), b0, b1)) {  // the box less the sphere
          bool carved = sphereSpan(o, d, {x, 0.8, z}, 0.62, s0, s1);
          if (!carved || b0 < s0 || b0 > s1) best = b0;
          else if (s1 < b1) best = s1;
        }
        if (sphereSpan(o, d, {x + 1.1, 0.3, z + 0.3}, 0.3, s0, s1) && s0 > 0) best = std::min(best, s0);
        if (boxSpan(o, d, {x + 1.1, 0.3, z - 0.5}, {0.2, 0.3, 0.2}, b0, b1) && b0 > 0) best = std::min(best, b0);
        depth[j * W + i] = best / glm::length(ray);
      }
    std::vector<double> rel;
    int layerWrong = 0;
    for (int j = 1; j < H - 1; ++j)
      for (int i = 1; i < W - 1; ++i) {
        double zr = depth[j * W + i];
        bool edge = false;
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            double n = depth[(j + dj) * W + i + di];
            edge |= std::isfinite(n) != std::isfinite(zr) || (std::isfinite(zr) && std::abs(n - zr) > 0.05 * zr);
          }
        if (edge) continue;
        layerWrong += std::isfinite(zr) != std::isfinite(out.depth.at(i, j));
        if (std::isfinite(zr) && std::isfinite(out.depth.at(i, j))) rel.push_back(std::abs(out.depth.at(i, j) - zr) / zr);
      }
    ASSERT_GT(rel.size(), size_t(500));
    std::sort(rel.begin(), rel.end());
    double median = rel[rel.size() / 2], p95 = rel[rel.size() * 95 / 100];
    std::printf("nested groups %g m away: median relative depth error %.2g, p95 %.2g\n", offset, median, p95);
    EXPECT_LE(layerWrong, 4) << offset << " m away";  // (2 at the world origin: grazing rims)
    EXPECT_LT(median, aligned ? 1e-7 : 5e-6) << offset << " m away";
    EXPECT_LT(p95, aligned ? 3e-7 : 2e-5) << offset << " m away";
  }
}

// Everything else placed in the world, written the natural way, 10, 100 and 1,000 km out against
// the same scene at the origin (no analytic reference): an unbounded repeat with no position in a
// group (its cells are the world's, so a whole number of periods away the picture is the same;
// before, it picked its cell in float: up to 14 % depth error at 1,000 km), a counted
// repeat, a twist and a mirror placed far away inside groups with no position, a glTF mesh
// instance and a mesh shape. Depth off silhouettes within 2e-6 relative (float rounding of
// camera-relative values: a float of 1,000 km has a 6 cm spacing), layers and colours alike.
TEST_F(RenderTest, DomainOperatorsAndMeshesFarFromTheOriginRenderAsAtTheOrigin) {
  const std::string box = sourcePath("../shared/assets/gltf/khronos-sample-models/Box/glTF-Embedded/Box.gltf");
  auto at = [&](double x, double z) {
    char buf[4000];
    std::snprintf(buf, sizeof buf, R"({"camera": {"position": [%.3f, 1.6, %.3f], "target": [%.3f, 0.3, %.3f], "near": 0.05, "far": 100},
      "lights": [{"type": "directional", "direction": [0.3, -1, -0.4], "intensity": 3, "radius": 0.02}],
      "sdf": [{"shape": "plane"},
              {"op": "union", "children": [
                {"op": "repeat", "period": [2, 0, 2], "children": [{"shape": "sphere", "radius": 0.15, "position": [0, 0.15, 0]}]}]},
              {"op": "union", "children": [
                {"op": "repeat", "period": [0.5, 0, 0], "count": [4, 0, 0], "position": [%.3f, 0.1, %.3f],
                 "children": [{"shape": "box", "half_size": [0.1, 0.1, 0.1]}]},
                {"op": "twist", "rate": 2, "position": [%.3f, 0.4, %.3f],
                 "children": [{"shape": "box", "half_size": [0.15, 0.4, 0.15]}]},
                {"op": "union", "children": [
                  {"op": "mirror", "axes": "x", "position": [%.3f, 0.2, %.3f],
                   "children": [{"shape": "sphere", "radius": 0.12, "position": [0.25, 0, 0]}]},
                  {"shape": "mesh", "file": "%s", "scale": 0.4, "position": [%.3f, 0.2, %.3f]}]}]}],
      "meshes": [{"file": "%s", "scale": 0.4, "position": [%.3f, 0.2, %.3f], "rotation_deg": [0, 25, 0]}],
      "settings": {"reflection.enabled": false}})",
                  x + 0.4, z + 3.2, x, z, x - 1.2, z + 0.6, x + 0.9, z - 0.3, x - 0.3, z - 0.6, box.c_str(), x + 0.3,
                  z + 0.5, box.c_str(), x - 0.4, z + 1.1);
    return parse(buf);
  };
  const int W = 128, H = 96;
  FrameOutputs ref = render(at(0, 0), W, H);
  for (double offset : {10240.0, 102400.0, 1024000.0}) {
    FrameOutputs far = render(at(offset, -offset), W, H);
    int layerDiffers = 0, colourDiffers = 0;
    std::vector<double> rel;
    for (int j = 1; j < H - 1; ++j)
      for (int i = 1; i < W - 1; ++i) {
        double z = ref.depth.at(i, j);
        bool edge = false;
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            float n = ref.depth.at(i + di, j + dj);
            edge |= ref.layer.at(i + di, j + dj) != ref.layer.at(i, j) || (std::isfinite(z) && std::abs(n - z) > 0.05 * z);
          }
        if (edge) continue;
        layerDiffers += far.layer.at(i, j) != ref.layer.at(i, j);
        if (std::isfinite(z)) rel.push_back(std::abs(far.depth.at(i, j) - z) / z);
        for (int c = 0; c < 3; ++c)
          if (std::abs(far.linear.at(i, j, c) - ref.linear.at(i, j, c)) > 0.02f * (1.0f + ref.linear.at(i, j, c))) {
            ++colourDiffers;
            break;
          }
      }
    ASSERT_GT(rel.size(), size_t(W * H / 2));
    std::sort(rel.begin(), rel.end());
    double median = rel[rel.size() / 2], p95 = rel[rel.size() * 95 / 100], worst = rel.back();
    std::printf("operators and meshes %g m away: relative depth error median %.2g, p95 %.2g, max %.2g; %d layers, %d colours differ\n",
                offset, median, p95, worst, layerDiffers, colourDiffers);
    EXPECT_LE(layerDiffers, 2) << offset << " m away";
    EXPECT_LT(p95, 2e-6) << offset << " m away";
    EXPECT_LT(worst, 1e-4) << offset << " m away";
    EXPECT_LE(colourDiffers, W * H / 500) << offset << " m away";
  }
}

// A wall 0.2 m thick, tiles on its face: no pixel takes the wall's far side for its surface. (A
// secant step of the hit refinement could jump across the wall, whose back face is as near a
// surface: depth 5.2 at a pixel of this picture before the check midway.) GPU and CPU alike.
TEST_F(RenderTest, HitRefinementNeverCrossesAThinSolid) {
  Scene scene = parse(R"({
    "camera": {"position": [0, 0, 5], "target": [0, 0, 0], "fov_y_deg": 40},
    "sdf": [
      {"shape": "box", "half_size": [6, 4, 0.1], "position": [0, 0, -0.1]},
      {"op": "repeat", "period": [0.5, 0.5, 0], "children": [{"shape": "box", "half_size": [0.12, 0.12, 0.02]}]}],
    "settings": {"shadow.enabled": false, "ao.mode": "off", "reflection.enabled": false}})");
  const int W = 160, H = 96;
  FrameOutputs out = render(scene, W, H);
  int behind = 0;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) behind += out.depth.at(i, j) > 5.03f;
  EXPECT_EQ(behind, 0) << "pixels on the wall's far side";
  auto program = buildSdfProgram(scene);
  ASSERT_TRUE(program);
  CameraBasis cam = cameraBasis(scene.camera, W, H);
  SdfEvaluator eval(*program);
  int cpuBehind = 0;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      glm::dvec3 ray = pixelRay(cam, i, j, W, H);
      double len = glm::length(ray);
      TraceParams params;  // the GPU's, as the agreement tests set them
      params.maxSteps = scene.settings.sdfMaxSteps;
      params.tMin = cam.near * len;
      params.tMax = cam.far * len;
      params.epsilonPerMetre = scene.settings.sdfEpsilonScale * 2.0 * cam.tanHalfFov / H;
      params.epsilonMin = 1e-6;
      params.relaxation = scene.settings.sdfRelaxation;
      TraceResult r = sphereTrace(eval, cam.position, ray / len, params);
      cpuBehind += r.hit && r.t / len > 5.03;
    }
  EXPECT_EQ(cpuBehind, 0) << "pixels the CPU march puts on the wall's far side";
}

}  // namespace hybrid::test
