#include "compile/brick_volume.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <unordered_map>

namespace hybrid {
namespace {

constexpr int kB = BrickVolume::kBrick, kS = BrickVolume::kStored;
constexpr int kMaxSearchCells = 16;  // farther empty cells keep this bound (still a lower bound)
constexpr char kMagic[8] = {'h', 'y', 'b', 'b', 'r', 'k', '0', '2'};

size_t cellIndex(const BrickVolume& v, glm::ivec3 c) { return (size_t(c.z) * v.cells.y + c.y) * v.cells.x + c.x; }

struct OriginHash {
  size_t operator()(glm::ivec3 o) const { return size_t(o.x) * 73856093u ^ size_t(o.y) * 19349663u ^ size_t(o.z) * 83492791u; }
};

// Distance between two cells' boxes, in cells.
float cellGap(glm::ivec3 a, glm::ivec3 b) {
  glm::vec3 gap = glm::max(glm::vec3(glm::abs(a - b)) - 1.0f, glm::vec3(0));
  return glm::length(gap);
}

}  // namespace

BrickVolume packBricks(const std::vector<glm::ivec3>& leafOrigins, const VoxelSampler& valueAt, float voxelSize,
                       float outerBand, float innerBand) {
  BrickVolume v;
  v.voxelSize = voxelSize;
  if (leafOrigins.empty()) return v;
  glm::ivec3 lo(INT32_MAX), hi(INT32_MIN);
  for (glm::ivec3 o : leafOrigins) lo = glm::min(lo, o), hi = glm::max(hi, o);
  v.cellOrigin = lo;
  v.cells = (hi - lo) / kB + 1;
  size_t cells = size_t(v.cells.x) * v.cells.y * v.cells.z;
  v.cellBrick.assign(cells, -1);
  v.cellDistance.assign(cells, 0.0f);
  v.values.resize(leafOrigins.size() * kS * kS * kS);
  for (size_t b = 0; b < leafOrigins.size(); ++b) {
    glm::ivec3 o = leafOrigins[b];
    v.cellBrick[cellIndex(v, (o - lo) / kB)] = int32_t(b);
    float* out = &v.values[b * kS * kS * kS];
    for (int z = 0; z < kS; ++z)
      for (int y = 0; y < kS; ++y)
        for (int x = 0; x < kS; ++x) *out++ = valueAt(o + glm::ivec3(x, y, z) - 1);
  }
  // Empty cells: the gap to the nearest brick's cell (rings searched outwards until no farther
  // ring can be nearer), signed by the region's value at the cell's centre.
  float cellSize = kB * voxelSize;
  for (int z = 0; z < v.cells.z; ++z)
    for (int y = 0; y < v.cells.y; ++y)
      for (int x = 0; x < v.cells.x; ++x) {
        glm::ivec3 c(x, y, z);
        size_t i = cellIndex(v, c);
        if (v.cellBrick[i] >= 0) continue;
        float best = kMaxSearchCells;
        for (int ring = 1; ring <= kMaxSearchCells && float(ring - 1) < best; ++ring)
          for (int dz = -ring; dz <= ring; ++dz)
            for (int dy = -ring; dy <= ring; ++dy)
              for (int dx = -ring; dx <= ring; ++dx) {
                if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) != ring) continue;
                glm::ivec3 n = c + glm::ivec3(dx, dy, dz);
                if (glm::any(glm::lessThan(n, glm::ivec3(0))) || glm::any(glm::greaterThanEqual(n, v.cells))) continue;
                if (v.cellBrick[cellIndex(v, n)] >= 0) best = std::min(best, cellGap(c, n));
              }
        bool inside = valueAt(lo + c * kB + kB / 2) < 0;
        // The surface lies within the bricks, so its distance is at least the gap. And every voxel
        // within the narrow band is in a brick: this cell's voxel centres are at least the band
        // away, and its points at least that less half a voxel's diagonal.
        float band = (inside ? innerBand : outerBand) - 0.8660254f * voxelSize;
        v.cellDistance[i] = (inside ? -1.0f : 1.0f) * std::max(best * cellSize, band);
      }
  return v;
}

float sampleBrickVolume(const BrickVolume& v, glm::vec3 local) {
  if (v.cellBrick.empty()) return 1e30f;
  glm::vec3 boxLo = v.boxMin(), boxHi = v.boxMax();
  glm::vec3 q = glm::clamp(local, boxLo, boxHi);
  glm::vec3 outside = local - q;
  glm::vec3 u = q / v.voxelSize;  // index space
  glm::ivec3 c = glm::clamp(glm::ivec3(glm::floor((u + 0.5f - glm::vec3(v.cellOrigin)) / float(kB))), glm::ivec3(0), v.cells - 1);
  size_t i = cellIndex(v, c);
  float d;
  int32_t brick = v.cellBrick[i];
  glm::vec3 inCell = u - glm::vec3(v.cellOrigin + c * kB);  // voxels from the cell's first voxel centre
  if (brick < 0) {
    // Any path to the surface leaves the cell first: its bound (which holds on the cell's faces)
    // plus the way to the nearest face.
    glm::vec3 toFaces = glm::min(inCell + 0.5f, 7.5f - inCell) * v.voxelSize;
    float leave = std::max(glm::min(toFaces.x, glm::min(toFaces.y, toFaces.z)), 0.0f);
    d = v.cellDistance[i] + (v.cellDistance[i] < 0 ? -leave : leave);
  } else {
    glm::vec3 f = inCell + 1.0f;  // in [0.5, 8.5): stored index space
    f = glm::clamp(f, glm::vec3(0), glm::vec3(kS - 1.001f));
    glm::ivec3 i0 = glm::ivec3(glm::floor(f));
    glm::vec3 t = f - glm::vec3(i0);
    const float* b = &v.values[size_t(brick) * kS * kS * kS];
    auto at = [&](int x, int y, int z) { return b[(size_t(i0.z + z) * kS + (i0.y + y)) * kS + (i0.x + x)]; };
    float c00 = glm::mix(at(0, 0, 0), at(1, 0, 0), t.x), c10 = glm::mix(at(0, 1, 0), at(1, 1, 0), t.x);
    float c01 = glm::mix(at(0, 0, 1), at(1, 0, 1), t.x), c11 = glm::mix(at(0, 1, 1), at(1, 1, 1), t.x);
    d = glm::mix(glm::mix(c00, c10, t.y), glm::mix(c01, c11, t.y), t.z);
  }
  float o2 = glm::dot(outside, outside);
  if (o2 == 0.0f) return d;
  return std::sqrt(o2 + std::max(d, 0.0f) * std::max(d, 0.0f));  // outside the box is outside the surface
}

uint32_t brickEmptyOctants(const BrickVolume& v, size_t brick) {
  const float* b = &v.values[brick * kS * kS * kS];
  uint32_t mask = 0;
  for (int o = 0; o < 8; ++o) {
    // A sample in the lower half of an axis (voxels -0.5 to 3.5 of the brick) reads stored values
    // 0 to 5 along it; in the upper half, 4 to 9.
    glm::ivec3 lo((o & 1) * 4, (o >> 1 & 1) * 4, (o >> 2 & 1) * 4);
    bool empty = true;
    for (int z = lo.z; z <= lo.z + 5 && empty; ++z)
      for (int y = lo.y; y <= lo.y + 5 && empty; ++y)
        for (int x = lo.x; x <= lo.x + 5 && empty; ++x) empty = b[(size_t(z) * kS + y) * kS + x] == 0.0f;
    if (empty) mask |= 1u << o;
  }
  return mask;
}

// Eigenvalues of the symmetric a^T a by the trigonometric method (Smith 1961).
double smallestSingularValue(const glm::dmat3& a) {
  glm::dmat3 m = glm::transpose(a) * a;  // symmetric; eigenvalues by the trigonometric method
  double p1 = m[0][1] * m[0][1] + m[0][2] * m[0][2] + m[1][2] * m[1][2];
  double q = (m[0][0] + m[1][1] + m[2][2]) / 3;
  if (p1 < 1e-30 * q * q) return std::sqrt(std::max(0.0, std::min({m[0][0], m[1][1], m[2][2]})));
  double p2 = (m[0][0] - q) * (m[0][0] - q) + (m[1][1] - q) * (m[1][1] - q) + (m[2][2] - q) * (m[2][2] - q) + 2 * p1;
  double p = std::sqrt(p2 / 6);
  glm::dmat3 b = (m - q * glm::dmat3(1)) * (1 / p);
  double r = glm::clamp(glm::determinant(b) / 2, -1.0, 1.0);
  double phi = std::acos(r) / 3;
  double smallest = q + 2 * p * std::cos(phi + 2 * M_PI / 3);
  return std::sqrt(std::max(0.0, smallest));
}

std::string serializeBrickVolume(const BrickVolume& v) {
  std::string s(kMagic, sizeof kMagic);
  auto put = [&](const void* p, size_t n) { s.append(static_cast<const char*>(p), n); };
  uint64_t bricks = v.brickCount();
  put(&v.voxelSize, 4), put(&v.cellOrigin, 12), put(&v.cells, 12), put(&bricks, 8);
  put(v.cellBrick.data(), v.cellBrick.size() * 4);
  put(v.cellDistance.data(), v.cellDistance.size() * 4);
  put(v.values.data(), v.values.size() * 4);
  return s;
}

Expected<BrickVolume> deserializeBrickVolume(const std::string& bytes, const std::string& name) {
  BrickVolume v;
  const char* at = bytes.data();
  size_t left = bytes.size();
  auto get = [&](void* p, size_t n) {
    if (left < n) return false;
    std::memcpy(p, at, n);
    at += n, left -= n;
    return true;
  };
  char magic[sizeof kMagic];
  uint64_t bricks = 0;
  if (!get(magic, sizeof magic) || std::memcmp(magic, kMagic, sizeof magic) != 0 || !get(&v.voxelSize, 4) ||
      !get(&v.cellOrigin, 12) || !get(&v.cells, 12) || !get(&bricks, 8))
    return Error{name, "", "not a brick volume (or another version)"};
  uint64_t cells = uint64_t(std::max(v.cells.x, 0)) * uint64_t(std::max(v.cells.y, 0)) * uint64_t(std::max(v.cells.z, 0));
  uint64_t need = cells * 8 + bricks * kS * kS * kS * 4;
  if (glm::any(glm::lessThan(v.cells, glm::ivec3(1))) || cells > (1u << 28) || bricks > cells || need != left ||
      !(v.voxelSize > 0) || !std::isfinite(v.voxelSize))
    return Error{name, "", "brick volume of inconsistent size"};
  v.cellBrick.resize(cells), v.cellDistance.resize(cells), v.values.resize(bricks * kS * kS * kS);
  get(v.cellBrick.data(), cells * 4), get(v.cellDistance.data(), cells * 4), get(v.values.data(), v.values.size() * 4);
  for (int32_t b : v.cellBrick)
    if (b < -1 || b >= int64_t(bricks)) return Error{name, "", "brick index out of range"};
  return v;
}

}  // namespace hybrid
