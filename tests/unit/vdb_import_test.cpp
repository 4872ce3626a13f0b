// assets/vdb_import.h on the shared OpenVDB samples, and on bad bytes: errors name the file, and
// nothing the reader does to a corrupt file (crash, hang, huge allocations) reaches the caller.
#include <gtest/gtest.h>

#include <bit>
#include <chrono>
#include <cstring>
#include <filesystem>

#include "assets/vdb_import.h"
#include "core/file_io.h"

using namespace hybrid;

namespace {
const std::string kAssets = std::string(HYBRID_SOURCE_DIR) + "/../shared/assets/vdb/";
}

TEST(VdbImport, FogVolumeLeavesMatchWhatTheFileSays) {
  if (!std::filesystem::exists(kAssets)) GTEST_SKIP() << "no ../shared/assets";
  // Figures from ../shared/assets/vdb/VDB_PROBE_openvdb-10.0.1.txt (OpenVDB's own print-out).
  auto vdb = readVdb(kAssets + "arnold-usd/torus01.vdb", "voxel_fog_density");
  ASSERT_TRUE(vdb) << vdb.error().message();
  ASSERT_EQ(vdb->grids.size(), 1u);
  const VdbGridInfo& g = vdb->grids[0];
  EXPECT_EQ(g.valueType, "float");
  EXPECT_EQ(g.gridClass, "fog volume");
  EXPECT_NEAR(g.voxelSize.x, 0.403231, 1e-6);
  EXPECT_EQ(g.activeVoxels, 2450u);
  EXPECT_EQ(g.indexMin, glm::ivec3(-25, -4, 1));
  EXPECT_EQ(g.indexMax, glm::ivec3(-4, 4, 22));
  EXPECT_TRUE(g.linear);
  // Index (i, j, k) lands at world voxelSize * (i, j, k) (a UniformScaleMap).
  glm::dvec4 w = g.indexToWorld * glm::dvec4(-25, -4, 1, 1);
  EXPECT_NEAR(w.x, -25 * 0.403231, 1e-5);
  EXPECT_NEAR(w.z, 0.403231, 1e-5);

  ASSERT_TRUE(vdb->loaded);
  const VdbGrid& grid = *vdb->loaded;
  EXPECT_NEAR(grid.minValue, 0.0268698, 1e-6);
  EXPECT_NEAR(grid.maxValue, 100, 1e-4);
  EXPECT_EQ(grid.background, 0.0f);
  uint64_t active = 0;
  glm::ivec3 lo(1 << 30), hi(-(1 << 30));
  for (const VdbLeaf& l : grid.leaves) {
    EXPECT_EQ(l.origin % 8, glm::ivec3(0));
    for (int n = 0; n < 512; ++n) {
      if (!((l.active[n >> 6] >> (n & 63)) & 1)) continue;
      ++active;
      glm::ivec3 c = l.origin + glm::ivec3(n >> 6, (n >> 3) & 7, n & 7);
      lo = glm::min(lo, c), hi = glm::max(hi, c);
      EXPECT_GE(l.values[n], grid.minValue);
    }
  }
  EXPECT_EQ(active, 2450u);
  EXPECT_EQ(lo, g.indexMin);  // the leaves' layout (x-major) agrees with the grid's bounds
  EXPECT_EQ(hi, g.indexMax);
}

TEST(VdbImport, LevelSetLoadsAndTheFirstFloatGridIsTheDefault) {
  if (!std::filesystem::exists(kAssets)) GTEST_SKIP() << "no ../shared/assets";
  auto vdb = readVdb(kAssets + "openvdb-org-samples/sphere.vdb", "");
  ASSERT_TRUE(vdb) << vdb.error().message();
  ASSERT_TRUE(vdb->loaded);
  EXPECT_EQ(vdb->loaded->info.name, "ls_sphere");
  EXPECT_EQ(vdb->loaded->info.gridClass, "level set");
  EXPECT_NEAR(vdb->loaded->background, 0.150024, 1e-5);  // three voxels of 0.05: the narrow band
  EXPECT_LT(vdb->loaded->minValue, 0);
}

TEST(VdbImport, WhatCannotBeLoadedIsAnErrorNamingFileAndGrid) {
  if (!std::filesystem::exists(kAssets)) GTEST_SKIP() << "no ../shared/assets";
  std::string points = kAssets + "arnold-usd/pointgrid.vdb";
  auto listed = readVdb(points);  // listing a points grid is fine
  ASSERT_TRUE(listed) << listed.error().message();
  EXPECT_EQ(listed->grids.at(0).name, "points");
  EXPECT_FALSE(listed->loaded);
  auto none = readVdb(points, "");  // no float grid: nothing loaded, no complaint
  ASSERT_TRUE(none);
  EXPECT_FALSE(none->loaded);
  auto wrongType = readVdb(points, "points");
  ASSERT_FALSE(wrongType);
  EXPECT_EQ(wrongType.error().message(),
            points + ": grid 'points': holds ptdataidx32 values; only float grids can be loaded");
  auto missing = readVdb(kAssets + "arnold-usd/torus01.vdb", "density");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message().find("has no grid named 'density'; its grids: 'voxel_fog_density' (float)"),
            std::string::npos)
      << missing.error().message();
  auto absent = readVdb(kAssets + "no-such-file.vdb");
  ASSERT_FALSE(absent);
  EXPECT_EQ(absent.error().message(), kAssets + "no-such-file.vdb: No such file or directory");
}

TEST(VdbImport, TruncatedAndGarbageBytesAreErrors) {
  if (!std::filesystem::exists(kAssets)) GTEST_SKIP() << "no ../shared/assets";
  auto bytes = readBinaryFile(kAssets + "arnold-usd/torus01.vdb");
  ASSERT_TRUE(bytes);
  for (size_t cut : {size_t(0), size_t(4), size_t(8), size_t(60), size_t(200), size_t(1000), size_t(5000),
                     bytes->size() / 2, bytes->size() - 100, bytes->size() - 1}) {
    auto r = readVdbFromMemory(bytes->data(), cut, "cut.vdb", "", 5);
    ASSERT_FALSE(r) << "a file cut at " << cut << " of " << bytes->size() << " bytes loaded";
    EXPECT_EQ(r.error().file, "cut.vdb");
    EXPECT_EQ(r.error().message().find('\n'), std::string::npos);
  }
  const char* text = "{\"camera\": {}}";
  auto json = readVdbFromMemory(reinterpret_cast<const uint8_t*>(text), std::strlen(text), "scene.vdb", "");
  ASSERT_FALSE(json);
  EXPECT_NE(json.error().message().find("scene.vdb: OpenVDB cannot read it"), std::string::npos) << json.error().message();
}

// Inputs on which OpenVDB crashed, hung or allocated gigabytes (tools/fuzz.sh and an in-process
// fuzzing of OpenVDB itself), replayed: an error within the time limit.
TEST(VdbImport, FuzzRegressions) {
  int replayed = 0;
  for (auto& e : std::filesystem::directory_iterator(std::string(HYBRID_SOURCE_DIR) + "/tests/fuzz/regressions/vdb")) {
    if (e.path().extension() != ".vdb") continue;
    auto bytes = readBinaryFile(e.path().string());
    ASSERT_TRUE(bytes);
    auto start = std::chrono::steady_clock::now();
    auto r = readVdbFromMemory(bytes->data(), bytes->size(), e.path().string(), "", 2);
    double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_LT(s, 10.0) << e.path();
    ASSERT_FALSE(r) << e.path() << " loaded";
    EXPECT_EQ(r.error().message().find('\n'), std::string::npos);
    ++replayed;
  }
  EXPECT_GE(replayed, 5);
}
