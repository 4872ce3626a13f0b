// Culling (sdf.culling = grid) renders the image that evaluating every root at every step renders
// (sdf.culling = all: the same generated code, one cell listing every root) to a linear-colour
// RMSE below 1e-3, with far fewer primitive evaluations per pixel.
#include <cmath>
#include <random>
#include <sstream>

#include "render/render_fixture.h"

namespace hybrid::test {

namespace {

// 90 shapes of three kinds (three structures: short compiles) over a floor, seen from above it.
std::string fieldScene(const char* culling) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> x(-9, 9), z(-18, 0), r(0.25, 0.5);
  std::ostringstream s;
  s << R"({"camera": {"position": [0, 3, 4], "target": [0, 0, -7], "near": 0.05, "far": 80},
           "settings": {"sdf.culling": ")" << culling << R"("},
           "sdf": [{"shape": "plane"})";
  for (int i = 0; i < 90; ++i) {
    double a = r(rng), px = x(rng), pz = z(rng);
    if (i % 3 == 0) s << R"(, {"shape": "sphere", "radius": )" << a;
    else if (i % 3 == 1) s << R"(, {"shape": "box", "half_size": [)" << a << ", " << a << ", " << 0.6 * a << "]";
    else s << R"(, {"shape": "torus", "major_radius": )" << a << R"(, "minor_radius": 0.12)";
    s << R"(, "position": [)" << px << ", " << a << ", " << pz << "]}";
  }
  s << "]}";
  return s.str();
}

double mean(const FloatImage& image) {
  double sum = 0;
  for (float v : image.pixels) sum += v;
  return sum / double(image.pixels.size());
}

}  // namespace

TEST_F(RenderTest, GridCullingRendersWhatEvaluatingEveryRootRenders) {
  const int W = 160, H = 96;
  FrameOutputs grid = render(parse(fieldScene("grid")), W, H);
  FrameOutputs all = render(parse(fieldScene("all")), W, H);
  ASSERT_EQ(grid.depth.pixels.size(), size_t(W * H));
  ASSERT_EQ(all.depth.pixels.size(), size_t(W * H));

  // Pixels next to a hit change or a depth jump (silhouettes) flip with any change of step pattern:
  // they are left out, as in the hard-case tests.
  auto hit = [](const FrameOutputs& o, int i) { return o.layer.pixels[i] != 0.0f; };
  int off = 0, mismatched = 0, hits = 0;
  double sumDepth = 0;
  int depthOff = 0;
  for (int y = 1; y < H - 1; ++y)
    for (int x = 1; x < W - 1; ++x) {
      int i = y * W + x;
      bool edge = false;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          int k = i + dy * W + dx;
          for (const FrameOutputs* o : {&grid, &all})
            edge |= hit(*o, k) != hit(*o, i) ||
                    (hit(*o, i) && std::abs(o->depth.pixels[k] - o->depth.pixels[i]) > 0.05f * o->depth.pixels[i]);
        }
      ASSERT_TRUE(std::isfinite(grid.linear.pixels[3 * i])) << "pixel " << x << ", " << y;
      if (edge) continue;
      ++off;
      if (hit(grid, i) != hit(all, i)) {
        ++mismatched;
        continue;
      }
      if (!hit(grid, i)) continue;
      ++hits;
      // Normals far apart: the two stopped on different surfaces, a sub-pixel edge the neighbours
      // did not show (the hard-case tests leave these out too).
      const float* ng = &grid.normal.pixels[3 * i];
      const float* na = &all.normal.pixels[3 * i];
      if (ng[0] * na[0] + ng[1] * na[1] + ng[2] * na[2] < 0.9f) continue;
      double z = all.depth.pixels[i];
      double err = std::abs(grid.depth.pixels[i] - z) / z;
      sumDepth += err;
      if (err > 6e-3) ++depthOff;
    }
  EXPECT_GT(hits, off / 2);
  EXPECT_LE(mismatched, off / 1000) << "hit/miss differs off silhouettes";
  // Both stop within the hit epsilon (half a pixel footprint, 0.5 * 1.1e-2 rad here) of the surface,
  // but for a few pixels on edges the silhouette test cannot see (a box top against the floor
  // behind it, under 5 % deeper).
  EXPECT_LE(depthOff, off / 1000) << "pixels whose depth differs by more than 0.6 %";
  EXPECT_LT(sumDepth / hits, 1e-4);
  // The same image: where a listed root is nearer than the bound on the rest, the distance is
  // exactly every root's minimum, and the margin makes that so almost everywhere.
  double sq = 0;
  for (size_t i = 0; i < grid.linear.pixels.size(); ++i) {
    double d = double(grid.linear.pixels[i]) - all.linear.pixels[i];
    sq += d * d;
  }
  EXPECT_LT(std::sqrt(sq / double(grid.linear.pixels.size())), 1e-3) << "linear colour RMSE";
  // What culling is for: every step of `all` evaluates the 90 shapes, `grid` a cell's candidates.
  double evalsGrid = mean(grid.evals), evalsAll = mean(all.evals);
  EXPECT_GT(evalsAll, 8 * evalsGrid) << "evaluations per pixel: all " << evalsAll << ", grid " << evalsGrid;
}

}  // namespace hybrid::test
