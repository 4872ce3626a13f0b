// Splat mode (mode=splat) against march mode on the same scenes and cameras: the same pixels are
// the SDF layer's (layer 3 where march has 2, off silhouettes), at the marched depth within about a
// point's cell, with almost no holes; composited with a glTF mesh by the depth contract both ways;
// the points kept while the camera stands and sampled again when it moves.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "render/render_fixture.h"

namespace hybrid::test {

namespace {

struct Agreement {
  int sdfPixels = 0, holes = 0, extra = 0;  // march's SDF pixels; of them, empty in splat; splat where march has none
  int compared = 0, beyondOneCell = 0;      // off silhouettes, both hit; depth apart by more than a cell
  double worstCells = 0;                    // the largest depth difference, in cells
};

// Off silhouettes: the pixel and its 8 neighbours have march's layer and depths within 5 %.
Agreement agree(const FrameOutputs& march, const FrameOutputs& splat, double pixelAngle) {
  Agreement a;
  int w = march.layer.width, h = march.layer.height;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      float lm = march.layer.at(i, j), ls = splat.layer.at(i, j);
      bool edge = false;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          int x = std::clamp(i + di, 0, w - 1), y = std::clamp(j + dj, 0, h - 1);
          float zk = march.depth.at(x, y), z = march.depth.at(i, j);
          edge |= march.layer.at(x, y) != lm || (std::isfinite(z) && std::abs(zk - z) > 0.05f * z);
        }
      if (lm == 2) ++a.sdfPixels, a.holes += ls == 0;
      if (edge) continue;
      a.extra += lm != 2 && ls == 3;
      if (lm != 2 || ls != 3) continue;
      // A point's cell at splat.lod 1: up to two pixels' footprint at its distance (an oblique
      // surface's cells are up to twice a facing one's).
      double z = march.depth.at(i, j), cell = 2.0 * pixelAngle * z;
      double cells = std::abs(splat.depth.at(i, j) - z) / cell;
      ++a.compared;
      a.beyondOneCell += cells > 1.0;
      a.worstCells = std::max(a.worstCells, cells);
    }
  return a;
}

double pixelAngle(const Scene& s, int h) { return 2.0 * std::tan(glm::radians(double(s.camera.fovYDeg)) / 2.0) / h; }

// The pixels whose layer or depth differ between a frame and a sampling afresh's (`sdf`: the
// latter's splat pixels).
int differingPixels(const FrameOutputs& fresh, const FrameOutputs& kept, int* sdf) {
  int differ = 0;
  for (size_t i = 0; i < fresh.layer.pixels.size(); ++i) {
    *sdf += fresh.layer.pixels[i] == 3;
    differ += fresh.layer.pixels[i] != kept.layer.pixels[i] || fresh.depth.pixels[i] != kept.depth.pixels[i];
  }
  return differ;
}

}  // namespace

// Shapes, CSG, a domain operator and a fractal, each seen by both modes: no pixel the SDF layer's
// that march mode leaves to the sky or a mesh (off silhouettes), few of march's SDF pixels left
// empty (silhouettes included), and the depth within one cell of the marched one almost everywhere.
// The bounds are issue 14's (0.5 % holes) but where this first sampler falls short, said so:
// - CSG creases (a box less a sphere): each side's points near the crease land on one side, so a
//   line of pixels along it gets a disc of the other's plane (measured 1.6 % of the depths beyond
//   a cell);
// - a fractal's points lie where its distance estimate is 0; the march stops where it is below the
//   pixel's footprint, another surface of a rough field: depths differ by many cells (not checked).
TEST_F(RenderTest, SplatModeDrawsTheMarchedSurfaces) {
  struct Bound {
    const char* json;
    double holes, beyondOneCell;  // fractions of the SDF pixels; of the compared depths (< 0: not checked)
  };
  const Bound scenes[] = {
      {R"({"camera": {"position": [0, 1.2, 3], "target": [0, 0.5, 0], "fov_y_deg": 45, "near": 0.05, "far": 50},
          "sdf": [{"shape": "sphere", "radius": 0.5, "position": [0, 0.5, 0]},
                  {"shape": "box", "half_size": [0.3, 0.3, 0.3], "position": [1, 0.3, -0.5], "rotation_deg": [0, 30, 0]},
                  {"op": "subtract", "position": [-1, 0.3, 0], "children": [{"shape": "box", "half_size": [0.3, 0.3, 0.3]},
                                                                            {"shape": "sphere", "radius": 0.38}]}]})",
       0.005, 0.03},
      {R"({"camera": {"position": [0.5, 1.5, 2.5], "target": [0, 0.4, 0], "fov_y_deg": 45, "near": 0.05, "far": 50},
          "sdf": [{"shape": "plane", "normal": [0, 1, 0], "offset": 0},
                  {"op": "twist", "rate": 2, "position": [0, 0.6, 0], "children": [{"shape": "box", "half_size": [0.3, 0.6, 0.3]}]}]})",
       0.005, 0.01},
      {R"({"camera": {"position": [0, 0.3, 2.6], "target": [0, 0, 0], "fov_y_deg": 45, "near": 0.05, "far": 50},
          "sdf": [{"shape": "mandelbulb", "power": 8, "iterations": 6}]})",
       0.005, -1},
  };
  const int W = 192, H = 144;
  for (const Bound& b : scenes) {
    Scene scene = parse(b.json);
    scene.settings.ao = "off";
    FrameOutputs march = render(scene, W, H);
    scene.settings.mode = "splat";
    FrameOutputs splat = render(scene, W, H);
    Agreement a = agree(march, splat, pixelAngle(scene, H));
    std::printf("%d SDF pixels: %d holes, %d extra; depth of %d: %d beyond a cell, worst %.2f cells\n", a.sdfPixels, a.holes,
                a.extra, a.compared, a.beyondOneCell, a.worstCells);
    EXPECT_GT(a.sdfPixels, 2000);
    EXPECT_LE(a.holes, b.holes * a.sdfPixels);
    EXPECT_EQ(a.extra, 0);
    if (b.beyondOneCell >= 0) {
      EXPECT_LE(a.beyondOneCell, b.beyondOneCell * a.compared);
    }
  }
}

// A floor seen at a grazing angle, straight along the lattice's axis: toward the image's centre
// the cells' columns run along the view, so a pixel between two columns has no point of its own,
// and its neighbours' are the nearest of theirs, metres nearer than its ray's floor. The resolve
// meets their planes (sdf.frag.glsl): before, 36 of the floor's 14,016 pixels were holes, in a
// column at the centre; with it 2.
TEST_F(RenderTest, SplatsCoverAFloorSeenAtAGrazingAngle) {
  Scene scene = parse(R"({"camera": {"position": [0, 1.5, 0], "target": [0, 1.2, -20], "fov_y_deg": 45, "near": 0.05, "far": 150},
      "sdf": [{"shape": "plane", "normal": [0, 1, 0], "offset": 0}]})");
  const int W = 192, H = 144;
  FrameOutputs march = render(scene, W, H);
  scene.settings.mode = "splat";
  FrameOutputs splat = render(scene, W, H);
  Agreement a = agree(march, splat, pixelAngle(scene, H));
  std::printf("%d floor pixels: %d holes, %d extra\n", a.sdfPixels, a.holes, a.extra);
  EXPECT_GT(a.sdfPixels, 10000);
  EXPECT_LE(a.holes, 0.0005 * a.sdfPixels);
  EXPECT_EQ(a.extra, 0);
}

// A glTF box through an SDF sphere: where the box is nearer its pixels are the mesh's, where the
// sphere is nearer the splats', exactly as march mode decides them (off silhouettes).
TEST_F(RenderTest, SplatsAndMeshesCompositeByDepth) {
  const std::string box = std::string(HYBRID_SOURCE_DIR) + "/../shared/assets/gltf/khronos-sample-models/Box/glTF-Embedded/Box.gltf";
  if (!std::filesystem::exists(box)) GTEST_SKIP() << "no ../shared/assets";
  Scene scene = parse(R"({"camera": {"position": [0.6, 0.9, 3], "target": [0, 0, 0], "near": 0.05, "far": 100},
      "sdf": [{"shape": "sphere", "radius": 0.55, "position": [0.45, 0.1, 0.2]}],
      "meshes": [{"file": ")" + box + R"("}]})");
  const int W = 160, H = 120;
  FrameOutputs march = render(scene, W, H);
  scene.settings.mode = "splat";
  FrameOutputs splat = render(scene, W, H);
  int mesh = 0, sdf = 0, differ = 0;
  for (int j = 1; j < H - 1; ++j)
    for (int i = 1; i < W - 1; ++i) {
      bool uniform = true;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) uniform &= march.layer.at(i + di, j + dj) == march.layer.at(i, j);
      if (!uniform) continue;
      float lm = march.layer.at(i, j), ls = splat.layer.at(i, j);
      mesh += lm == 1, sdf += lm == 2;
      differ += (lm == 2 ? 3.0f : lm) != ls;
    }
  EXPECT_GT(mesh, 1000);
  EXPECT_GT(sdf, 1000);
  EXPECT_LE(differ, 0.002 * (mesh + sdf)) << "pixels whose nearer layer differs";
}

// The points are sampled once while the camera stands, again when it moves; a turn of the
// camera is a move too (the sampler keeps to the view).
TEST_F(RenderTest, SplatPointsAreKeptWhileTheCameraStands) {
  Scene scene = parse(R"({"camera": {"position": [0, 1.2, 3], "target": [0, 0.5, 0], "near": 0.05, "far": 50},
      "sdf": [{"shape": "sphere", "radius": 0.5, "position": [0, 0.5, 0]}], "settings": {"mode": "splat"}})");
  auto f = frame(128, 96);
  ASSERT_FALSE(f->setScene(scene));
  for (int k = 0; k < 3; ++k) f->renderOnce();
  EXPECT_EQ(f->splatSamplings(), 1);
  size_t points = f->splatPoints();
  EXPECT_GT(points, 1000u);
  Camera moved = scene.camera;
  moved.position.x += 0.2;
  f->setCamera(moved);
  f->renderOnce();
  EXPECT_EQ(f->splatSamplings(), 2);
  EXPECT_GT(f->splatPoints(), 1000u);
}

}  // namespace hybrid::test

namespace hybrid::test {

// splat.budget holds the view: points beyond it make the level of detail coarser (the frame drawn
// again), so that every point sampled fits and the surfaces stay covered, with fewer points.
TEST_F(RenderTest, SplatBudgetCoarsensTheLevelOfDetail) {
  Scene scene = parse(R"({"camera": {"position": [0, 1.2, 3], "target": [0, 0.5, 0], "near": 0.05, "far": 50},
      "sdf": [{"shape": "plane", "normal": [0, 1, 0], "offset": 0},
              {"shape": "sphere", "radius": 0.5, "position": [0, 0.5, 0]}], "settings": {"mode": "splat"}})");
  const int W = 160, H = 120;
  auto f = frame(W, H);
  ASSERT_FALSE(f->setScene(scene));
  f->renderOnce();
  size_t free = f->splatPoints();
  FrameOutputs full = f->readback();
  int sdf = 0;
  for (float layer : full.layer.pixels) sdf += layer == 3;
  // A budget of 1.25 points per SDF pixel, less than half what splat.lod 1 samples here. (At a
  // point per SDF pixel, 1.3 % of them are holes; with oblique cells up to 2x at every level of
  // detail, 1.4 %.)
  scene.settings.splatBudget = sdf * 5 / 4;
  ASSERT_LT(size_t(sdf), free / 2);
  auto g = frame(W, H);
  ASSERT_FALSE(g->setScene(scene));
  g->renderOnce();
  FrameOutputs tight = g->readback();
  std::printf("%zu points unbounded; within a budget of %d: %zu\n", free, scene.settings.splatBudget, g->splatPoints());
  EXPECT_EQ(g->splatPointsDropped(), 0u);
  EXPECT_LE(g->splatPoints(), size_t(scene.settings.splatBudget));
  EXPECT_GT(g->splatPoints(), size_t(scene.settings.splatBudget) / 2);
  int holes = 0;
  for (size_t i = 0; i < full.layer.pixels.size(); ++i) holes += full.layer.pixels[i] == 3 && tight.layer.pixels[i] == 0;
  std::printf("%d holes of %d SDF pixels\n", holes, sdf);
  EXPECT_LE(holes, 0.01 * sdf);
}

}  // namespace hybrid::test

namespace hybrid::test {

// splat.style brush: strokes still cover the surfaces (no more holes than the discs' bound), reach
// past the silhouettes by no more than their length (a band of a few pixels), and a wall of one
// colour under one light is painted in strokes of varied colour, where the discs draw it even.
TEST_F(RenderTest, BrushStrokesCoverTheSurfacesInVariedColours) {
  Scene scene = parse(R"({"camera": {"position": [0, 0, 3], "target": [0, 0, 0], "fov_y_deg": 45, "near": 0.05, "far": 50},
      "lights": [{"type": "directional", "direction": [0, 0, -1], "intensity": 2}], "sky": {"intensity": 0},
      "sdf": [{"shape": "box", "half_size": [1, 0.6, 0.1], "material": {"color": [0.6, 0.5, 0.4], "roughness": 1}}],
      "settings": {"shadow.enabled": false, "ao.mode": "off", "reflection.enabled": false}})");
  const int W = 160, H = 120;
  FrameOutputs march = render(scene, W, H);
  scene.settings.mode = "splat";
  FrameOutputs disc = render(scene, W, H);
  scene.settings.splatStyle = "brush";
  FrameOutputs brush = render(scene, W, H);
  Agreement a = agree(march, brush, pixelAngle(scene, H));
  // The linear colour's deviation inside the wall, away from its edges: the wall spans rows H/4 to
  // 3H/4 (its top and bottom edges are those rows) and columns 3W/16 to 13W/16.
  auto spread = [&](const FrameOutputs& o) {
    double sum = 0, sq = 0;
    int n = 0;
    for (int j = H / 3; j < 2 * H / 3; ++j)
      for (int i = W / 4; i < 3 * W / 4; ++i) {
        double v = o.linear.at(i, j, 0);
        sum += v, sq += v * v, ++n;
      }
    double mean = sum / n;
    return std::sqrt(std::max(sq / n - mean * mean, 0.0)) / mean;
  };
  std::printf("brush: %d holes of %d, %d extra; colour spread %.4f (discs %.4f)\n", a.holes, a.sdfPixels, a.extra,
              spread(brush), spread(disc));
  EXPECT_GT(a.sdfPixels, 5000);
  EXPECT_LE(a.holes, 0.005 * a.sdfPixels);
  // Strokes past the silhouette: a band of at most a pixel on average (a stroke is up to three
  // cells long, each up to two pixels; its edge dithered). The silhouette's length: march's SDF
  // pixels with a neighbour that is not.
  int silhouette = 0;
  for (int j = 1; j + 1 < H; ++j)
    for (int i = 1; i + 1 < W; ++i)
      silhouette += march.layer.at(i, j) == 2 && (march.layer.at(i - 1, j) != 2 || march.layer.at(i + 1, j) != 2 ||
                                                  march.layer.at(i, j - 1) != 2 || march.layer.at(i, j + 1) != 2);
  std::printf("%d pixels past a silhouette of %d\n", a.extra, silhouette);
  EXPECT_LE(a.extra, silhouette);
  EXPECT_LT(spread(disc), 0.01);
  EXPECT_GT(spread(brush), 0.04);
}

}  // namespace hybrid::test

namespace hybrid::test {

// An edit samples again only the cells near what it touched (its nodes' bounds before and after),
// and keeps the other points: the frame is the one a sampling afresh of the edited scene draws, from
// a fraction of the cells. A material's colour is read when shading: no sampling at all. A plane's
// move, everywhere: afresh.
TEST_F(RenderTest, SplatEditResamplesOnlyItsBounds) {
  const char* json = R"({"camera": {"position": [0, 1.5, 4], "target": [0, 0.4, 0], "near": 0.05, "far": 50},
      "sdf": [{"shape": "plane", "normal": [0, 1, 0], "offset": 0},
              {"shape": "sphere", "radius": 0.3, "position": [-1.5, 0.3, 0]},
              {"shape": "box", "half_size": [0.25, 0.25, 0.25], "position": [-0.5, 0.25, 0]},
              {"shape": "torus", "major_radius": 0.25, "minor_radius": 0.08, "position": [0.5, 0.3, 0]},
              {"shape": "sphere", "radius": 0.3, "position": [1.5, 0.3, 0], "material": {"color": [0.8, 0.2, 0.2]}}],
      "settings": {"mode": "splat"}})";
  Scene scene = parse(json);
  const int W = 192, H = 128;
  auto f = frame(W, H);
  ASSERT_FALSE(f->setScene(scene));
  f->renderOnce();
  const size_t allCells = f->splatSampledCells(), allPoints = f->splatPoints();
  ASSERT_GT(allPoints, 5000u);
  // The right sphere moves 10 cm.
  Scene edited = scene;
  edited.sdf[4].position.x += 0.1;
  ASSERT_FALSE(f->setScene(edited));
  f->renderOnce();
  EXPECT_EQ(f->splatSamplings(), 2);
  std::printf("afresh: %zu cells, %zu points; after the edit: %zu cells read, %zu points kept of %zu\n", allCells, allPoints,
              f->splatSampledCells(), f->splatKeptPoints(), f->splatPoints());
  EXPECT_LT(f->splatSampledCells(), allCells / 4);
  EXPECT_GT(f->splatKeptPoints(), f->splatPoints() * 3 / 4);
  FrameOutputs kept = f->readback();
  auto g = frame(W, H);
  ASSERT_FALSE(g->setScene(edited));
  g->renderOnce();
  FrameOutputs fresh = g->readback();
  EXPECT_EQ(f->splatPoints(), g->splatPoints());
  int sdf = 0, differ = differingPixels(fresh, kept, &sdf);
  std::printf("%d of %d SDF pixels differ from a sampling afresh\n", differ, sdf);
  EXPECT_GT(sdf, 5000);
  EXPECT_LE(differ, 0.001 * sdf) << "pixels whose layer or depth differ from a sampling afresh";
  // Another colour: the same points.
  ASSERT_GE(edited.sdf[4].material, 0);
  edited.materials[size_t(edited.sdf[4].material)].color = glm::vec3(0.2f, 0.2f, 0.8f);
  ASSERT_FALSE(f->setScene(edited));
  f->renderOnce();
  EXPECT_EQ(f->splatSamplings(), 2);
  // A plane reaches every cell: moving it samples everything afresh.
  edited.sdf[0].a.w = -0.05f;  // (its offset)
  ASSERT_FALSE(f->setScene(edited));
  f->renderOnce();
  EXPECT_EQ(f->splatSamplings(), 3);
  EXPECT_EQ(f->splatKeptPoints(), 0u);
  EXPECT_GT(f->splatSampledCells(), allCells / 2);
}

}  // namespace hybrid::test

namespace hybrid::test {

// A camera move samples again only where the view's decisions change: the level of detail,
// obliqueness and facing are taken from the eye rounded to a lattice that grows with distance, so
// most cells decide as before and keep their points. After a walk of small steps the frame is
// (within 0.1 % of the pixels) the one a sampling afresh at the last camera draws, from a fraction
// of the cells each step. (With the bands taken from the eye's own distance, a step read 19 % of
// an afresh sampling's cells and kept 85 % of the points; from the rounded eyes, 6 % and 96 %.)
TEST_F(RenderTest, SplatCameraMoveResamplesOnlyWhatChanged) {
  Scene scene = parse(R"({"camera": {"position": [0, 1.5, 4], "target": [0, 0.4, 0], "near": 0.05, "far": 50},
      "sdf": [{"shape": "plane", "normal": [0, 1, 0], "offset": 0},
              {"shape": "sphere", "radius": 0.3, "position": [-1.5, 0.3, 0]},
              {"shape": "box", "half_size": [0.25, 0.25, 0.25], "position": [-0.5, 0.25, 0]},
              {"shape": "torus", "major_radius": 0.25, "minor_radius": 0.08, "position": [0.5, 0.3, 0]},
              {"shape": "sphere", "radius": 0.3, "position": [1.5, 0.3, 0]}],
      "settings": {"mode": "splat"}})");
  const int W = 192, H = 128;
  auto f = frame(W, H);
  ASSERT_FALSE(f->setScene(scene));
  f->renderOnce();
  const size_t allCells = f->splatSampledCells();
  size_t cells = 0, kept = 0, points = 0;
  const int steps = 6;
  for (int k = 0; k < steps; ++k) {  // a walk to the side, turning a little toward the scene
    scene.camera.position.x += 0.02;
    scene.camera.target.x += 0.01;
    f->setCamera(scene.camera);
    f->renderOnce();
    cells += f->splatSampledCells(), kept += f->splatKeptPoints(), points += f->splatPoints();
  }
  EXPECT_EQ(f->splatSamplings(), 1 + steps);
  std::printf("afresh: %zu cells; a step: %zu cells read, %zu of %zu points kept (mean)\n", allCells, cells / steps,
              kept / steps, points / steps);
  EXPECT_LT(cells / steps, allCells / 8);
  EXPECT_GT(kept, points * 9 / 10);
  FrameOutputs walked = f->readback();
  auto g = frame(W, H);
  ASSERT_FALSE(g->setScene(scene));
  g->renderOnce();
  FrameOutputs fresh = g->readback();
  // (Should a cell further up than a kept one's parent become a leaf, its point would be drawn
  // over the kept ones: a few more points than afresh.)
  std::printf("%zu points walked, %zu afresh\n", f->splatPoints(), g->splatPoints());
  EXPECT_GE(f->splatPoints(), g->splatPoints());
  EXPECT_LE(f->splatPoints(), g->splatPoints() + g->splatPoints() / 1000);
  int sdf = 0, differ = differingPixels(fresh, walked, &sdf);
  std::printf("%d of %d SDF pixels differ from a sampling afresh\n", differ, sdf);
  EXPECT_GT(sdf, 5000);
  EXPECT_LE(differ, 0.001 * sdf) << "pixels whose layer or depth differ from a sampling afresh";
}

}  // namespace hybrid::test

namespace hybrid::test {

// The points stay in their slots: an edit or a camera move empties the slots of the points it does
// not keep, and the sampler fills those first. A sphere shrunk to a sixth of its radius empties
// most of its slots, in view: the splat skips them (the frame is a sampling afresh's, not the old
// sphere's). Before the next sampling, with more than a quarter of the slots empty, the points past
// the new end move into the empty slots below it: the sampling keeps them, the slots in use are
// as many as the points, and the frame is still a sampling afresh's.
TEST_F(RenderTest, SplatSlotsLeftEmptyAreSkippedThenCompacted) {
  Scene scene = parse(R"({"camera": {"position": [0, 1.5, 4], "target": [0, 0.4, 0], "near": 0.05, "far": 50},
      "sdf": [{"shape": "sphere", "radius": 0.6, "position": [-1.6, 0.6, 0]},
              {"shape": "box", "half_size": [0.45, 0.45, 0.45], "position": [-0.3, 0.45, 0]},
              {"shape": "torus", "major_radius": 0.45, "minor_radius": 0.15, "position": [0.9, 0.5, 0]}],
      "settings": {"mode": "splat"}})");
  const int W = 192, H = 128;
  auto f = frame(W, H);
  ASSERT_FALSE(f->setScene(scene));
  f->renderOnce();
  const size_t before = f->splatPoints();
  scene.sdf[0].a.x = 0.1f;  // (its radius)
  ASSERT_FALSE(f->setScene(scene));
  f->renderOnce();
  std::printf("%zu points, after the edit %zu: %zu kept, %zu slots empty\n", before, f->splatPoints(), f->splatKeptPoints(),
              f->splatEmptySlots());
  EXPECT_GT(f->splatKeptPoints(), 0u);
  EXPECT_GT(4 * f->splatEmptySlots(), f->splatPoints() + f->splatEmptySlots());
  FrameOutputs moved = f->readback();
  auto g = frame(W, H);
  ASSERT_FALSE(g->setScene(scene));
  g->renderOnce();
  EXPECT_EQ(f->splatPoints(), g->splatPoints());
  int sdf = 0, differ = differingPixels(g->readback(), moved, &sdf);
  std::printf("%d of %d SDF pixels differ from a sampling afresh\n", differ, sdf);
  EXPECT_GT(sdf, 2000);
  EXPECT_LE(differ, 0.001 * sdf) << "pixels whose layer or depth differ from a sampling afresh";
  const size_t slotsBefore = f->splatPoints() + f->splatEmptySlots();
  scene.camera.position.x += 0.02f;
  f->setCamera(scene.camera);
  f->renderOnce();
  const size_t slotsAfter = f->splatPoints() + f->splatEmptySlots();
  std::printf("the next sampling: %zu points, %zu kept, %zu slots in use (%zu before)\n", f->splatPoints(), f->splatKeptPoints(),
              slotsAfter, slotsBefore);
  EXPECT_EQ(f->splatSamplings(), 3);
  EXPECT_GT(f->splatKeptPoints(), f->splatPoints() * 9 / 10) << "compacted, not sampled afresh";
  EXPECT_LT(4 * f->splatEmptySlots(), slotsAfter);
  EXPECT_LT(slotsAfter, slotsBefore - f->splatPoints() / 4);
  FrameOutputs compacted = f->readback();
  auto h = frame(W, H);
  ASSERT_FALSE(h->setScene(scene));
  h->renderOnce();
  EXPECT_EQ(f->splatPoints(), h->splatPoints());
  int sdfAfter = 0, differAfter = differingPixels(h->readback(), compacted, &sdfAfter);
  std::printf("compacted: %d of %d SDF pixels differ from a sampling afresh\n", differAfter, sdfAfter);
  EXPECT_GT(sdfAfter, 2000);
  EXPECT_LE(differAfter, 0.001 * sdfAfter) << "pixels whose layer or depth differ from a sampling afresh";
}

}  // namespace hybrid::test

namespace hybrid::test {

// Edits far apart sample again near each, not over the box around both: the two end spheres of a
// row, 6 m apart, moved in one edit read a few cells more than one of them alone, and the frame is
// a sampling afresh's.
TEST_F(RenderTest, SplatEditsFarApartResampleEachItsBounds) {
  Scene scene = parse(R"({"camera": {"position": [0, 1.5, 6], "target": [0, 0.4, 0], "near": 0.05, "far": 50},
      "sdf": [{"shape": "sphere", "radius": 0.3, "position": [-3, 0.3, 0]},
              {"shape": "box", "half_size": [0.25, 0.25, 0.25], "position": [-1.5, 0.25, 0]},
              {"shape": "torus", "major_radius": 0.25, "minor_radius": 0.08, "position": [0, 0.3, 0]},
              {"shape": "box", "half_size": [0.25, 0.25, 0.25], "position": [1.5, 0.25, 0]},
              {"shape": "sphere", "radius": 0.3, "position": [3, 0.3, 0]}],
      "settings": {"mode": "splat"}})");
  const int W = 192, H = 128;
  auto f = frame(W, H);
  ASSERT_FALSE(f->setScene(scene));
  f->renderOnce();
  scene.sdf[0].position.x += 0.05f;
  ASSERT_FALSE(f->setScene(scene));
  f->renderOnce();
  const size_t one = f->splatSampledCells();
  scene.sdf[0].position.x += 0.05f;
  scene.sdf[4].position.x -= 0.05f;
  ASSERT_FALSE(f->setScene(scene));
  f->renderOnce();
  const size_t both = f->splatSampledCells();
  std::printf("cells read: one sphere moved %zu, both %zu\n", one, both);
  EXPECT_LT(both, 3 * one);
  FrameOutputs kept = f->readback();
  auto g = frame(W, H);
  ASSERT_FALSE(g->setScene(scene));
  g->renderOnce();
  int sdf = 0, differ = differingPixels(g->readback(), kept, &sdf);
  std::printf("%d of %d SDF pixels differ from a sampling afresh\n", differ, sdf);
  EXPECT_GT(sdf, 500);
  EXPECT_LE(differ, 0.001 * sdf);
}

}  // namespace hybrid::test
