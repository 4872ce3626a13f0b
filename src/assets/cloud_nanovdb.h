#pragma once
// A cloud's density as a NanoVDB grid (NanoVDB's GridBuilder, in the grid's index space: voxel size
// 1), the layout issue 13 measures against the engine's brick volume: the GPU reads it through
// PNanoVDB.h compiled as GLSL (shaders/lib/cloud_nanovdb.glsl), its tree walked per lookup.
#include <cstdint>
#include <vector>

#include "assets/vdb_import.h"

namespace hybrid {

// The grid's buffer in 32-bit words (NanoVDB aligns it to 32 bytes).
std::vector<uint32_t> buildNanoGrid(const VdbGrid& grid);

}  // namespace hybrid
