#pragma once
// The culling grid: a uniform grid over the bounded roots' spheres, each cell listing, structure by
// structure, the roots whose bound comes within the cell's margin of it. For a point in a cell, a
// root not listed is at least margin + (the distance to the cell's nearest inner face) away, so
// the listed candidates and that bound give a distance no larger than the true one; and the margin
// reaches far enough that inside the grid it is the true one (cellMargins, cull_grid.glsl).
#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "compile/sdf_codegen.h"

namespace hybrid {

struct CullGrid {
  glm::vec3 min{0};     // the grid's first corner (render-origin relative, like the bounds)
  float cell = 1;       // cell edge, metres
  glm::ivec3 dims{1};
  // The list buffer: per cell, structureCount + 1 offsets into this array (the candidates of
  // structure s are [offsets[s], offsets[s+1])) and the cell's margin (float bits: how far beyond
  // the cell a root still counts as a candidate); then the candidates' parameter bases.
  std::vector<uint32_t> lists;
  size_t candidates = 0;  // entries over every cell
};

// Chooses the cell from the roots' density (a few candidates per cell) and fills the lists. An
// empty `map.culled` gives a one-cell grid with no candidates (the buffer must still be bound).
// `oneCell` (sdf.culling = all, the baseline): one cell listing every root, whose bound never binds.
// `viewpoint` (the camera, in the program's space) is taken into the grid's box: outside the box
// the bound is only a bound, and rays from a camera inside never sample there before a surface.
CullGrid buildCullGrid(const SdfProgram& program, const GeneratedMap& map, bool oneCell = false,
                       const glm::vec3* viewpoint = nullptr);

// The parameter buffer: the grid's header (min, cell; dims, 0), then every scene parameter.
std::vector<glm::vec4> cullParamTexels(const CullGrid& grid, const std::vector<glm::vec4>& params);

}  // namespace hybrid
