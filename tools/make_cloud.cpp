// hybrid_make_cloud: writes fog-volume .vdb files with OpenVDB (built with the project).
//   hybrid_make_cloud cumulus OUT.vdb [--seed N] [--size METRES] [--voxel METRES]
//       a cumulus-like cloud: a few overlapping puffs on a flat base, their surface eroded by
//       fractal noise, density rising over a soft edge; sparse (only voxels with density).
//   hybrid_make_cloud sphere OUT.vdb --radius R [--voxel H]
//   hybrid_make_cloud box OUT.vdb --half X,Y,Z [--voxel H]
//       a uniform density of 1 (the analytic test cases), each boundary voxel holding the fraction
//       of it inside the shape (8^3 subsamples), so the trilinear field's chords are the shape's.
// The grid is named "density", voxel (i, j, k) centred at (i, j, k) * voxel size; --also NAME
// writes a copy of it under that name too (a file with two float grids: the loader's error case);
// --store half saves its values as half floats (OpenVDB's setSaveFloatAsHalf, as many files do).
#include <openvdb/openvdb.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

namespace {

int usage(const char* what) {
  std::fprintf(stderr, "error: %s\nusage: hybrid_make_cloud cumulus|sphere|box OUT.vdb [--seed N] [--size M] "
                       "[--voxel H] [--radius R] [--half X,Y,Z] [--also NAME] [--store float|half]\n", what);
  return 2;
}

// Value noise on the integer lattice (a hash of the corner), smoothly interpolated; fBm of it.
double hash(int x, int y, int z, uint32_t seed) {
  uint32_t h = uint32_t(x) * 73856093u ^ uint32_t(y) * 19349663u ^ uint32_t(z) * 83492791u ^ seed * 2654435761u;
  h ^= h >> 13, h *= 0x5bd1e995u, h ^= h >> 15;
  return double(h & 0xffffff) / double(0xffffff);
}
double valueNoise(double x, double y, double z, uint32_t seed) {
  int ix = int(std::floor(x)), iy = int(std::floor(y)), iz = int(std::floor(z));
  double fx = x - ix, fy = y - iy, fz = z - iz;
  auto s = [](double t) { return t * t * (3 - 2 * t); };
  double u = s(fx), v = s(fy), w = s(fz), sum = 0;
  for (int dz = 0; dz < 2; ++dz)
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx)
        sum += hash(ix + dx, iy + dy, iz + dz, seed) * (dx ? u : 1 - u) * (dy ? v : 1 - v) * (dz ? w : 1 - w);
  return sum;
}
double fbm(double x, double y, double z, uint32_t seed) {
  double sum = 0, amp = 0.5, f = 1;
  for (int o = 0; o < 4; ++o, amp *= 0.5, f *= 2.03) sum += amp * valueNoise(x * f, y * f, z * f, seed + uint32_t(o));
  return sum;  // about [0, 0.94]
}

// Fills the grid over the index box with value(centre) where positive (active).
void fill(openvdb::FloatGrid& grid, openvdb::Coord lo, openvdb::Coord hi, const std::function<float(int, int, int)>& value) {
  auto acc = grid.getAccessor();
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) {
        float v = value(x, y, z);
        if (v > 0) acc.setValue(openvdb::Coord(x, y, z), v);
      }
}

// The fraction of voxel (x, y, z) (size h) inside the shape, 8^3 subsamples where the voxel is near
// its surface (|signed distance| within a voxel's half diagonal).
float coverage(int x, int y, int z, double h, const std::function<double(double, double, double)>& sdf) {
  double cx = x * h, cy = y * h, cz = z * h, d = sdf(cx, cy, cz);
  if (d < -0.8661 * h) return 1.0f;
  if (d > 0.8661 * h) return 0.0f;
  int inside = 0;
  for (int k = 0; k < 8; ++k)
    for (int j = 0; j < 8; ++j)
      for (int i = 0; i < 8; ++i)
        inside += sdf(cx + ((i + 0.5) / 8 - 0.5) * h, cy + ((j + 0.5) / 8 - 0.5) * h, cz + ((k + 0.5) / 8 - 0.5) * h) < 0;
  return float(inside) / 512.0f;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) return usage("needs a kind and an output file");
  std::string kind = argv[1], out = argv[2];
  double voxel = kind == "cumulus" ? 0.1 : 0.02, size = 12, radius = 0;
  double half[3] = {0, 0, 0};
  uint32_t seed = 1;
  std::string also;
  bool storeHalf = false;
  for (int i = 3; i < argc; ++i) {
    std::string a = argv[i];
    if (i + 1 >= argc) return usage((a + " needs a value").c_str());
    std::string v = argv[++i];
    char* end = nullptr;
    if (a == "--also") {
      if (v.empty()) return usage("--also needs a grid name");
      also = v;
      end = &v.back() + 1;
    } else if (a == "--store") {
      if (v != "float" && v != "half") return usage("--store expects float or half");
      storeHalf = v == "half";
      end = &v.back() + 1;
    } else if (a == "--seed") seed = uint32_t(std::strtoul(v.c_str(), &end, 10));
    else if (a == "--voxel") voxel = std::strtod(v.c_str(), &end);
    else if (a == "--size") size = std::strtod(v.c_str(), &end);
    else if (a == "--radius") radius = std::strtod(v.c_str(), &end);
    else if (a == "--half") {
      if (std::sscanf(v.c_str(), "%lf,%lf,%lf", &half[0], &half[1], &half[2]) != 3) return usage("--half expects X,Y,Z");
      end = &v.back() + 1;
    } else return usage(("unknown option " + a).c_str());
    if (!end || *end) return usage((a + ": not a number: " + v).c_str());
  }
  if (!(voxel > 0) || !(size > 0)) return usage("--voxel and --size must be positive");
  openvdb::initialize();
  openvdb::FloatGrid::Ptr grid = openvdb::FloatGrid::create(0.0f);
  grid->setName("density");
  grid->setGridClass(openvdb::GRID_FOG_VOLUME);
  grid->setTransform(openvdb::math::Transform::createLinearTransform(voxel));
  auto box = [&](double x, double y, double z) {  // index bounds of a world box, one voxel beyond
    return std::pair(openvdb::Coord(int(std::floor(-x / voxel)) - 1, int(std::floor(-y / voxel)) - 1, int(std::floor(-z / voxel)) - 1),
                     openvdb::Coord(int(std::ceil(x / voxel)) + 1, int(std::ceil(y / voxel)) + 1, int(std::ceil(z / voxel)) + 1));
  };
  if (kind == "sphere") {
    if (!(radius > 0)) return usage("sphere needs --radius > 0");
    auto sdf = [&](double x, double y, double z) { return std::sqrt(x * x + y * y + z * z) - radius; };
    auto [lo, hi] = box(radius, radius, radius);
    fill(*grid, lo, hi, [&](int x, int y, int z) { return coverage(x, y, z, voxel, sdf); });
  } else if (kind == "box") {
    if (!(half[0] > 0 && half[1] > 0 && half[2] > 0)) return usage("box needs --half X,Y,Z, all positive");
    auto sdf = [&](double x, double y, double z) {
      double q[3] = {std::abs(x) - half[0], std::abs(y) - half[1], std::abs(z) - half[2]};
      double outside = std::sqrt(std::pow(std::max(q[0], 0.0), 2) + std::pow(std::max(q[1], 0.0), 2) + std::pow(std::max(q[2], 0.0), 2));
      return outside + std::min(std::max({q[0], q[1], q[2]}), 0.0);
    };
    auto [lo, hi] = box(half[0], half[1], half[2]);
    fill(*grid, lo, hi, [&](int x, int y, int z) { return coverage(x, y, z, voxel, sdf); });
  } else if (kind == "cumulus") {
    // Puffs: a big one in the middle, smaller ones around and above it, bottoms cut flat.
    struct Puff { double x, y, z, r; };
    std::vector<Puff> puffs = {{0, 0.35, 0, 0.32}};
    for (int k = 0; k < 7; ++k) {
      double a = 6.2831853 * (k + hash(k, 1, 2, seed)) / 7, d = 0.2 + 0.15 * hash(k, 3, 4, seed);
      puffs.push_back({d * std::cos(a), 0.22 + 0.25 * hash(k, 5, 6, seed), d * std::sin(a), 0.14 + 0.1 * hash(k, 7, 8, seed)});
    }
    double s = size;
    auto density = [&](double x, double y, double z) {  // x, y, z in units of the cloud's size
      if (y < 0.06) return 0.0;
      double inside = -1e9;
      for (const Puff& p : puffs)
        inside = std::max(inside, p.r - std::sqrt((x - p.x) * (x - p.x) + (y - p.y) * (y - p.y) + (z - p.z) * (z - p.z)));
      double erosion = 0.12 * fbm(x * 9 + 17, y * 9, z * 9, seed);
      double edge = (inside - erosion + 0.04) / 0.05;  // a soft edge 5 % of the size wide
      double base = std::clamp((y - 0.06) / 0.05, 0.0, 1.0);
      return std::clamp(edge, 0.0, 1.0) * base;
    };
    auto [lo, hi] = box(0.6 * s, 0.8 * s, 0.6 * s);
    lo = openvdb::Coord(lo.x(), 0, lo.z());
    fill(*grid, lo, hi, [&](int x, int y, int z) { return float(density(x * voxel / s, y * voxel / s, z * voxel / s)); });
  } else {
    return usage(("unknown kind " + kind).c_str());
  }
  grid->pruneGrid();
  grid->setSaveFloatAsHalf(storeHalf);
  // Renamed when complete: never a half-written file, and writers of the same file at once (tests
  // in parallel) each rename their own whole one.
  std::string partial = out + "." + std::to_string(getpid()) + ".partial";
  try {
    openvdb::io::File file(partial);
    openvdb::GridPtrVec grids = {grid};
    if (!also.empty()) {
      openvdb::GridBase::Ptr copy = grid->deepCopyGrid();
      copy->setName(also);
      grids.push_back(copy);
    }
    file.write(grids);
    file.close();
  } catch (const openvdb::Exception& e) {
    std::remove(partial.c_str());
    std::fprintf(stderr, "error: %s: %s\n", out.c_str(), e.what());
    return 1;
  }
  if (std::rename(partial.c_str(), out.c_str()) != 0) {
    std::remove(partial.c_str());
    std::fprintf(stderr, "error: %s: cannot write it\n", out.c_str());
    return 1;
  }
  std::printf("%s: %s, %llu active voxels of %g m\n", out.c_str(), kind.c_str(),
              (unsigned long long)grid->activeVoxelCount(), voxel);
  return 0;
}
