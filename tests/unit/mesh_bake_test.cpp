// assets/mesh_bake.h and compile/brick_volume.h: the baked brick field against the exact distance
// to the triangles, computed here on the CPU.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "assets/mesh_bake.h"
#include "core/file_io.h"

using namespace hybrid;

namespace {

struct TestMesh {
  std::vector<glm::vec3> positions;
  std::vector<uint32_t> indices;
};

// A closed torus (major radius R about Y, minor r), vertices shared between its quads.
TestMesh torus(float R, float r, int around, int tube) {
  TestMesh m;
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < tube; ++j) {
      float u = 6.2831853f * i / around, v = 6.2831853f * j / tube;
      m.positions.emplace_back((R + r * std::cos(v)) * std::cos(u), r * std::sin(v), (R + r * std::cos(v)) * std::sin(u));
    }
  auto at = [&](int i, int j) { return uint32_t((i % around) * tube + (j % tube)); };
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < tube; ++j) {
      uint32_t a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      m.indices.insert(m.indices.end(), {a, c, b, a, d, c});
    }
  return m;
}

// Ericson's closest point on a triangle (Real-Time Collision Detection, 5.1.5).
glm::dvec3 closestOnTriangle(glm::dvec3 p, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c) {
  glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
  double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  glm::dvec3 bp = p - b;
  double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  glm::dvec3 cp = p - c;
  double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

double meshDistance(const TestMesh& m, glm::dvec3 p) {
  double best = 1e30;
  for (size_t t = 0; t < m.indices.size(); t += 3) {
    glm::dvec3 q = closestOnTriangle(p, m.positions[m.indices[t]], m.positions[m.indices[t + 1]], m.positions[m.indices[t + 2]]);
    best = std::min(best, glm::length(p - q));
  }
  return best;
}

}  // namespace

TEST(MeshBake, ClosedMeshFieldMatchesTheExactDistanceWithinHalfAVoxel) {
  const float R = 1, r = 0.35f;
  TestMesh m = torus(R, r, 48, 24);
  MeshSdfSettings settings;
  settings.resolution = 64;
  auto sdf = bakeMeshSdf(m.positions, m.indices, settings);
  ASSERT_TRUE(sdf) << sdf.error().message();
  EXPECT_TRUE(sdf->closed);
  EXPECT_EQ(sdf->triangles, m.indices.size() / 3);
  const BrickVolume& v = sdf->volume;
  float voxel = v.voxelSize;
  EXPECT_NEAR(voxel, 2 * (R + r) / 64, 1e-3);
  EXPECT_GT(v.brickCount(), 20u);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> any(-1.6, 1.6), angle(0, 6.2831853);
  int band = 0, far = 0;
  for (int i = 0; i < 3000; ++i) {
    glm::dvec3 p;
    if (i % 2) {  // near the surface: within two voxels of it
      double u = angle(rng), w = angle(rng), off = (any(rng) / 1.6) * 2 * voxel;
      p = glm::dvec3((R + (r + off) * std::cos(w)) * std::cos(u), (r + off) * std::sin(w), (R + (r + off) * std::cos(w)) * std::sin(u));
    } else {
      p = glm::dvec3(any(rng), any(rng) * 0.5, any(rng));
    }
    double exact = meshDistance(m, p);
    double analytic = std::hypot(std::hypot(p.x, p.z) - R, p.y) - r;  // its sign is the mesh's beyond the facets
    double sign = analytic < 0 ? -1 : 1;
    double field = sampleBrickVolume(v, glm::vec3(p));
    if (exact < 2 * voxel) {
      ASSERT_NEAR(field, sign * exact, 0.5 * voxel) << "at " << p.x << ", " << p.y << ", " << p.z;
      ++band;
    } else {
      // Beyond the band: a lower bound (never past the surface), with the right sign.
      ASSERT_LE(std::abs(field), exact + 0.5 * voxel) << "at " << p.x << ", " << p.y << ", " << p.z;
      ++far;
    }
    if (exact > 0.5 * voxel) {
      ASSERT_EQ(field < 0, sign < 0) << "sign wrong at " << p.x << ", " << p.y << ", " << p.z << " (" << field << ")";
    }
  }
  EXPECT_GT(band, 1000);
  EXPECT_GT(far, 500);
}

TEST(MeshBake, EmptyCellsAndTheOutsideAreConservative) {
  TestMesh m = torus(1, 0.2f, 32, 12);
  MeshSdfSettings settings;
  settings.resolution = 96;  // thin: many empty cells in the hole and around
  auto sdf = bakeMeshSdf(m.positions, m.indices, settings);
  ASSERT_TRUE(sdf);
  int emptyCells = 0;
  for (int32_t b : sdf->volume.cellBrick) emptyCells += b < 0;
  EXPECT_GT(emptyCells, 100);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> any(-3, 3);
  for (int i = 0; i < 1500; ++i) {
    glm::dvec3 p(any(rng), any(rng), any(rng));
    double exact = meshDistance(m, p), field = sampleBrickVolume(sdf->volume, glm::vec3(p));
    ASSERT_LE(std::abs(field), exact + 0.5 * sdf->volume.voxelSize) << "at " << p.x << ", " << p.y << ", " << p.z;
    if (exact > 4 * sdf->volume.voxelSize) {  // a step worth taking, and outside
      ASSERT_GT(field, 2 * sdf->volume.voxelSize) << "at " << p.x << ", " << p.y << ", " << p.z;
    }
  }
  // Far away, the bound is not a uselessly small step: it grows with the distance.
  EXPECT_GT(sampleBrickVolume(sdf->volume, {0, 10, 0}), 7.0f);
}

TEST(MeshBake, OpenMeshIsAShellHalfAVoxelThick) {
  TestMesh quad{{{-1, 0, -1}, {1, 0, -1}, {1, 0, 1}, {-1, 0, 1}}, {0, 2, 1, 0, 3, 2}};
  auto sdf = bakeMeshSdf(quad.positions, quad.indices, MeshSdfSettings{});
  ASSERT_TRUE(sdf) << sdf.error().message();
  EXPECT_FALSE(sdf->closed);
  float voxel = sdf->volume.voxelSize;
  for (float y : {-0.08f, -0.03f, 0.0f, 0.02f, 0.05f, 0.09f}) {
    float field = sampleBrickVolume(sdf->volume, {0.3f, y, -0.2f});
    EXPECT_NEAR(field, std::abs(y) - 0.5f * voxel, 0.5f * voxel) << y;
  }
}

TEST(MeshBake, BadMeshesAreErrors) {
  EXPECT_FALSE(bakeMeshSdf({{0, 0, 0}}, {0, 0}, {}));
  EXPECT_FALSE(bakeMeshSdf({{0, 0, 0}, {1, 0, 0}}, {0, 1, 5}, {}));
  auto flat = bakeMeshSdf({{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}, {0, 1, 2}, {});
  ASSERT_FALSE(flat);
  EXPECT_EQ(flat.error().what, "the mesh has no extent (or non-finite positions)");
}

TEST(MeshBake, TheCacheReturnsTheSameFieldAndSurvivesACorruptFile) {
  std::string dir = (std::filesystem::temp_directory_path() / ("hybrid-cache-test-" + std::to_string(::getpid()))).string();
  std::filesystem::remove_all(dir);
  TestMesh m = torus(1, 0.3f, 24, 12);
  MeshSdfSettings settings;
  settings.resolution = 32;
  auto first = bakeMeshSdfCached(m.positions, m.indices, settings, dir);
  ASSERT_TRUE(first);
  EXPECT_FALSE(first->fromCache);
  auto second = bakeMeshSdfCached(m.positions, m.indices, settings, dir);
  ASSERT_TRUE(second);
  EXPECT_TRUE(second->fromCache);
  EXPECT_EQ(second->volume.values, first->volume.values);
  EXPECT_EQ(second->volume.cellDistance, first->volume.cellDistance);
  EXPECT_EQ(second->closed, first->closed);
  settings.resolution = 33;  // other settings: another entry
  auto other = bakeMeshSdfCached(m.positions, m.indices, settings, dir);
  ASSERT_TRUE(other);
  EXPECT_FALSE(other->fromCache);
  for (auto& e : std::filesystem::directory_iterator(dir)) {  // cut every file short
    auto bytes = readBinaryFile(e.path().string());
    ASSERT_TRUE(bytes);
    ASSERT_FALSE(writeFileAtomic(e.path().string(), bytes->data(), bytes->size() / 2));
  }
  auto again = bakeMeshSdfCached(m.positions, m.indices, settings, dir);
  ASSERT_TRUE(again);
  EXPECT_FALSE(again->fromCache);
  EXPECT_EQ(again->volume.values, other->volume.values);
  std::filesystem::remove_all(dir);
}

// A glTF mesh as a shape of the SDF tree (assets/mesh_operands.h): placed by its node, blended
// like any shape, evaluated on the CPU from its brick field.
#include "assets/mesh_operands.h"
#include "compile/sdf_eval.h"
#include "scene/scene_json.h"

TEST(MeshShape, TheBoxMeshIsTheBoxItBoundsAndBlendsLikeAShape) {
  std::string box = std::string(HYBRID_SOURCE_DIR) + "/../shared/assets/gltf/khronos-sample-models/Box/glTF-Embedded/Box.gltf";
  if (!std::filesystem::exists(box)) GTEST_SKIP() << "no assets";
  auto scene = parseScene(R"({"sdf": [{"shape": "mesh", "file": ")" + box + R"(", "position": [1, 2, 3], "scale": 2},
      {"op": "smooth_union", "radius": 0.3, "position": [-5, 0, 0], "children": [
        {"shape": "mesh", "file": ")" + box + R"("}, {"shape": "sphere", "radius": 0.4, "position": [0.6, 0, 0]}]}]})",
                          "shape.json");
  ASSERT_TRUE(scene) << scene.error().message();
  EXPECT_FALSE(buildSdfProgram(*scene)) << "without its field a mesh shape cannot be built";
  MeshOperandCache cache;
  auto resolved = cache.resolve(*scene);
  ASSERT_TRUE(resolved) << resolved.error().message();
  auto prog = buildSdfProgram(*resolved);
  ASSERT_TRUE(prog) << prog.error().message();
  ASSERT_EQ(prog->meshFields.size(), 2u);
  EXPECT_EQ(prog->meshFields[0], prog->meshFields[1]) << "one bake per file";
  SdfEvaluator eval(*prog);
  ASSERT_TRUE(eval.supported());
  float voxel = prog->meshFields[0]->voxelSize;
  // Box.gltf is the unit cube: placed at (1, 2, 3) twice its size, it is a box of half size 1 there.
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> near(-1.3, 1.3);
  for (int i = 0; i < 400; ++i) {
    glm::dvec3 local(near(rng), near(rng), near(rng));
    glm::dvec3 q = glm::abs(local) - 1.0;
    double exact = glm::length(glm::max(q, 0.0)) + std::min(std::max(q.x, std::max(q.y, q.z)), 0.0);
    double d = eval.distance(glm::dvec3(1, 2, 3) + local), halfVoxel = 2 * 0.5 * voxel;  // (scaled by 2)
    if (std::abs(exact) < 2 * 2 * voxel) {  // within the narrow band: the distance
      ASSERT_NEAR(d, exact, halfVoxel + 1e-3) << i;
    } else {  // beyond: a bound
      ASSERT_LE(std::abs(d), std::abs(exact) + halfVoxel) << i;
    }
  }
  // The blend: never above either operand, never more than radius / 4 below their minimum.
  for (int i = 0; i < 200; ++i) {
    glm::dvec3 p = glm::dvec3(-5, 0, 0) + glm::dvec3(near(rng), near(rng), near(rng));
    double sphere = glm::length(p - glm::dvec3(-4.4, 0, 0)) - 0.4;
    double boxD = sampleBrickVolume(*prog->meshFields[0], glm::vec3(p - glm::dvec3(-5, 0, 0)));
    double d = eval.distance(p);
    EXPECT_LE(d, std::min(sphere, boxD) + 1e-5);
    EXPECT_GE(d, std::min(sphere, boxD) - 0.3 / 4 - 1e-5);
  }
  // Bad files are the scene's errors, naming the node's file field.
  auto missing = parseScene(R"({"sdf": [{"op": "union", "children": [{"shape": "sphere", "radius": 1},
      {"shape": "mesh", "file": "nothing-here.glb"}]}]})", "/tmp/bad.json");
  ASSERT_TRUE(missing);
  auto r = cache.resolve(*missing);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message(), "/tmp/bad.json: /sdf/0/children/1/file: /tmp/nothing-here.glb: No such file or directory");
}

TEST(MeshBake, NonUniformScalesAreBoundedByTheSmallestStretch) {
  EXPECT_NEAR(smallestSingularValue(glm::dmat3(2.0)), 2.0, 1e-9);
  glm::dmat3 stretch(1.0);
  stretch[0][0] = 3, stretch[1][1] = 0.5, stretch[2][2] = 2;
  glm::dmat3 turn = glm::dmat3(glm::mat3(rotationFromDegrees({30, 70, -20})));
  EXPECT_NEAR(smallestSingularValue(turn * stretch * glm::transpose(turn)), 0.5, 1e-6);  // (a float rotation)
  EXPECT_NEAR(smallestSingularValue(turn * stretch), 0.5, 1e-6);
  glm::dmat3 shear(1.0);
  shear[1][0] = 1;  // x += y: stretches 1.618 and 0.618
  EXPECT_NEAR(smallestSingularValue(shear), (std::sqrt(5.0) - 1) / 2, 1e-9);
}
