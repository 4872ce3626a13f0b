// The interactive configuration (render scale 0.5, temporal reuse) against the reference: a still
// view converges to it, the history moves with the camera by the exact pixel offset, a
// disocclusion takes no history, and a moved node leaves no ghost.
#include <cmath>
#include <functional>
#include <numeric>

#include "render/render_fixture.h"

namespace hybrid::test {

namespace {

int maxDifference(const Rgba8Image& a, int ax, int ay, const Rgba8Image& b, int bx, int by) {
  int worst = 0;
  for (int c = 0; c < 3; ++c)
    worst = std::max(worst, std::abs(int(a.pixels[(size_t(ay) * a.width + ax) * 4 + c]) -
                                     int(b.pixels[(size_t(by) * b.width + bx) * 4 + c])));
  return worst;
}

// The red sphere's colour, not the grey and blue wall's.
bool isRed(const Rgba8Image& img, int x, int y) {
  const uint8_t* p = &img.pixels[(size_t(y) * img.width + x) * 4];
  return p[0] > p[2] + 40;
}

// A grey wall facing the camera with a pattern of dark and light tiles on it, a red sphere in
// front; lit head-on, without shadows, AO or reflections (their rays are not what is tested), and
// no reflection blur, so that a converged picture is the reference exactly.
const char* kWall = R"({
  "camera": {"position": [0, 0, 5], "target": [0, 0, 0], "fov_y_deg": 40, "near": 0.05, "far": 100},
  "lights": [{"type": "directional", "direction": [0.2, -0.3, -1], "intensity": 2}],
  "sdf": [
    {"shape": "box", "half_size": [6, 4, 0.1], "position": [0, 0, -0.1], "material": {"color": [0.5, 0.5, 0.5], "roughness": 1}},
    {"op": "repeat", "period": [0.5, 0.5, 0], "children": [
      {"shape": "box", "half_size": [0.12, 0.12, 0.02], "material": {"color": [0.05, 0.2, 0.6], "roughness": 1}}]},
    {"shape": "sphere", "radius": 0.15, "position": [0.1, 0.05, 4], "material": {"color": [0.9, 0.1, 0.1], "roughness": 1}}],
  "settings": {"shadow.enabled": false, "ao.mode": "off", "reflection.enabled": false, "reflection.blur": 0}})";

}  // namespace

class TemporalTest : public RenderTest {
 protected:
  // The interactive configuration; without the cone prepass, whose safe start changes where the
  // march stops within the hit epsilon (the reference's own tolerance): the picture converges to
  // the reference exactly.
  static Scene interactive(Scene s, bool cone = false) {
    s.settings.quality = "interactive";
    if (!cone) s.settings.conePrepass = "off";
    return s;
  }
  // Frames drawn one after another by one Frame, the output of the last.
  FrameOutputs draw(Frame& f, int frames) {
    for (int i = 0; i < frames; ++i) f.renderOnce();
    return f.readback();
  }
  // Something moved: `before` converged, then one frame of `after`, against the reference render of
  // `after`. The mean error (8-bit levels) over the pixels that `counted` picks in that reference,
  // and how many it picked.
  std::pair<double, int> firstFrameErrorAfterAMove(const Scene& before, const Scene& after, int W, int H,
                                                   const std::function<bool(const FrameOutputs&, int, int)>& counted) {
    auto f = frame(W, H);
    EXPECT_FALSE(f->setScene(before));
    draw(*f, 8);
    EXPECT_FALSE(f->setScene(after));
    FrameOutputs next = draw(*f, 1);
    Scene reference = after;
    reference.settings.quality = "reference";
    FrameOutputs expected = render(reference, W, H);
    int n = 0;
    double error = 0;
    for (int y = 3; y < H - 3; ++y)
      for (int x = 3; x < W - 3; ++x) {
        if (!counted(expected, x, y)) continue;
        ++n;
        for (int c = 0; c < 3; ++c) {
          size_t k = (size_t(y) * W + x) * 4 + c;
          error += std::abs(int(next.color.pixels[k]) - int(expected.color.pixels[k]));
        }
      }
    return {error / (3.0 * std::max(n, 1)), n};
  }
};

// A still camera: after one frame per phase the picture is the reference's; the first frame alone
// is not.
TEST_F(TemporalTest, StillCameraConvergesToTheReference) {
  const int W = 160, H = 96;
  Scene wall = parse(kWall);
  Rgba8Image reference = render(wall, W, H).color;
  auto f = frame(W, H);
  ASSERT_FALSE(f->setScene(interactive(wall)));
  Rgba8Image first = draw(*f, 1).color;
  Rgba8Image converged = draw(*f, 3).color;
  int worst = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) worst = std::max(worst, maxDifference(converged, x, y, reference, x, y));
  EXPECT_LE(worst, 1) << "a still view shades every pixel once in four frames";
  EXPECT_LT(psnr(first, reference), 40.0) << "one frame of a quarter of the pixels is not the reference";
  Rgba8Image later = draw(*f, 5).color;
  EXPECT_EQ(later.pixels, converged.pixels) << "and stays so";

  // The default scene in the whole configuration. (At 640x360 it is 40 dB from the reference; at
  // this size a pixel's footprint, and with it the hit epsilon, is four times larger.)
  Scene scene = load("content/scenes/default.json");
  Rgba8Image defaultReference = render(scene, W, H).color;
  auto g = frame(W, H);
  ASSERT_FALSE(g->setScene(interactive(scene, true)));
  EXPECT_GT(psnr(draw(*g, 4).color, defaultReference), 33.0);

  // A textured mesh: its samples travel divided by their albedo and less their emission, which
  // the output pixel's own put back (exactly, where a pixel is its own sample).
  Scene helmet = load("content/scenes/helmet.json");
  helmet.settings.conePrepass = "off";
  // (Not the mesh fields' light maps and reflection step cap either: their own tests measure them.)
  helmet.settings.meshLightMap = "off";
  helmet.settings.reflectionMeshSteps = helmet.settings.reflectionMaxSteps;
  Rgba8Image helmetReference = render(helmet, W, H).color;
  auto h = frame(W, H);
  ASSERT_FALSE(h->setScene(interactive(helmet)));
  EXPECT_GT(psnr(draw(*h, 4).color, helmetReference), 40.0);
}

// The camera moves right by what shifts the wall by exactly two pixels: what the history shows
// of the wall is the last picture two pixels to the right, and where the sphere (a metre from the
// camera, so it moves ten) uncovers the wall, the wall is shown, not the history's sphere.
TEST_F(TemporalTest, ReprojectionMovesTheHistoryByTheExactPixelOffset) {
  const int W = 160, H = 96;
  Scene a = parse(kWall);
  double tanHalf = std::tan(glm::radians(20.0)), distance = 5.0;
  double step = 2.0 * (2.0 * tanHalf * distance / H);  // two pixels at the wall
  Scene b = a;
  b.camera.position.x += step;
  b.camera.target.x += step;
  auto f = frame(W, H);
  ASSERT_FALSE(f->setScene(interactive(a)));
  FrameOutputs before = draw(*f, 8);
  f->setCamera(b.camera);
  FrameOutputs after = draw(*f, 1);
  FrameOutputs reference = render(b, W, H);

  // Over the wall away from the sphere and the tile edges: the history shifted by 2 matches.
  int compared = 0, matched[5] = {0, 0, 0, 0, 0};
  for (int y = 4; y < H - 4; ++y)
    for (int x = 4; x < W - 8; ++x) {
      bool wallBoth = true;
      for (int dx = -2; dx <= 4 && wallBoth; ++dx)
        for (int dy = -1; dy <= 1 && wallBoth; ++dy)
          wallBoth = std::abs(before.depth.at(x + dx, y + dy) - 5.0f) < 0.05f && std::abs(after.depth.at(x, y) - 5.0f) < 0.05f;
      if (!wallBoth || maxDifference(after.color, x, y, reference.color, x, y) > 2) continue;  // (sampled or not)
      ++compared;
      for (int s = 0; s <= 4; ++s) matched[s] += maxDifference(after.color, x, y, before.color, x + s, y) <= 2;
    }
  ASSERT_GT(compared, W * H / 4);
  EXPECT_GT(matched[2], compared * 97 / 100) << "the wall moved by two pixels";
  EXPECT_LT(matched[1], compared * 9 / 10);
  EXPECT_LT(matched[3], compared * 9 / 10);

  // Disoccluded: the wall now, two pixels clear of the sphere's outline, and the sphere where the
  // wall was two pixels to the right before.
  int uncovered = 0, sphere = 0;
  for (int y = 2; y < H - 2; ++y)
    for (int x = 2; x < W - 3; ++x) {
      bool wallNow = true;
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) wallNow &= reference.depth.at(x + dx, y + dy) > 4.9f;
      bool sphereBefore = before.depth.at(x + 2, y) < 4.0f;
      if (!wallNow || !sphereBefore) continue;
      ++uncovered;
      sphere += isRed(after.color, x, y);
    }
  ASSERT_GT(uncovered, 20);
  EXPECT_EQ(sphere, 0) << "of " << uncovered << " disoccluded pixels show the sphere: they take no history";
}

// A moving camera over a box against a gradient sky: every pixel of a tile that sees only the sky
// is the reference's sky exactly (the sky tiles take the sky along each ray), and the box, small
// and near the sky tiles, is all there (no tile that sees it was taken for sky).
TEST_F(TemporalTest, SkyTilesAreTheSkyAndMissNoSurface) {
  const int W = 192, H = 108;
  Scene a = parse(R"({"camera": {"position": [0, 1, 6], "target": [0, 1, 0], "fov_y_deg": 50, "near": 0.05, "far": 100},
    "lights": [{"type": "directional", "direction": [0.2, -0.8, -0.5], "intensity": 2}],
    "sky": {"zenith": [0.1, 0.3, 0.9], "horizon": [0.8, 0.85, 0.9], "ground": [0.3, 0.25, 0.2]},
    "sdf": [{"shape": "box", "half_size": [0.4, 0.4, 0.4], "position": [-0.8, 1.3, 0], "material": {"color": [0.9, 0.1, 0.1], "roughness": 1}}],
    "settings": {"shadow.enabled": false, "ao.mode": "off", "reflection.enabled": false}})");
  auto f = frame(W, H);
  ASSERT_FALSE(f->setScene(interactive(a)));
  draw(*f, 4);
  Scene b = a;
  for (int i = 1; i <= 3; ++i) {  // (the camera turns and moves each frame: the temporal pass reprojects)
    b.camera.position.x = 0.05 * i, b.camera.target.x = 0.12 * i;
    f->setCamera(b.camera);
    f->renderOnce();
  }
  FrameOutputs out = f->readback();
  FrameOutputs reference = render(b, W, H);
  int sky = 0, box = 0, boxShown = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      bool clear = true;  // nothing but sky within 24 pixels (beyond any tile that sees the box)
      for (int dy = -24; dy <= 24 && clear; dy += 2)
        for (int dx = -24; dx <= 24 && clear; dx += 2) {
          int u = std::clamp(x + dx, 0, W - 1), v = std::clamp(y + dy, 0, H - 1);
          clear = reference.layer.at(u, v) == 0.0f;
        }
      if (clear) {
        ++sky;
        EXPECT_LE(maxDifference(out.color, x, y, reference.color, x, y), 1) << "sky pixel (" << x << ", " << y << ")";
      }
      bool inside = x >= 2 && y >= 2 && x < W - 2 && y < H - 2;  // (the box's inside, two pixels from its outline)
      for (int dy = -2; dy <= 2 && inside; ++dy)
        for (int dx = -2; dx <= 2 && inside; ++dx) inside = reference.layer.at(x + dx, y + dy) == 2.0f;
      if (inside) ++box, boxShown += isRed(out.color, x, y);
    }
  EXPECT_GT(sky, W * H / 2);
  ASSERT_GT(box, 15);
  EXPECT_EQ(boxShown, box) << "the box drawn where the reference has it";
}

// The sphere moves away: the first frame after shows no sphere where it was (away from its new
// place), and after one frame per phase the picture is the reference's again.
TEST_F(TemporalTest, AMovedNodeLeavesNoGhost) {
  const int W = 160, H = 96;
  Scene a = parse(kWall);
  Scene b = a;
  b.sdf[2].position.x -= 0.35;
  auto f = frame(W, H);
  ASSERT_FALSE(f->setScene(interactive(a)));
  FrameOutputs before = draw(*f, 8);
  ASSERT_FALSE(f->setScene(interactive(b)));
  FrameOutputs next = draw(*f, 1);
  FrameOutputs reference = render(b, W, H);
  int vacated = 0, ghost = 0;
  for (int y = 1; y < H - 1; ++y)
    for (int x = 1; x < W - 1; ++x) {
      bool wasSphere = before.depth.at(x, y) < 4.0f, isWall = reference.depth.at(x, y) > 4.9f;
      bool interior = true;  // two pixels clear of the sphere's new and old outlines
      for (int dy = -2; dy <= 2 && interior; ++dy)
        for (int dx = -2; dx <= 2 && interior; ++dx) {
          int cx = std::clamp(x + dx, 0, W - 1), cy = std::clamp(y + dy, 0, H - 1);
          interior = (before.depth.at(cx, cy) < 4.0f) == wasSphere && (reference.depth.at(cx, cy) > 4.9f) == isWall;
        }
      if (!wasSphere || !isWall || !interior) continue;
      ++vacated;
      ghost += isRed(next.color, x, y);
    }
  ASSERT_GT(vacated, 100);
  EXPECT_EQ(ghost, 0) << "of " << vacated << " pixels the sphere left";
  Rgba8Image settled = draw(*f, 3).color;
  int worst = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) worst = std::max(worst, maxDifference(settled, x, y, reference.color, x, y));
  EXPECT_LE(worst, 1);
}

// A tiled panel (one top-level group) moves right by what shifts its tiles by exactly two pixels, the
// camera standing: through its own move, the history of each panel pixel is found where the panel
// was, so the first frame after the move shows the panel nearly as the reference does (what is
// left is at the tiles' edges, where the clamp to this frame's samples cuts a thin line). Through
// the camera alone (temporal.object_motion off) its history is the tile that stood there before,
// and edges two pixels wide show the wrong tile. (The temporal pass's tiles that see the panel are
// its moving ones; sorted with those where nothing moved, its error is the camera's alone.)
TEST_F(TemporalTest, AMovedNodeCarriesItsHistoryWithIt) {
  const int W = 160, H = 96;
  std::string tiles;
  for (int j = -3; j <= 3; ++j)
    for (int i = -4; i <= 4; ++i)
      tiles += std::string(tiles.empty() ? "" : ", ") + R"({"shape": "box", "half_size": [0.11, 0.11, 0.02], "position": [)" +
               std::to_string(0.25 * i) + ", " + std::to_string(0.25 * j) + R"(, 0.06], "material": {"color": )" +
               ((i + j) % 2 ? "[0.05, 0.2, 0.6]" : "[0.9, 0.8, 0.2]") + R"(, "roughness": 1}})";
  auto scene = [&](double x, bool motion) {
    Scene s = parse(R"({"camera": {"position": [0, 0, 5], "target": [0, 0, 0], "fov_y_deg": 40, "near": 0.05, "far": 100},
      "lights": [{"type": "directional", "direction": [0.2, -0.3, -1], "intensity": 2}],
      "sdf": [{"shape": "box", "half_size": [8, 6, 0.1], "position": [0, 0, -3], "material": {"color": [0.5, 0.5, 0.5], "roughness": 1}},
              {"op": "union", "children": [{"shape": "box", "half_size": [1.2, 0.9, 0.05], "material": {"color": [0.4, 0.4, 0.4], "roughness": 1}}, )" +
                    tiles + R"(]}],
      "settings": {"shadow.enabled": false, "ao.mode": "off", "reflection.enabled": false, "reflection.blur": 0}})");
    s.sdf[1].position.x = x;
    s.settings.objectMotion = motion;
    return interactive(s);
  };
  double step = 2.0 * (2.0 * std::tan(glm::radians(20.0)) * 4.92 / H);  // two pixels at the tiles' faces
  auto errorAfterTheMove = [&](bool motion) {
    auto [error, panel] = firstFrameErrorAfterAMove(scene(0, motion), scene(step, motion), W, H, [](const FrameOutputs& r, int x, int y) {
      bool inside = true;  // three pixels clear of the panel's outline
      for (int d = -3; d <= 3 && inside; ++d)
        inside = std::abs(r.depth.at(x + d, y) - 4.94f) < 0.05f && std::abs(r.depth.at(x, y + d) - 4.94f) < 0.05f;
      return inside;
    });
    EXPECT_GT(panel, W * H / 16);
    return error;
  };
  double carried = errorAfterTheMove(true), cameraOnly = errorAfterTheMove(false);
  std::printf("the panel's mean error (8-bit levels) in the first frame after its move: %.2f with its own motion, %.2f with the camera's alone\n",
              carried, cameraOnly);
  EXPECT_LT(carried, 0.5 * cameraOnly);
}

// The same for a mesh instance: a glTF box and a grille of SDF bars that shades it in stripes move
// right together by two pixels at the box's face. The face's lighting history (the stripes) is found
// where the face was through the instance's move; through the camera alone it is the stripes that
// lay there before.
TEST_F(TemporalTest, AMovedMeshCarriesItsHistoryWithIt) {
  const int W = 160, H = 96;
  const std::string box = sourcePath("../shared/assets/gltf/khronos-sample-models/Box/glTF-Embedded/Box.gltf");
  std::string bars;
  for (int i = -4; i <= 4; ++i)
    bars += std::string(bars.empty() ? "" : ", ") + R"({"shape": "box", "half_size": [0.04, 1.6, 0.04], "position": [)" +
            std::to_string(0.22 * i) + R"(, 0, 1.8], "material": {"color": [0.2, 0.2, 0.2], "roughness": 1}})";
  auto scene = [&](double x, bool motion) {
    Scene s = parse(R"({"camera": {"position": [0, 0, 5], "target": [0, 0, 0], "fov_y_deg": 40, "near": 0.05, "far": 100},
      "lights": [{"type": "directional", "direction": [0.45, 0, -1], "intensity": 2, "radius": 0.002}],
      "meshes": [{"file": ")" + box + R"(", "scale": 2}],
      "sdf": [{"op": "union", "children": [)" + bars + R"(]}],
      "settings": {"ao.mode": "off", "reflection.enabled": false, "reflection.blur": 0, "mesh.distance_fields": false}})");
    s.sdf[0].position.x = x;
    s.meshes[0].position.x = x;
    s.settings.objectMotion = motion;
    return interactive(s);
  };
  double step = 2.0 * (2.0 * std::tan(glm::radians(20.0)) * 4.0 / H);  // two pixels at the box's face
  auto errorAfterTheMove = [&](bool motion) {
    auto [error, face] = firstFrameErrorAfterAMove(scene(0, motion), scene(step, motion), W, H, [](const FrameOutputs& r, int x, int y) {
      bool inside = true;  // a pixel clear of the bars, three of the face's outline
      for (int d = -3; d <= 3 && inside; ++d) inside = r.layer.at(x + std::clamp(d, -1, 1), y) == 1.0f && r.layer.at(x, y + d) == 1.0f;
      return inside;
    });
    EXPECT_GT(face, 300);
    return error;
  };
  double carried = errorAfterTheMove(true), cameraOnly = errorAfterTheMove(false);
  std::printf("the box face's mean error (8-bit levels) in the first frame after its move: %.2f with its own motion, %.2f with the camera's alone\n",
              carried, cameraOnly);
  EXPECT_LT(carried, 0.5 * cameraOnly);
}

// The temporal pass's tiles: those that see a node that moved take its motion; the others, and
// every tile once nothing moves, are sorted where nothing moved (the variant without object
// motion), those with no mesh pixel apart (the variant that reads no mesh G-buffer). Every tile is
// in one list.
TEST_F(TemporalTest, TilesAreSortedByWhatMovedAndWhereMeshesAre) {
  const int W = 160, H = 96;
  const std::string box = sourcePath("../shared/assets/gltf/khronos-sample-models/Box/glTF-Embedded/Box.gltf");
  auto scene = [&](double x) {
    Scene s = parse(R"({"camera": {"position": [0, 0, 5], "target": [0, 0, 0], "fov_y_deg": 40, "near": 0.05, "far": 100},
      "lights": [{"type": "directional", "direction": [0.2, -0.3, -1], "intensity": 2}],
      "meshes": [{"file": ")" + box + R"(", "position": [1.3, 0, 0], "scale": 0.6}],
      "sdf": [{"shape": "box", "half_size": [8, 6, 0.1], "position": [0, 0, -1]},
              {"shape": "sphere", "radius": 0.3, "position": [-1.3, 0, 0]}],
      "settings": {"shadow.enabled": false, "ao.mode": "off", "reflection.enabled": false, "mesh.distance_fields": false}})");
    s.sdf[1].position.x = x;
    return interactive(s);
  };
  auto f = frame(W, H);
  ASSERT_FALSE(f->setScene(scene(-1.3)));
  draw(*f, 8);
  ASSERT_FALSE(f->setScene(scene(-1.2)));
  draw(*f, 1);
  auto list = [](const std::array<uint32_t, TEMPORAL_TILE_LISTS>& t, int bits) { return t[TILES_SURFACE + bits - 1]; };
  auto total = [](const std::array<uint32_t, TEMPORAL_TILE_LISTS>& t) { return std::accumulate(t.begin(), t.end(), 0u); };
  auto moved = f->temporalTiles();
  std::printf("temporal tiles after the move: %u sky; moved %u, with no mesh %u; still %u, with no mesh %u\n", moved[TILES_SKY - 1],
              list(moved, 0), list(moved, TILES_NO_MESH_BIT), list(moved, TILES_STILL_BIT), list(moved, TILES_STILL_BIT | TILES_NO_MESH_BIT));
  const uint32_t tiles = ((W / 2 + TEMPORAL_TILE) / TEMPORAL_TILE) * ((H / 2 + TEMPORAL_TILE) / TEMPORAL_TILE);
  EXPECT_EQ(total(moved), tiles);
  EXPECT_EQ(moved[TILES_SKY - 1], 0u) << "the wall fills the view";
  EXPECT_GT(list(moved, TILES_NO_MESH_BIT), 0u) << "the sphere's tiles";
  EXPECT_EQ(list(moved, 0), 0u) << "no mesh moved, and the sphere is away from the box";
  EXPECT_GT(list(moved, TILES_STILL_BIT), 0u) << "the box's tiles";
  EXPECT_GT(list(moved, TILES_STILL_BIT | TILES_NO_MESH_BIT), 4 * list(moved, TILES_NO_MESH_BIT)) << "the wall's";
  draw(*f, 1);  // nothing moved since
  auto still = f->temporalTiles();
  EXPECT_EQ(total(still), tiles);
  EXPECT_EQ(list(still, 0) + list(still, TILES_NO_MESH_BIT), 0u);
  EXPECT_EQ(list(still, TILES_STILL_BIT), list(moved, TILES_STILL_BIT)) << "the same tiles see the box";
}

// Below render scale 1 a blended mesh behind an SDF sphere stays hidden by it: the depth buffer
// the blended meshes test against gets the SDF layer from the temporal pass's geometry.
TEST_F(TemporalTest, BlendedMeshesBehindTheSdfLayerStayHidden) {
  const int W = 128, H = 96;
  Scene scene = parse(R"({
    "camera": {"position": [0, 0, 4], "target": [0, 0, 0], "fov_y_deg": 30},
    "sdf": [{"shape": "sphere", "radius": 0.3, "position": [0.1, 0, 1], "material": {"color": [0.1, 0.8, 0.2], "roughness": 1}}],
    "meshes": [{"file": ")" + sourcePath("tests/data/gltf/blend_quad.gltf") + R"(", "scale": 2}],
    "settings": {"shadow.enabled": false, "ao.mode": "off", "reflection.enabled": false, "reflection.blur": 0}})");
  FrameOutputs reference = render(scene, W, H);
  auto f = frame(W, H);
  ASSERT_FALSE(f->setScene(interactive(scene)));
  Rgba8Image converged = draw(*f, 4).color;
  int sphere = 0, tinted = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      if (reference.layer.at(x, y) != 2.0f || reference.depth.at(x, y) > 3.5f) continue;
      ++sphere;
      tinted += maxDifference(converged, x, y, reference.color, x, y) > 2;
    }
  ASSERT_GT(sphere, 200);
  EXPECT_EQ(tinted, 0) << "of " << sphere << " sphere pixels differ from the reference (the red glass over them?)";
}

}  // namespace hybrid::test

namespace hybrid::test {

// The cone prepass: the same surfaces (its start is free of them for every ray of its tile, so no
// hit off silhouettes is lost, and depths agree within the hit epsilon's footprint), in far fewer
// steps.
TEST_F(RenderTest, ConePrepassKeepsEveryHitInFewerSteps) {
  const int W = 160, H = 96;
  for (const char* path : {"content/scenes/default.json", "content/scenes/fractals.json", "content/scenes/domain.json"}) {
    Scene scene = load(path);
    FrameOutputs plain = render(scene, W, H);
    scene.settings.conePrepass = "on";
    FrameOutputs cone = render(scene, W, H);
    double footprint = 2.0 * std::tan(glm::radians(double(scene.camera.fovYDeg)) / 2) / H;
    int lost = 0, far = 0, hits = 0;
    double stepsPlain = 0, stepsCone = 0;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        stepsPlain += plain.steps.at(x, y), stepsCone += cone.steps.at(x, y);
        if (plain.layer.at(x, y) != 2.0f) continue;
        bool silhouette = false;  // (where a ray passes within the hit epsilon of an edge, the step pattern decides)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            int nx = std::clamp(x + dx, 0, W - 1), ny = std::clamp(y + dy, 0, H - 1);
            silhouette |= plain.layer.at(nx, ny) != 2.0f ||
                          std::abs(plain.depth.at(nx, ny) - plain.depth.at(x, y)) > 0.05f * plain.depth.at(x, y);
          }
        if (silhouette) continue;
        ++hits;
        if (cone.layer.at(x, y) != 2.0f) {
          ++lost;
          continue;
        }
        float a = plain.depth.at(x, y), b = cone.depth.at(x, y);
        far += std::abs(a - b) > 4.0 * scene.settings.sdfEpsilonScale * footprint * a;
      }
    EXPECT_EQ(lost, 0) << path;
    EXPECT_LT(far, hits / 100) << path << ": depths beyond the hit epsilon";
    EXPECT_LT(stepsCone, 0.8 * stepsPlain) << path;
  }
}

}  // namespace hybrid::test
