#include <gtest/gtest.h>

#include <random>
#include <set>

#include "compile/sdf_codegen.h"
#include "compile/sdf_eval.h"
#include "scene/camera.h"
#include "scene/scene_json.h"

using namespace hybrid;

static Scene sceneOf(const std::string& sdf) {
  auto s = parseScene(R"({"sdf": )" + sdf + "}", "test.json");
  EXPECT_TRUE(s) << s.error().message();
  return s ? *s : Scene{};
}

TEST(SdfEval, TransformedSphereIsExact) {
  Scene s = sceneOf(R"([{"shape": "sphere", "radius": 0.5, "position": [1, 2, 3], "scale": 2}])");
  auto prog = buildSdfProgram(s);
  ASSERT_TRUE(prog);
  SdfEvaluator eval(*prog);
  EXPECT_NEAR(eval.distance({1, 2, 3}), -1.0, 1e-6);
  EXPECT_NEAR(eval.distance({1, 2, 7}), 3.0, 1e-6);
}

TEST(SdfEval, RotationFollowsRzRyRx) {
  // A thin box along X, rotated 90 degrees about Z, lies along Y.
  Scene s = sceneOf(R"([{"shape": "box", "half_size": [2, 0.1, 0.1], "rotation_deg": [0, 0, 90]}])");
  auto prog = buildSdfProgram(s);
  SdfEvaluator eval(*prog);
  EXPECT_NEAR(eval.distance({0, 1.9, 0}), -0.1, 1e-6);
  EXPECT_NEAR(eval.distance({1.9, 0, 0}), 1.8, 1e-6);
}

TEST(SdfEval, SubtractAndMaterials) {
  Scene s = sceneOf(R"([{"op": "subtract", "material": {"color": [1, 0, 0]}, "children": [
      {"shape": "box", "half_size": [1, 1, 1]},
      {"shape": "sphere", "radius": 1.2, "material": {"color": [0, 1, 0]}}]}])");
  auto prog = buildSdfProgram(s);
  SdfEvaluator eval(*prog);
  EXPECT_GT(eval.distance({0, 0, 0}), 0.0);        // carved out
  EXPECT_LT(eval.distance({0.95, 0.95, 0.95}), 0.0);  // corner kept
  EXPECT_EQ(eval.material({0.95, 0.95, 0.95}), 1);  // the box's inherited material
  EXPECT_EQ(eval.material({0.5, 0.5, 0.9705}), 2);  // the carved face takes the cutter's material
}

// The march never oversteps: the ball of radius f(p) around any outside point p holds no point of
// the solid. (The field may jump where an operator switches to a bound; it must stay a lower bound.)
class StretchedSpace : public ::testing::TestWithParam<const char*> {};

TEST_P(StretchedSpace, StepsNeverEnterTheSolid) {
  Scene s = sceneOf(GetParam());
  auto prog = buildSdfProgram(s);
  ASSERT_TRUE(prog) << prog.error().message();
  SdfEvaluator eval(*prog);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-4, 4), unit(-1, 1);
  int violations = 0, checked = 0;
  for (int i = 0; i < 4000; ++i) {
    glm::dvec3 p(u(rng), u(rng), u(rng));
    double d = eval.distance(p);
    if (d <= 0) continue;
    for (int k = 0; k < 32; ++k) {
      glm::dvec3 offset(unit(rng), unit(rng), unit(rng));
      if (glm::length(offset) > 1 || glm::length(offset) < 1e-9) continue;
      // Half the samples on the sphere's surface, where a too-long step lands.
      if (k % 2) offset = glm::normalize(offset);
      ++checked;
      if (eval.distance(p + offset * d * 0.999) < -1e-9) ++violations;
    }
  }
  EXPECT_GT(checked, 10000);
  EXPECT_EQ(violations, 0) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(
    Operators, StretchedSpace,
    ::testing::Values(
        R"([{"op": "twist", "rate": 1.5, "children": [{"shape": "box", "half_size": [0.8, 1.5, 0.3]}]}])",
        R"([{"op": "bend", "rate": 0.8, "children": [{"shape": "box", "half_size": [1.5, 0.2, 0.4]}]}])",
        R"([{"op": "repeat", "period": [1, 0, 1], "children": [{"shape": "sphere", "radius": 0.3, "position": [0.1, 0, 0]}]}])",
        R"([{"op": "repeat", "period": [1, 1, 0], "count": [3, 2, 0], "children": [{"shape": "sphere", "radius": 0.7}]}])",
        R"([{"op": "smooth_union", "radius": 0.5, "children": [{"shape": "sphere", "radius": 1}, {"shape": "box", "half_size": [0.5, 0.5, 0.5], "position": [1, 0, 0]}]}])",
        R"([{"op": "smooth_subtract", "radius": 0.3, "children": [{"shape": "box", "half_size": [1, 1, 1]}, {"shape": "sphere", "radius": 1.2}]}])"));

TEST(SdfProgram, RefusesWhatCannotBeMarchedSafely) {
  auto twistPlane = buildSdfProgram(sceneOf(R"([{"op": "twist", "rate": 1, "children": [{"shape": "plane"}]}])"));
  ASSERT_FALSE(twistPlane);
  EXPECT_EQ(twistPlane.error().where, "/sdf/0");
  auto crowded = buildSdfProgram(
      sceneOf(R"([{"op": "repeat", "period": [1, 0, 0], "children": [{"shape": "sphere", "radius": 2}]}])"));
  ASSERT_FALSE(crowded);
}

TEST(SdfCodegen, HoldsOnlyTheNodeTypesUsed) {
  GeneratedMap map = generateMap(*buildSdfProgram(sceneOf(R"([{"shape": "sphere", "radius": 1}])")));
  EXPECT_NE(map.glsl.find("sdSphere"), std::string::npos);
  EXPECT_EQ(map.glsl.find("sdBox"), std::string::npos);
  EXPECT_EQ(map.glsl.find("sdMandelbulb"), std::string::npos);
}

TEST(SdfCodegen, ValuesDoNotChangeTheCode) {
  auto a = generateMap(*buildSdfProgram(sceneOf(R"([{"shape": "sphere", "radius": 1, "position": [0, 1, 0]}])")));
  auto b = generateMap(*buildSdfProgram(sceneOf(R"([{"shape": "sphere", "radius": 2, "position": [3, 1, 0]}])")));
  EXPECT_EQ(a.glsl, b.glsl);
}

// The bound on unevaluated instances must stay useful away from the array (a loose one makes the
// march crawl and soft shadows go dark above a repeat).
TEST(SdfEval, RepeatBoundIsTightAwayFromTheArray) {
  for (const char* sdf :
       {R"([{"op": "repeat", "period": [0.6, 0, 0.6], "count": [4, 0, 3], "children": [{"shape": "sphere", "radius": 0.15}]}])",
        R"([{"op": "repeat", "period": [1, 0, 0], "children": [{"shape": "sphere", "radius": 0.7}]}])"}) {
    auto prog = buildSdfProgram(sceneOf(sdf));
    ASSERT_TRUE(prog);
    SdfEvaluator eval(*prog);
    EXPECT_GT(eval.distance({0.3, 5, 0.3}), 5 - 0.7 - 0.5) << sdf;
    EXPECT_GT(eval.distance({-0.2, 0, 6}), 6 - 0.7 - 0.5) << sdf;
  }
}

// Over-relaxed steps (Keinert et al. 2014) never pass a surface: the first hit along random rays
// through a field of spheres is the analytic one, for every relaxation factor; and on grazing rays
// over a plane they take fewer steps than unit steps do.
TEST(SphereTrace, RelaxationFindsTheFirstSurfaceInFewerSteps) {
  Scene s = sceneOf(R"([{"shape": "sphere", "radius": 0.4, "position": [0, 0, -3]},
                        {"shape": "sphere", "radius": 0.2, "position": [0.5, 0.2, -1.5]},
                        {"shape": "sphere", "radius": 1.0, "position": [-0.5, -0.3, -6]}])");
  auto prog = buildSdfProgram(s);
  SdfEvaluator eval(*prog);
  struct Ball { glm::dvec3 c; double r; } balls[] = {{{0, 0, -3}, 0.4}, {{0.5, 0.2, -1.5}, 0.2}, {{-0.5, -0.3, -6}, 1.0}};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.25, 0.25);
  for (double omega : {1.0, 1.3, 1.6, 1.95}) {
    for (int k = 0; k < 2000; ++k) {
      glm::dvec3 dir = glm::normalize(glm::dvec3(u(rng), u(rng), -1));
      double exact = 1e30;
      bool silhouette = false;  // within the hit epsilon's reach of a sphere's outline: either is right
      for (const Ball& b : balls) {
        double bq = glm::dot(dir, -b.c), c = glm::dot(b.c, b.c) - b.r * b.r, disc = bq * bq - c;
        double axis = std::sqrt(std::max(glm::dot(b.c, b.c) - bq * bq, 0.0));
        silhouette |= std::abs(axis - b.r) < 0.01;
        if (disc >= 0) exact = std::min(exact, -bq - std::sqrt(disc));
      }
      if (silhouette) continue;
      TraceParams p;
      p.tMax = 20;
      p.epsilonPerMetre = 1e-4;
      p.relaxation = omega;
      TraceResult r = sphereTrace(eval, {0, 0, 0}, dir, p);
      if (exact > 1e29) {
        EXPECT_FALSE(r.hit && r.t < 19) << "omega " << omega << " ray " << k;
        continue;
      }
      ASSERT_TRUE(r.hit) << "omega " << omega << " ray " << k;
      EXPECT_NEAR(r.t, exact, 1e-4 * exact) << "omega " << omega << " ray " << k;
    }
  }
  Scene plane = sceneOf(R"([{"shape": "plane"}])");
  auto planeProg = buildSdfProgram(plane);
  SdfEvaluator planeEval(*planeProg);
  TraceParams p;
  p.maxSteps = 4096;
  p.tMax = 1000;
  glm::dvec3 grazing = glm::normalize(glm::dvec3(0, -0.02, -1));
  TraceResult unit = sphereTrace(planeEval, {0, 1, 0}, grazing, p);
  p.relaxation = 1.6;
  TraceResult relaxed = sphereTrace(planeEval, {0, 1, 0}, grazing, p);
  ASSERT_TRUE(unit.hit && relaxed.hit);
  EXPECT_NEAR(relaxed.t, unit.t, 1e-6 * unit.t);
  EXPECT_LT(relaxed.steps, 0.7 * unit.steps) << relaxed.steps << " relaxed, " << unit.steps << " unit steps";
}

// The sampled pixel of each k x k block cycles through every position, in the ordered-dither order.
TEST(SamplePhase, CoversEveryPixelOfTheBlockInBayerOrder) {
  EXPECT_EQ(samplePhase(0, 2), glm::ivec2(0, 0));
  EXPECT_EQ(samplePhase(1, 2), glm::ivec2(1, 1));
  EXPECT_EQ(samplePhase(2, 2), glm::ivec2(1, 0));
  EXPECT_EQ(samplePhase(3, 2), glm::ivec2(0, 1));
  for (int k : {1, 2, 4}) {
    std::set<std::pair<int, int>> seen;
    for (int i = 0; i < k * k; ++i) seen.insert({samplePhase(i, k).x, samplePhase(i, k).y});
    EXPECT_EQ(int(seen.size()), k * k);
  }
  // k = 4: the first four phases fall in four different 2x2 quadrants.
  std::set<std::pair<int, int>> quadrants;
  for (int i = 0; i < 4; ++i) quadrants.insert({samplePhase(i, 4).x / 2, samplePhase(i, 4).y / 2});
  EXPECT_EQ(quadrants.size(), 4u);
}

// Physics and picking far from the origin: a program built for an origin near the queries (the
// player's position, say) reads every value relative to it, so a nested group and an unbounded
// repeat 1,000 km out are as exact on the CPU as at the origin. Built for the world origin
// instead, the floats of 1e6 m are 6 cm apart and the distances off by centimetres.
TEST(SdfEval, FarFromTheOriginAProgramBuiltNearbyIsExact) {
  for (double x : {0.0, 1e4, 1e5, 1e6}) {
    char buf[600];
    std::snprintf(buf, sizeof buf, R"([{"op": "union", "children": [
        {"shape": "sphere", "radius": 0.5, "position": [%.4f, 1, 0.25]},
        {"shape": "box", "half_size": [0.5, 0.5, 0.5], "position": [%.4f, 0.5, -2]}]},
      {"op": "repeat", "period": [3, 0, 3], "children": [{"shape": "sphere", "radius": 0.2, "position": [0, 4, 0]}]}])",
                  x + 0.123, x - 1.377);
    Scene s = sceneOf(buf);
    auto prog = buildSdfProgram(s, glm::dvec3(x, 0, 0));
    ASSERT_TRUE(prog);
    SdfEvaluator eval(*prog);
    if (x == 1e6) {
      auto atWorldOrigin = buildSdfProgram(s);
      glm::dvec3 p(x + 0.723, 1, 0.25);  // 0.1 beside the sphere along x
      EXPECT_GT(std::abs(SdfEvaluator(*atWorldOrigin).distance(p) - 0.1), 1e-3) << "the test sees no float error";
    }
    for (double dx : {-0.3, 0.0, 0.2}) {
      glm::dvec3 p(x + 0.123 + dx, 1.6, 0.25);  // above the sphere
      EXPECT_NEAR(eval.distance(p), glm::length(p - glm::dvec3(x + 0.123, 1, 0.25)) - 0.5, 1e-6) << x;
      glm::dvec3 q(x - 1.377 + dx, 1.25, -2);  // above the box
      EXPECT_NEAR(eval.distance(q), 0.25, 1e-6) << x;
      glm::dvec3 cell(std::round((x + dx) / 3) * 3, 4, 0);  // beside a repeated sphere
      glm::dvec3 r = cell + glm::dvec3(0.1, 0, 0.3);
      EXPECT_NEAR(eval.distance(r), glm::length(r - cell) - 0.2, 1e-6) << x;
    }
  }
}

// Where rays may end (sceneExtent): every surface of the scene lies in its sphere or on a plane of
// it, the planes are the scene's own (a rotated, scaled, moved one included), and a top-level node
// that is unbounded and not a plane leaves the extent unknown.
TEST(SdfEval, SceneExtentHoldsEverySurface) {
  Scene s = sceneOf(R"([
      {"shape": "plane", "normal": [0, 1, 0], "offset": -0.5, "rotation_deg": [12, 0, 20], "position": [1, 2, 3], "scale": 2},
      {"shape": "sphere", "radius": 0.5, "position": [3, 1, -2]},
      {"op": "union", "position": [-2, 0.5, 1], "children": [
        {"shape": "box", "half_size": [0.5, 1, 0.25], "rotation_deg": [0, 30, 0]},
        {"shape": "torus", "major_radius": 0.6, "minor_radius": 0.2, "position": [0, 1.5, 0]}]}])");
  auto prog = buildSdfProgram(s, glm::dvec3(0.5, 0, 0));
  ASSERT_TRUE(prog);
  SceneExtent e = sceneExtent(*prog);
  ASSERT_TRUE(e.bounded);
  ASSERT_GT(glm::length(glm::vec3(e.planes[0])), 0.5f);
  EXPECT_EQ(glm::length(glm::vec3(e.planes[1])), 0.0f) << "one plane";
  Scene planeOnly = s;
  planeOnly.sdf.resize(1);
  auto planeProg = buildSdfProgram(planeOnly, glm::dvec3(0.5, 0, 0));
  SdfEvaluator all(*prog), plane(*planeProg);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-4, 4);
  int inside = 0;
  for (int i = 0; i < 100000; ++i) {
    glm::dvec3 p(u(rng), u(rng), u(rng));  // (program coordinates: relative to its origin)
    glm::dvec3 world = p + glm::dvec3(0.5, 0, 0);
    double toPlane = glm::dot(glm::dvec3(e.planes[0]), p) - e.planes[0].w;
    ASSERT_NEAR(toPlane, plane.distance(world), 1e-4) << "the plane's distance at " << p.x << " " << p.y << " " << p.z;
    if (all.distance(world) > 0 || toPlane <= 0) continue;
    ++inside;  // inside a bounded node: within the sphere
    EXPECT_LE(glm::length(glm::vec3(p) - glm::vec3(e.sphere)), e.sphere.w) << p.x << " " << p.y << " " << p.z;
  }
  EXPECT_GT(inside, 50);
  Scene repeat = sceneOf(R"([{"op": "repeat", "period": [2, 0, 2], "children": [{"shape": "sphere", "radius": 0.3}]}])");
  EXPECT_FALSE(sceneExtent(*buildSdfProgram(repeat)).bounded) << "a repeat reaches everywhere";
}
