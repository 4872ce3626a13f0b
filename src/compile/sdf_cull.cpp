#include "compile/sdf_cull.h"

#include "compile/sdf_eval.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace hybrid {

namespace {

constexpr int kMaxCellsPerAxis = 256;
constexpr size_t kMaxCells = size_t(1) << 18;
constexpr size_t kMaxEntries = size_t(1) << 22;
constexpr double kPadCells = 2;  // the grid reaches this many cells past the roots' bounds
constexpr double kCandidatesPerCell = 0.5;  // the density the cell size aims at (before the margin)
constexpr float kMaxMarginCells = 8;  // beyond, an empty region's cells stay conservative, not exact

float boxDistance(glm::vec3 p, glm::vec3 lo, glm::vec3 hi) {
  return glm::length(glm::max(glm::max(lo - p, p - hi), glm::vec3(0)));
}

// Per cell, how far its candidates reach: far enough that from every point of the cell some listed
// root's distance is at most the margin. Distances are 1-Lipschitz, so a root's distance anywhere
// in the cell is at most its distance at the cell's centre plus half the cell's diagonal (for a
// custom function, which the CPU cannot evaluate: the centre's distance to its bounding sphere's
// far side). The root must be listed too: its value is at least its sphere's distance from the
// centre. Then wherever the march samples inside the grid, a listed root is nearer than the bound
// on the unlisted ones, and the distance is exactly every root's minimum: the culled image is the
// unculled one. (Roots bucketed by centre; rings of cells searched outwards until no farther ring
// can do better. Margins stop at kMaxMarginCells, which bounds the lists of empty regions.)
std::vector<float> cellMargins(const SdfProgram& program, const GeneratedMap& map, const CullGrid& g) {
  size_t cells = size_t(g.dims.x) * g.dims.y * g.dims.z;
  auto cellOf = [&](glm::vec3 p) { return glm::clamp(glm::ivec3(glm::floor((p - g.min) / g.cell)), glm::ivec3(0), g.dims - 1); };
  auto index = [&](glm::ivec3 c) { return (size_t(c.z) * g.dims.y + c.y) * g.dims.x + c.x; };
  std::vector<std::vector<int>> byCell(cells);
  for (size_t i = 0; i < map.culled.size(); ++i) byCell[index(cellOf(program.bounds[map.culled[i].node].centre))].push_back(int(i));
  std::vector<float> margins(cells);
  int maxRing = std::max({g.dims.x, g.dims.y, g.dims.z});
  SdfEvaluator eval(program);
  bool exact = eval.supported();
  float halfDiagonal = 0.5f * std::sqrt(3.0f) * g.cell, maxRadius = 0;
  for (const CulledRoot& r : map.culled) maxRadius = std::max(maxRadius, program.bounds[r.node].radius);
  for (int z = 0; z < g.dims.z; ++z)
    for (int y = 0; y < g.dims.y; ++y)
      for (int x = 0; x < g.dims.x; ++x) {
        glm::ivec3 c(x, y, z);
        glm::vec3 lo = g.min + glm::vec3(c) * g.cell, centre = lo + 0.5f * g.cell;
        float best = kMaxMarginCells * g.cell;
        for (int ring = 0; ring <= maxRing && float(ring - 1) * g.cell - maxRadius + halfDiagonal < best; ++ring)
          for (int dz = -ring; dz <= ring; ++dz)
            for (int dy = -ring; dy <= ring; ++dy)
              for (int dx = -ring; dx <= ring; ++dx) {
                if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) != ring) continue;
                glm::ivec3 n = c + glm::ivec3(dx, dy, dz);
                if (glm::any(glm::lessThan(n, glm::ivec3(0))) || glm::any(glm::greaterThanEqual(n, g.dims))) continue;
                for (int i : byCell[index(n)]) {
                  const Bound& b = program.bounds[map.culled[i].node];
                  float away = glm::length(b.centre - centre);
                  if (away - b.radius + halfDiagonal >= best) continue;  // no nearer than that
                  double d = exact ? std::max(eval.nodeDistance(map.culled[i].node, glm::dvec3(centre)), double(away - b.radius))
                                   : away + b.radius;
                  best = std::min(best, float(d) + halfDiagonal);
                }
              }
        // (A little slack: the GPU's float distances against the CPU's double ones.)
        margins[index(c)] = best * 1.0001f + 1e-4f;
      }
  return margins;
}

}  // namespace

CullGrid buildCullGrid(const SdfProgram& program, const GeneratedMap& map, bool oneCell, const glm::vec3* viewpoint) {
  CullGrid g;
  int k = map.structureCount;
  if (map.culled.empty()) {
    g.lists.assign(size_t(k) + 2, uint32_t(k + 2));  // one cell, every list empty
    g.lists.back() = 0;                               // (its margin, 0.0f)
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
  // The cell follows the roots' density; the box then reaches the viewpoint (when not far: a
  // camera kilometres away would make cells of nothing).
  glm::vec3 boundsExtent = extent;
  if (viewpoint && !oneCell) {
    glm::vec3 grown = glm::max(hi, *viewpoint + 1e-3f) - glm::min(lo, *viewpoint - 1e-3f);
    if (glm::all(glm::lessThanEqual(grown, 4.0f * extent + 8.0f * float(meanRadius)))) {
      lo = glm::min(lo, *viewpoint - 1e-3f);
      hi = glm::max(hi, *viewpoint + 1e-3f);
    }
  }
  // Cells of about kCandidatesPerCell roots of the bounded region's mean density, no smaller than
  // a root (else every root spans many cells), and few enough cells.
  double cell = std::cbrt(double(boundsExtent.x) * boundsExtent.y * boundsExtent.z * kCandidatesPerCell / n);
  cell = std::max(cell, meanRadius);
  // Cells more on every side: a floor around the roots takes their shadows there, and its shadow
  // rays then start inside the grid, where the distance is exact.
  if (!oneCell) lo -= float(kPadCells * cell), hi += float(kPadCells * cell);
  extent = glm::max(hi - lo, glm::vec3(1e-3f));
  // Entries estimated with the margin of a dense region (about 1.5 cells, cellMargins): large
  // roots among small ones (a bound spanning the whole grid) coarsen the grid rather than fill
  // memory. (Empty regions' margins are capped at kMaxMarginCells.)
  auto entriesAt = [&](double c) {
    double sum = 0;
    for (const CulledRoot& r : map.culled) sum += std::pow(std::ceil(2 * (program.bounds[r.node].radius + 1.5 * c) / c) + 1, 3);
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
  if (oneCell) {  // a cube around every bound: one cell with no inner faces lists them all
    g.cell = std::max({extent.x, extent.y, extent.z});
    g.dims = glm::ivec3(1);
    g.min = 0.5f * (lo + hi) - 0.5f * g.cell;
  }

  size_t cells = size_t(g.dims.x) * g.dims.y * g.dims.z;
  std::vector<float> margins = cellMargins(program, map, g);
  struct Entry {
    size_t slot;  // cell * k + structure
    uint32_t base;
  };
  std::vector<Entry> entries;
  float widest = *std::max_element(margins.begin(), margins.end());
  for (const CulledRoot& r : map.culled) {
    const Bound& b = program.bounds[r.node];
    float reach = b.radius + widest;
    glm::ivec3 a = glm::clamp(glm::ivec3(glm::floor((b.centre - reach - g.min) / g.cell)), glm::ivec3(0), g.dims - 1);
    glm::ivec3 z = glm::clamp(glm::ivec3(glm::floor((b.centre + reach - g.min) / g.cell)), glm::ivec3(0), g.dims - 1);
    uint32_t base = uint32_t(program.nodes[r.node].slots.base) | uint32_t(r.tag) << GeneratedMap::kTagShift;
    for (int cz = a.z; cz <= z.z; ++cz)
      for (int cy = a.y; cy <= z.y; ++cy)
        for (int cx = a.x; cx <= z.x; ++cx) {
          glm::vec3 cellLo = g.min + glm::vec3(cx, cy, cz) * g.cell;
          size_t c = (size_t(cz) * g.dims.y + cy) * g.dims.x + cx;
          if (boxDistance(b.centre, cellLo, cellLo + g.cell) > b.radius + margins[c]) continue;
          entries.push_back({c * k + r.structure, base});
        }
  }
  std::stable_sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.slot < b.slot; });
  size_t stride = k + 2, offsets = cells * stride;
  g.lists.resize(offsets + entries.size());
  g.candidates = entries.size();
  size_t e = 0;
  for (size_t c = 0; c < cells; ++c) {
    for (int s = 0; s < k; ++s) {
      g.lists[c * stride + s] = uint32_t(offsets + e);
      for (; e < entries.size() && entries[e].slot == c * k + s; ++e) g.lists[offsets + e] = entries[e].base;
    }
    g.lists[c * stride + k] = uint32_t(offsets + e);
    std::memcpy(&g.lists[c * stride + k + 1], &margins[c], sizeof(float));
  }
  return g;
}

std::vector<glm::vec4> cullParamTexels(const CullGrid& g, const std::vector<glm::vec4>& params) {
  std::vector<glm::vec4> texels = {glm::vec4(g.min, g.cell), glm::vec4(glm::vec3(g.dims), 0.0f)};
  texels.insert(texels.end(), params.begin(), params.end());
  // The lone-shape structure reads a capsule's second slot for every kind: keep that in range.
  texels.resize(texels.size() + 2, glm::vec4(0));
  return texels;
}

}  // namespace hybrid
