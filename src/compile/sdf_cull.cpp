#include "compile/sdf_cull.h"

#include <algorithm>
#include <cmath>

namespace hybrid {

namespace {

constexpr int kMaxCellsPerAxis = 256;
constexpr size_t kMaxCells = size_t(1) << 18;
constexpr size_t kMaxEntries = size_t(1) << 22;
constexpr double kCandidatesPerCell = 0.5;  // the density the cell size aims at (before the margin)

float boxDistance(glm::vec3 p, glm::vec3 lo, glm::vec3 hi) {
  return glm::length(glm::max(glm::max(lo - p, p - hi), glm::vec3(0)));
}

}  // namespace

CullGrid buildCullGrid(const SdfProgram& program, const GeneratedMap& map, bool oneCell) {
  CullGrid g;
  int k = map.structureCount;
  if (map.culled.empty()) {
    g.lists.assign(size_t(k) + 1, uint32_t(k + 1));  // one cell, every list empty
    return g;
  }
  glm::vec3 lo(1e30f), hi(-1e30f);
  double radii = 0;
  for (const CulledRoot& r : map.culled) {
    const Bound& b = program.bounds[r.node];
    lo = glm::min(lo, b.centre - b.radius);
    hi = glm::max(hi, b.centre + b.radius);
    radii += b.radius;
  }
  double n = double(map.culled.size()), meanRadius = radii / n;
  glm::vec3 extent = glm::max(hi - lo, glm::vec3(1e-3f));
  // Cells of about kCandidatesPerCell roots of the bounded region's mean density, no smaller than
  // a root (else every root spans many cells), and few enough cells.
  double cell = std::cbrt(double(extent.x) * extent.y * extent.z * kCandidatesPerCell / n);
  cell = std::max(cell, meanRadius);
  // At most as many entries as a few thousand roots each in a few cells: large roots among small
  // ones (a bound spanning the whole grid) coarsen the grid rather than fill memory.
  auto entriesAt = [&](double c) {
    double sum = 0;
    for (const CulledRoot& r : map.culled) sum += std::pow(std::ceil(2 * (program.bounds[r.node].radius + 0.5 * c) / c) + 1, 3);
    return sum;
  };
  for (;;) {
    glm::dvec3 dims = glm::ceil(glm::dvec3(extent) / cell);
    if (dims.x <= kMaxCellsPerAxis && dims.y <= kMaxCellsPerAxis && dims.z <= kMaxCellsPerAxis &&
        dims.x * dims.y * dims.z <= double(kMaxCells) && entriesAt(cell) <= double(kMaxEntries))
      break;
    cell *= 1.25;
  }
  g.cell = float(cell);
  g.dims = glm::max(glm::ivec3(glm::ceil(glm::dvec3(extent) / cell)), glm::ivec3(1));
  // Centre the grid on the bounds; the steps a ray takes near a face are at least the margin.
  g.min = 0.5f * (lo + hi) - 0.5f * g.cell * glm::vec3(g.dims);
  g.margin = 0.5f * g.cell;
  if (oneCell) {  // a cube around every bound: one cell with no inner faces lists them all
    g.cell = std::max({extent.x, extent.y, extent.z});
    g.dims = glm::ivec3(1);
    g.min = 0.5f * (lo + hi) - 0.5f * g.cell;
  }

  size_t cells = size_t(g.dims.x) * g.dims.y * g.dims.z;
  struct Entry {
    size_t slot;  // cell * k + structure
    uint32_t base;
  };
  std::vector<Entry> entries;
  for (const CulledRoot& r : map.culled) {
    const Bound& b = program.bounds[r.node];
    float reach = b.radius + g.margin;
    glm::ivec3 a = glm::clamp(glm::ivec3(glm::floor((b.centre - reach - g.min) / g.cell)), glm::ivec3(0), g.dims - 1);
    glm::ivec3 z = glm::clamp(glm::ivec3(glm::floor((b.centre + reach - g.min) / g.cell)), glm::ivec3(0), g.dims - 1);
    uint32_t base = uint32_t(program.nodes[r.node].slots.base) | uint32_t(r.tag) << GeneratedMap::kTagShift;
    for (int cz = a.z; cz <= z.z; ++cz)
      for (int cy = a.y; cy <= z.y; ++cy)
        for (int cx = a.x; cx <= z.x; ++cx) {
          glm::vec3 cellLo = g.min + glm::vec3(cx, cy, cz) * g.cell;
          if (boxDistance(b.centre, cellLo, cellLo + g.cell) > reach) continue;
          size_t c = (size_t(cz) * g.dims.y + cy) * g.dims.x + cx;
          entries.push_back({c * k + r.structure, base});
        }
  }
  std::stable_sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.slot < b.slot; });
  size_t offsets = cells * (k + 1);
  g.lists.resize(offsets + entries.size());
  g.candidates = entries.size();
  size_t e = 0;
  for (size_t c = 0; c < cells; ++c) {
    for (int s = 0; s < k; ++s) {
      g.lists[c * (k + 1) + s] = uint32_t(offsets + e);
      for (; e < entries.size() && entries[e].slot == c * k + s; ++e) g.lists[offsets + e] = entries[e].base;
    }
    g.lists[c * (k + 1) + k] = uint32_t(offsets + e);
  }
  return g;
}

std::vector<glm::vec4> cullParamTexels(const CullGrid& g, const std::vector<glm::vec4>& params) {
  std::vector<glm::vec4> texels = {glm::vec4(g.min, g.cell), glm::vec4(glm::vec3(g.dims), g.margin)};
  texels.insert(texels.end(), params.begin(), params.end());
  // The lone-shape structure reads a capsule's second slot for every kind: keep that in range.
  texels.resize(texels.size() + 2, glm::vec4(0));
  return texels;
}

}  // namespace hybrid
