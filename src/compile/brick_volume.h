#pragma once
// DESIGN.md's sparse brick volume, for mesh distance fields (and later cloud density): 8^3-voxel
// bricks, each stored with a one-voxel apron so that trilinear filtering never reads a neighbour,
// and a coarse grid of cells (one brick's extent each) that holds a cell's brick or, for an empty
// cell, a signed lower bound on the distance from anywhere in it to the nearest brick, so that rays
// step safely far from the surface. Plain data; the GPU upload packs the bricks into a 3D atlas.
#include <cstdint>
#include <functional>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "core/error.h"

namespace hybrid {

struct BrickVolume {
  static constexpr int kBrick = 8, kStored = kBrick + 2;  // values per axis: the brick and its apron
  float voxelSize = 1;       // local units; voxel (i, j, k) has its centre at voxelSize * (i, j, k)
  glm::ivec3 cellOrigin{0};  // the first voxel of cell (0, 0, 0), a multiple of 8
  glm::ivec3 cells{0};       // the cell grid's size
  std::vector<int32_t> cellBrick;   // per cell (x fastest): its brick, or -1 when empty
  std::vector<float> cellDistance;  // per cell: empty, a signed lower bound on the distance from any
                                    // of its points to the surface (< 0: inside); with a brick, 0
  std::vector<float> values;        // per brick kStored^3 distances, x fastest, voxel (-1, -1, -1) first

  size_t brickCount() const { return values.size() / (kStored * kStored * kStored); }
  size_t bytes() const { return values.size() * sizeof(float) + cellBrick.size() * 8; }
  // Local-space box the cells cover.
  glm::vec3 boxMin() const { return (glm::vec3(cellOrigin) - 0.5f) * voxelSize; }
  glm::vec3 boxMax() const { return (glm::vec3(cellOrigin + kBrick * cells) - 0.5f) * voxelSize; }
};

// The field at an integer voxel index; beyond the leaves, the background with the sign of the
// region (inside or outside).
using VoxelSampler = std::function<float(glm::ivec3)>;

// Bricks for the given leaves (origins, multiples of 8, all of one volume), values and aprons read
// through valueAt, and the empty cells' distances (box to nearest brick box, searched outwards, and
// no less than the narrow band's half width on the cell's side, outside or inside, less half a
// voxel's diagonal: every voxel within the band must be in a leaf, as in a level set).
BrickVolume packBricks(const std::vector<glm::ivec3>& leafOrigins, const VoxelSampler& valueAt, float voxelSize,
                       float outerBand, float innerBand);

// What the GPU's lookup returns at a local point (shaders/lib/mesh_field.glsl mirrors it):
// trilinear in a brick; in an empty one the cell's bound plus the distance to the cell's nearest
// face; and from outside the cells' box the bound at its nearest point, combined with the way
// there (Pythagoras: the surface is inside).
float sampleBrickVolume(const BrickVolume& v, glm::vec3 local);

// Which octants of a brick (4^3 voxels each; bit x + 2y + 4z, 1 for the upper half of an axis) a
// trilinear sample reads only zeros in: every stored value that a sample in the octant reads (its
// voxels and their +1 neighbours, the apron included) is 0. A density volume's ray crosses such an
// octant at once, as it crosses an empty cell.
uint32_t brickEmptyOctants(const BrickVolume& v, size_t brick);

// The smallest singular value of a linear map: a field's local distances times it never exceed
// the distances after the map (a non-uniform scale's conservative bound).
double smallestSingularValue(const glm::dmat3& a);

// For the disk cache: a versioned binary form, and its checked reading.
std::string serializeBrickVolume(const BrickVolume& v);
Expected<BrickVolume> deserializeBrickVolume(const std::string& bytes, const std::string& name);

}  // namespace hybrid
