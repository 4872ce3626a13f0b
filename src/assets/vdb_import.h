#pragma once
// OpenVDB import: which grids a .vdb file holds, and a float grid's leaves (8^3 voxels each, the
// bricks of DESIGN.md's sparse volume). OpenVDB's reader runs in a child process (core/
// isolated_call.h): as packaged it asserts, and allocates whatever a corrupt size asks for, so a
// bad file must not be read inside the engine. Errors name the file and, where known, the grid.
#include <array>
#include <cstdint>
#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"

namespace hybrid {

struct VdbGridInfo {
  std::string name;
  std::string valueType;  // "float", "vec3s", "ptdataidx32", ...
  std::string gridClass;  // "fog volume", "level set", "unknown"
  glm::dvec3 voxelSize{0};
  glm::dmat4 indexToWorld{1};  // for linear transforms (else identity, and linear = false)
  bool linear = false;
  bool savedAsHalf = false;  // float values stored as half floats in the file (read back as floats)
  uint64_t activeVoxels = 0;
  glm::ivec3 indexMin{0}, indexMax{-1};  // active voxels' bounds, inclusive (empty: max < min)
};

struct VdbLeaf {
  glm::ivec3 origin{0};           // index space, a multiple of 8
  std::array<float, 512> values;  // x-major within the leaf: values[(x * 8 + y) * 8 + z], as OpenVDB
  std::array<uint64_t, 8> active;  // bit n of the 512: values[n] is active
};

struct VdbGrid {
  VdbGridInfo info;
  bool fromLevelSet = false;  // loaded as density: a level set converted to fog (OpenVDB's sdfToFogVolume)
  float background = 0;
  float minValue = 0, maxValue = 0;  // over active values
  std::vector<VdbLeaf> leaves;       // active tiles are split into leaves
};

struct VdbContents {
  std::vector<VdbGridInfo> grids;
  std::optional<VdbGrid> loaded;  // the grid asked for
};

// Limits on what a grid may expand to (a corrupt or hostile file must not fill memory).
constexpr size_t kVdbMaxLeaves = 131072;  // 256 MiB of float values

// Reads the file's grids; with gridName, also that grid's leaves, which must be a float grid with a
// linear transform and finite active values. An empty gridName loads the first float grid if there
// is one (and none, without complaint, if there is not).
// `asDensity`: a level set grid is converted to a fog volume (0 outside, rising to 1 inside over the
// narrow band), as a cloud's density.
Expected<VdbContents> readVdb(const std::string& path, const std::optional<std::string>& gridName = std::nullopt,
                              bool asDensity = false);
// From memory: the fuzzer's entry. `name` is the file the errors name. The reader is stopped after
// `seconds` (0: 10 s plus 1 s per 4 MiB; OpenVDB loops for ever on some corrupt files).
Expected<VdbContents> readVdbFromMemory(const uint8_t* data, size_t size, const std::string& name,
                                        const std::optional<std::string>& gridName = std::nullopt,
                                        double seconds = 0, bool asDensity = false);

}  // namespace hybrid
