// The culling grid (compile/sdf_cull.h) against evaluating every root: a CPU mirror of
// cull_grid.glsl's cell and bound must never exceed the true distance, must equal it wherever the
// nearest root lies within the bound, and must list far fewer roots per cell than the scene has.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>
#include <sstream>

#include "compile/sdf_codegen.h"
#include "compile/sdf_cull.h"
#include "compile/sdf_eval.h"
#include "scene/scene_json.h"

using namespace hybrid;

namespace {

// A field of n shapes of five kinds (two of them, the ellipsoid and the octahedron, only bounds of
// their distance), every seventh a smooth blend of two (one prefab), and a floor (unbounded: never
// culled).
Scene field(int n) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> x(-20, 20), z(-20, 0), r(0.2, 0.6);
  std::ostringstream sdf;
  sdf << R"({"sdf": [{"shape": "plane"})";
  const char* kinds[] = {R"("shape": "sphere", "radius": %R)", R"("shape": "box", "half_size": [%R, %R, %R])",
                         R"("shape": "torus", "major_radius": %R, "minor_radius": 0.1)",
                         R"("shape": "ellipsoid", "radii": [%R, 0.1, %R])", R"("shape": "octahedron", "radius": %R)"};
  for (int i = 0; i < n; ++i) {
    std::string k = kinds[i % 5];
    for (size_t at = k.find("%R"); at != std::string::npos; at = k.find("%R")) k.replace(at, 2, std::to_string(r(rng)));
    if (i % 7 == 6) {
      sdf << R"(, {"op": "smooth_union", "radius": 0.1, "children": [{"shape": "sphere", "radius": 0.3},
               {"shape": "box", "half_size": [0.2, 0.2, 0.2], "position": [0.3, 0, 0]}], "position": [)"
          << x(rng) << ", 0.3, " << z(rng) << "]}";
      continue;
    }
    sdf << ", {" << k << R"(, "position": [)" << x(rng) << ", " << r(rng) << ", " << z(rng) << "]}";
  }
  sdf << "]}";
  auto s = parseScene(sdf.str(), "field.json");
  EXPECT_TRUE(s) << s.error().message();
  return s ? *s : Scene{};
}

struct Culled {
  double distance;
  double bound;
  int candidates;
  double margin;  // the cell's
  bool inGrid;
};

// cull_grid.glsl's cullCell and the generated mapCulled, in double precision.
Culled culledDistance(const SdfEvaluator& eval, const SdfProgram& prog, const GeneratedMap& map, const CullGrid& g,
                      glm::dvec3 p) {
  glm::dvec3 lo(g.min), dims(g.dims), size(g.cell);
  glm::dvec3 q = glm::clamp(p, lo, lo + dims * size);
  glm::dvec3 c = glm::clamp(glm::floor((q - lo) / size), glm::dvec3(0), dims - 1.0);
  glm::dvec3 cellLo = lo + c * size;
  int k = map.structureCount;
  size_t cell = size_t(c.x + dims.x * (c.y + dims.y * c.z)) * (k + 2);
  float margin;
  std::memcpy(&margin, &g.lists[cell + k + 1], sizeof margin);
  double inside = 1e18;
  for (int i = 0; i < 3; ++i) {
    if (c[i] > 0.5) inside = std::min(inside, q[i] - cellLo[i]);
    if (c[i] < dims[i] - 1.5) inside = std::min(inside, cellLo[i] + size[i] - q[i]);
  }
  inside += margin;
  Culled r{0, std::sqrt(glm::dot(p - q, p - q) + inside * inside), 0, margin, p == q};
  r.distance = r.bound;
  for (int s = 0; s < k; ++s)
    for (uint32_t i = g.lists[cell + s]; i < g.lists[cell + s + 1]; ++i) {
      int base = int(g.lists[i] & ((1u << GeneratedMap::kTagShift) - 1)), node = -1;
      for (const CulledRoot& root : map.culled)
        if (prog.nodes[root.node].slots.base == base) node = root.node;
      EXPECT_GE(node, 0) << "a candidate that is no culled root";
      if (node < 0) continue;
      r.distance = std::min(r.distance, eval.nodeDistance(node, p));
      ++r.candidates;
    }
  return r;
}

}  // namespace

TEST(SdfCull, RootsOfEqualCodeShareOneStructure) {
  Scene s = field(60);
  auto prog = buildSdfProgram(s);
  ASSERT_TRUE(prog);
  GeneratedMap map = generateMap(*prog, 1);
  EXPECT_EQ(map.culled.size(), 60u);  // every bounded root; the plane stays inline
  // Lone shapes of every kind share one structure (tagged by kind); the blends, another.
  EXPECT_EQ(map.structureCount, 2);
  int blends = 0;
  for (const CulledRoot& r : map.culled) {
    if (prog->nodes[r.node].kind == NodeKind::smooth_union) {
      EXPECT_EQ(r.structure, 1);
      ++blends;
    } else {
      EXPECT_EQ(r.structure, 0);
      const NodeKind order[] = {NodeKind::sphere, NodeKind::box, NodeKind::torus, NodeKind::ellipsoid, NodeKind::octahedron};
      EXPECT_EQ(r.tag, std::find(std::begin(order), std::end(order), prog->nodes[r.node].kind) - std::begin(order));
    }
  }
  EXPECT_EQ(blends, 8);
  size_t loops = 0;
  for (size_t at = map.glsl.find("for (int i = CL("); at != std::string::npos; at = map.glsl.find("for (int i = CL(", at + 1))
    ++loops;
  EXPECT_EQ(loops, 4u);  // one per structure, in mapCulled and mapMaterialCulled
  // Below the threshold, or with culling off, everything is inlined as before.
  EXPECT_TRUE(generateMap(*prog, 0).culled.empty());
  EXPECT_TRUE(generateMap(*prog, minCulledRoots("auto")).culled.empty());  // 60 < 200
  EXPECT_EQ(generateMap(*prog, minCulledRoots("grid")).culled.size(), 60u);
}

TEST(SdfCull, GridDistanceIsABoundAndExactNearSurfaces) {
  Scene s = field(200);
  auto prog = buildSdfProgram(s);
  ASSERT_TRUE(prog);
  GeneratedMap map = generateMap(*prog, 1);
  CullGrid grid = buildCullGrid(*prog, map);
  ASSERT_GT(grid.dims.x * grid.dims.y * grid.dims.z, 16);
  SdfEvaluator eval(*prog);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> x(-30, 30), y(-2, 6), z(-30, 10);
  int exactChecks = 0;
  double candidates = 0;
  const int kPoints = 4000;
  for (int i = 0; i < kPoints; ++i) {
    glm::dvec3 p(x(rng), y(rng), z(rng));
    if (i % 2) {  // every other point near a root, where the distance must be exact
      const Bound& b = prog->bounds[map.culled[rng() % map.culled.size()].node];
      std::uniform_real_distribution<double> near(-1, 1);
      double reach = b.radius + 2 * grid.cell;
      p = glm::dvec3(b.centre) + reach * glm::dvec3(near(rng), near(rng), near(rng));
    }
    double truth = 1e30;
    for (const CulledRoot& r : map.culled) truth = std::min(truth, eval.nodeDistance(r.node, p));
    Culled c = culledDistance(eval, *prog, map, grid, p);
    candidates += c.candidates;
    // Float parameters against double evaluation: a few ulps of slack.
    ASSERT_LE(c.distance, truth + 1e-5) << "at " << p.x << ", " << p.y << ", " << p.z;
    if (truth <= c.bound) {
      ASSERT_NEAR(c.distance, truth, 1e-9) << "a root within the bound was not listed";
      ++exactChecks;
    }
    // Inside the grid the margin reaches a root from anywhere in the cell: the distance is exact.
    if (c.inGrid) {
      ASSERT_NEAR(c.distance, truth, 1e-9) << "inside the grid at " << p.x << ", " << p.y << ", " << p.z;
    }
    EXPECT_GE(c.margin, 0.8 * grid.cell);  // so a march's step near a cell face is never tiny
  }
  EXPECT_GT(exactChecks, kPoints / 4);
  // The point of it: a step evaluates a few candidates, not the 200 roots.
  EXPECT_LT(candidates / kPoints, 200.0 / 8);
}

TEST(SdfCull, OneCellListsEveryRoot) {
  Scene s = field(40);
  auto prog = buildSdfProgram(s);
  GeneratedMap map = generateMap(*prog, 1);
  CullGrid all = buildCullGrid(*prog, map, true);
  EXPECT_EQ(all.dims, glm::ivec3(1));
  EXPECT_EQ(all.candidates, 40u);
  SdfEvaluator eval(*prog);
  for (glm::dvec3 p : {glm::dvec3(0, 1, -5), glm::dvec3(100, 50, 100), glm::dvec3(-3, 0.2, -19)}) {
    double truth = 1e30;
    for (const CulledRoot& r : map.culled) truth = std::min(truth, eval.nodeDistance(r.node, p));
    EXPECT_NEAR(culledDistance(eval, *prog, map, all, p).distance, truth, 1e-9);
  }
}
