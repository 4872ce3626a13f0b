// Lighting behaviour a user sees: penumbrae without terraces, a light near a surface without dark
// rims, metals tinting their reflections.
#include "render/render_fixture.h"

namespace hybrid::test {

static float luminance(const Rgba8Image& img, int x, int y) {
  const uint8_t* p = &img.pixels[(size_t(y) * img.width + x) * 4];
  return 0.2126f * p[0] + 0.7152f * p[1] + 0.0722f * p[2];
}

// Looking straight down on a floor with a box's shadow edge: across the penumbra the brightness
// only rises (within 1/255 of noise) — no bands from the march's step pattern.
TEST_F(RenderTest, PenumbraIsMonotonic) {
  Scene scene = parse(R"({
    "camera": {"position": [0, 6, 0.001], "target": [0, 0, 0], "up": [0, 0, -1], "fov_y_deg": 40},
    "lights": [{"type": "directional", "direction": [1, -1, 0], "intensity": 3, "radius": 0.08}],
    "sky": {"zenith": [0, 0, 0], "horizon": [0, 0, 0], "ground": [0, 0, 0]},
    "sdf": [{"shape": "plane"}, {"shape": "box", "half_size": [0.5, 1.5, 3], "position": [-2.5, 1.5, 0]}],
    "settings": {"ao.mode": "off", "reflection.enabled": false, "lighting.ambient": 0}})");
  const int W = 160, H = 160;
  FrameOutputs out = render(scene, W, H);
  for (int y : {40, 80, 120}) {
    float previous = -1, darkest = 1e9f, brightest = -1;
    for (int x = W / 2 - 20; x < W - 4; ++x) {  // from inside the shadow out into the light
      float l = luminance(out.color, x, y);
      EXPECT_GE(l, previous - 1.0f) << "brightness falls at x=" << x << " y=" << y;
      previous = std::max(previous, l);
      darkest = std::min(darkest, l), brightest = std::max(brightest, l);
    }
    EXPECT_LT(darkest, 0.2f * brightest) << "the row must cross the shadow edge";
  }
}

// A point light a few centimetres above a floor: the floor's brightness falls off monotonically
// with distance from the light (the classic estimate darkens a ring round it).
TEST_F(RenderTest, LightNearASurfaceHasNoDarkRim) {
  Scene scene = parse(R"({
    "camera": {"position": [0, 4, 0.001], "target": [0, 0, 0], "up": [0, 0, -1], "fov_y_deg": 50},
    "lights": [{"type": "point", "position": [0, 0.05, 0], "intensity": 4, "radius": 0.02}],
    "sky": {"zenith": [0, 0, 0], "horizon": [0, 0, 0], "ground": [0, 0, 0]},
    "sdf": [{"shape": "plane", "material": {"roughness": 1}}],
    "settings": {"ao.mode": "off", "reflection.enabled": false, "lighting.ambient": 0}})");
  const int W = 128, H = 128;  // (a rough floor: a glossy one's Fresnel rise at grazing views is real)
  FrameOutputs out = render(scene, W, H);
  float previous = 1e9f;
  for (int x = W / 2 + 2; x < W - 16; ++x) {
    float l = luminance(out.color, x, H / 2);
    EXPECT_LE(l, previous + 1.0f) << "brightness rises again at x=" << x;
    previous = std::min(previous, l);
  }
  EXPECT_GT(luminance(out.color, W / 2 + 4, H / 2), 60.0f);
}

// A gold mirror reflects a white sky as gold; a white dielectric reflects it untinted.
TEST_F(RenderTest, MetalsTintTheirReflections) {
  auto centreColour = [&](const char* material) {
    Scene scene = parse(std::string(R"({
      "camera": {"position": [0, 0, 4], "target": [0, 0, 0], "fov_y_deg": 20},
      "lights": [],
      "sky": {"zenith": [1, 1, 1], "horizon": [1, 1, 1], "ground": [1, 1, 1]},
      "sdf": [{"shape": "sphere", "radius": 1, "material": )") + material + "}]}");
    FrameOutputs out = render(scene, 32, 32);
    const uint8_t* p = &out.color.pixels[(16 * 32 + 16) * 4];
    return glm::vec3(p[0], p[1], p[2]);
  };
  glm::vec3 gold = centreColour(R"({"color": [1, 0.7, 0.2], "metallic": 1, "roughness": 0})");
  glm::vec3 white = centreColour(R"({"color": [0.9, 0.9, 0.9], "metallic": 0, "roughness": 0})");
  EXPECT_GT(gold.r, gold.b + 60) << "gold reflection is tinted";
  EXPECT_NEAR(white.r, white.b, 3) << "dielectric reflection is not";
}


// reflection.max_roughness: a metal floor rougher than it takes the (black) sky along the mirror
// direction, not the red glowing wall its ray would meet; one smoother still reflects the wall.
TEST_F(RenderTest, ReflectionRaysStopAboveTheirRoughnessLimit) {
  auto redBelowCentre = [&](double roughness, double maxRoughness) {
    Scene scene = parse(R"({"camera": {"position": [0, 1, 3], "target": [0, 0, 0], "fov_y_deg": 40},
      "lights": [], "sky": {"zenith": [0, 0, 0], "horizon": [0, 0, 0], "ground": [0, 0, 0]},
      "sdf": [{"shape": "plane", "material": {"color": [1, 1, 1], "metallic": 1, "roughness": )" + std::to_string(roughness) + R"(}},
              {"shape": "box", "position": [0, 2, -4], "half_size": [6, 2, 0.2], "material": {"color": [0, 0, 0], "emissive": [4, 0, 0]}}],
      "settings": {"ao.mode": "off", "reflection.max_roughness": )" + std::to_string(maxRoughness) + "}}");
    FrameOutputs out = render(scene, 64, 64);
    return out.color.pixels[(size_t(56) * 64 + 32) * 4];  // (the floor, below the wall)
  };
  EXPECT_GT(redBelowCentre(0.6, 1.0), 60) << "the rough floor's ray meets the wall";
  EXPECT_LT(redBelowCentre(0.6, 0.5), 5) << "above the limit: the black sky, no ray";
  EXPECT_GT(redBelowCentre(0.4, 0.5), 60) << "below the limit: the ray";
}

// A glass ball (transmission 1, ior 1.5) 4 m from the camera, in front of a wall red on the left
// and green on the right: a ball lens inverts what is behind it, so left of its centre shows green,
// right of it red, while the same pixels without the ball (and a ball of transmission 0, white)
// show the wall behind or the ball's own colour.
TEST_F(RenderTest, AGlassBallRefractsAndInvertsWhatIsBehindIt) {
  auto sceneWith = [&](const std::string& ball) {
    return parse(R"({"camera": {"position": [0, 1, 4], "target": [0, 1, 0], "fov_y_deg": 40},
      "lights": [{"type": "directional", "direction": [0.3, -1, -0.5], "intensity": 3}],
      "sdf": [{"shape": "plane", "normal": [0, 1, 0], "offset": 0},
              {"shape": "box", "position": [-1, 1, -3], "half_size": [1, 1, 0.1], "material": {"color": [0.9, 0.1, 0.1]}},
              {"shape": "box", "position": [1, 1, -3], "half_size": [1, 1, 0.1], "material": {"color": [0.1, 0.8, 0.1]}})" +
                 ball + "]}");
  };
  const std::string glass = R"(, {"shape": "sphere", "position": [0, 1, 0], "radius": 0.6,
      "material": {"color": [0.95, 0.97, 1], "roughness": 0.03, "transmission": 1, "ior": 1.5}})";
  const int w = 128, h = 96;
  auto at = [&](const FrameOutputs& out, int x, int y) {
    const float* p = &out.linear.pixels[(size_t(y) * w + x) * 3];
    return glm::vec3(p[0], p[1], p[2]);
  };
  FrameOutputs ball = render(sceneWith(glass), w, h);
  FrameOutputs none = render(sceneWith(""), w, h);
  std::string opaque = glass;
  opaque.replace(opaque.find("\"transmission\": 1"), 17, "\"transmission\": 0");
  FrameOutputs white = render(sceneWith(opaque), w, h);
  // The ball is about 20 pixels in radius around the centre (64, 48).
  for (int dx : {6, 10}) {
    glm::vec3 left = at(ball, 64 - dx, 48), right = at(ball, 64 + dx, 48);
    EXPECT_GT(left.g, 2 * left.r) << "left of the centre, through the ball: green (" << dx << " px)";
    EXPECT_GT(right.r, 2 * right.g) << "right of the centre, through the ball: red (" << dx << " px)";
    glm::vec3 behind = at(none, 64 - dx, 48);
    EXPECT_GT(behind.r, 2 * behind.g) << "without the ball, the wall there is red";
    glm::vec3 w0 = at(white, 64 - dx, 48);
    EXPECT_LT(std::fabs(w0.r - w0.g), 0.2f * w0.g) << "an opaque ball shows its own white";
  }
  EXPECT_EQ(ball.layer.pixels[48 * w + 64], 2.0f);  // the ball is the surface there (glass is a surface)
}

// Light passes through glass: the floor in an opaque ball's shadow is dark; in the same ball's
// shadow made of glass it takes the light that Fresnel lets through (most of it; dark toward the
// rim, where the light grazes the ball). Floor pixels only (those where the floor is the surface
// in both images).
TEST_F(RenderTest, AGlassBallsShadowLetsTheLightThrough) {
  auto sceneWith = [&](const char* transmission) {
    return parse(std::string(R"({"camera": {"position": [0, 2.5, 2.5], "target": [0, 0, 0], "fov_y_deg": 45},
      "lights": [{"type": "directional", "direction": [0.5, -1, 0.3], "intensity": 3, "radius": 0.01}],
      "sdf": [{"shape": "plane", "material": {"color": [0.8, 0.8, 0.8], "roughness": 0.7}},
              {"shape": "sphere", "position": [0, 0.5, 0], "radius": 0.4,
               "material": {"color": [0.95, 0.97, 1], "roughness": 0.03, "ior": 1.5, "transmission": )") + transmission + "}}]}");
  };
  const int w = 160, h = 120;
  FrameOutputs glass = render(sceneWith("1"), w, h), opaque = render(sceneWith("0"), w, h);
  Scene bare = sceneWith("0");
  bare.sdf.pop_back();
  FrameOutputs floor = render(bare, w, h);
  int shadowed = 0;
  double lit = 0, glassLit = 0, opaqueLit = 0;
  for (size_t i = 0; i < floor.depth.pixels.size(); ++i) {
    bool floorInBoth = std::fabs(glass.depth.pixels[i] - floor.depth.pixels[i]) < 1e-4f * floor.depth.pixels[i] &&
                       std::fabs(opaque.depth.pixels[i] - floor.depth.pixels[i]) < 1e-4f * floor.depth.pixels[i];
    double f = floor.linear.pixels[3 * i + 1], o = opaque.linear.pixels[3 * i + 1], g = glass.linear.pixels[3 * i + 1];
    if (!floorInBoth || o > 0.3 * f) continue;  // (the opaque ball's shadow)
    ++shadowed, lit += f, glassLit += g, opaqueLit += o;
  }
  ASSERT_GT(shadowed, 300) << "the ball's shadow is in view";
  EXPECT_LT(opaqueLit, 0.3 * lit);
  EXPECT_GT(glassLit, 0.6 * lit) << "most of the light passes the glass";
  EXPECT_LT(glassLit, 0.97 * lit) << "Fresnel keeps some of it: the rim is dark";
}

}  // namespace hybrid::test

namespace hybrid::test {
// Alpha mode BLEND: a half-transparent red glTF quad in front of a white SDF sphere. Where they
// overlap both show (red over white); the quad alone is red over the dark sky; the layer AOV
// keeps what is behind the glass.
TEST_F(RenderTest, BlendedMeshesComposeOverTheScene) {
  Scene scene = parse(std::string(R"({"camera": {"position": [0, 0, 3], "target": [0, 0, 0], "fov_y_deg": 30},
    "lights": [{"type": "directional", "direction": [0, 0, -1], "intensity": 2}],
    "sky": {"zenith": [0.1, 0.1, 0.1], "horizon": [0.1, 0.1, 0.1], "ground": [0.1, 0.1, 0.1]},
    "sdf": [{"shape": "sphere", "radius": 0.5, "position": [0, 0, -1], "material": {"color": [0.9, 0.9, 0.9]}}],
    "meshes": [{"file": ")") + sourcePath("tests/data/gltf/blend_quad.gltf") + R"(", "position": [0.25, 0, 0]}]})");
  FrameOutputs out = render(scene, 128, 128);
  auto rgb = [&](int x, int y) {
    const uint8_t* p = &out.color.pixels[(size_t(y) * 128 + x) * 4];
    return glm::ivec3(p[0], p[1], p[2]);
  };
  glm::ivec3 overlap = rgb(70, 64), glassOnly = rgb(110, 64), sphereOnly = rgb(39, 64);
  EXPECT_GT(overlap.r, overlap.g + 30) << "red glass over the sphere";
  EXPECT_GT(overlap.g, glassOnly.g + 30) << "the sphere shows through";
  EXPECT_GT(glassOnly.r, glassOnly.g + 60);
  EXPECT_NEAR(sphereOnly.r, sphereOnly.g, 4) << "no glass there";
  EXPECT_EQ(out.layer.at(70, 64), 2.0f);  // the SDF sphere behind the glass
}
// The lighting's tiles (lighting.tiles): a tile whose rays cannot reach a mesh's field draws with
// a shader that has no fields, one with no pixel smooth enough to march a reflection ray with one
// that marches none, one whose rays reach one crate's field with a shader that reads that one
// field alone, and the image is the one the full shader draws at every pixel. The scene has each
// kind of ray that can reach a crate: its shadow on the floor toward a sun and a point light, a
// gold ball that reflects it, AO beside it; much of the floor is far from both crates and too rough
// to reflect. (A crate's shadow and reflection are there: without the fields the image differs. A
// one-field shader reading the first crate's field wherever it is drawn differs on 389 channels.)
// The resolve too: its tiles with no pixel that marched a reflection ray are drawn with no taps.
// With light maps and one crate, a tile with no crate's pixel and no reflection ray takes the maps
// alone; the crate's own tiles take a step of its field first. (A crate is a box: that step changes
// none of its pixels here, so the count is what fails when the maps alone are drawn on its tiles.)
TEST_F(RenderTest, LightingTilesDrawTheImageOfTheFullShader) {
  std::string json = R"({
    "camera": {"position": [0, 9, 6], "target": [0, 0, 0], "fov_y_deg": 50},
    "lights": [{"type": "directional", "direction": [-0.6, -0.7, -0.3], "intensity": 3, "radius": 0.03},
               {"type": "point", "position": [3, 2.5, 3], "intensity": 6, "radius": 0.1}],
    "sdf": [{"shape": "plane", "material": {"roughness": 0.8}},
            {"shape": "sphere", "radius": 0.4, "position": [1.3, 0.4, 0.2],
             "material": {"color": [1, 0.8, 0.4], "metallic": 1, "roughness": 0.1}}],
    "meshes": [{"file": ")" + sourcePath("content/game/crate.gltf") + R"(", "position": [0, 0.4, 0], "scale": 0.8}SECOND],
    "settings": {"quality": "reference", "ao.mode": "normal", "reflection.max_roughness": 0.5, SETTINGS}})";
  const std::string second = R"(, {"file": ")" + sourcePath("content/game/crate.gltf") + R"(", "position": [-2.2, 0.3, 2.2], "scale": 0.6})";
  bool oneCrate = false;
  auto with = [&](const std::string& settings) {
    std::string text = json;
    text.replace(text.find("SECOND"), 6, oneCrate ? "" : second);
    text.replace(text.find("SETTINGS"), 8, settings);
    return parse(text);
  };
  const int W = 192, H = 128;
  // Marched fields (the reference's), then the interactive configuration's light maps, then those
  // with the first crate alone: there a tile with no crate's pixel and no reflection ray takes the
  // maps alone (LIGHTING_VARIANT_MAPS_ONLY; not split where the tiles split by one mesh).
  for (int config = 0; config < 3; ++config) {
    const std::string maps = config == 0 ? R"("mesh.light_map": "off")" : R"("mesh.light_map": "on")";
    oneCrate = config == 2;
    SCOPED_TRACE(maps + (oneCrate ? ", one crate" : ""));
    auto f = frame(W, H);
    ASSERT_FALSE(f->setScene(with(R"("lighting.tiles": true, )" + maps), true));
    f->renderOnce();
    FrameOutputs tiled = f->readback();
    auto tiles = f->lightingTiles();
    auto countOf = [&](int has, int lacks) {
      uint32_t n = 0;
      for (int v = 0; v < LIGHTING_VARIANTS; ++v) n += (v & has) == has && !(v & lacks) ? tiles[v] : 0;
      return n;
    };
    const int FIELDS = LIGHTING_VARIANT_FIELDS, REFLECTIONS = LIGHTING_VARIANT_REFLECTIONS;
    uint32_t oneMesh = countOf(FIELDS | LIGHTING_VARIANT_ONE_MESH, 0), fields = countOf(FIELDS, 0);
    uint32_t mapsOnly = countOf(FIELDS | LIGHTING_VARIANT_MAPS_ONLY, 0);
    if (!oneCrate) {
      EXPECT_GT(oneMesh, 0u) << "the crates are apart: most tiles' rays reach one of them";
    }
    EXPECT_GT(countOf(REFLECTIONS, 0), 0u) << "the gold ball";
    EXPECT_GT(countOf(0, FIELDS | REFLECTIONS), (fields + countOf(REFLECTIONS, FIELDS)) / 2) << "much of the floor needs neither";
    if (oneCrate) {
      EXPECT_GT(mapsOnly, 0u) << "the floor in the crate's shadows";
      EXPECT_LT(mapsOnly, countOf(FIELDS, REFLECTIONS)) << "the crate's own tiles march a step of its field";
    } else {
      EXPECT_EQ(mapsOnly, 0u) << (config == 0 ? "no light maps" : "split by one mesh");
    }
    // The resolve's tiles: the gold ball's blur its marched reflections; the rough floor's march none,
    // and are drawn with no taps.
    auto resolveTiles = f->resolveTiles();
    EXPECT_GT(resolveTiles[0], 0u) << "the gold ball";
    EXPECT_GT(resolveTiles[1], 2 * resolveTiles[0]) << "much of the floor blurs no reflection";
    EXPECT_EQ(resolveTiles[0] + resolveTiles[1], uint32_t(((W + LIGHTING_TILE - 1) / LIGHTING_TILE) * ((H + LIGHTING_TILE - 1) / LIGHTING_TILE)));
    FrameOutputs everywhere = render(with(R"("lighting.tiles": false, )" + maps), W, H);
    FrameOutputs none = render(with(R"("mesh.distance_fields": false)"), W, H);
    ASSERT_EQ(tiled.color.pixels.size(), everywhere.color.pixels.size());
    int differ = 0, fromFields = 0;
    for (size_t i = 0; i < tiled.color.pixels.size(); ++i) {
      differ += std::abs(int(tiled.color.pixels[i]) - int(everywhere.color.pixels[i])) > 1;
      fromFields += std::abs(int(everywhere.color.pixels[i]) - int(none.color.pixels[i])) > 8;
    }
    EXPECT_EQ(differ, 0) << "channels differing by more than one level";
    EXPECT_GT(fromFields, 200) << "the crate's shadows and reflection must be in the image";
  }
}

// The meshes' light maps (mesh.light_map) give the shadows the march gives: a crate on a floor
// under a sun and a point light, its shadows on the floor (from its maps; its own pixels march its
// field), with the maps and with the march. A still frame builds no map again; a turning sun
// builds none while it turns (the march draws its shadows meanwhile), then its own map again (one of
// the two) once it holds still, and the shadow follows it (a stale map would leave it where it was).
TEST_F(RenderTest, MeshLightMapsCastTheShadowsOfTheMarch) {
  std::string json = R"({
    "camera": {"position": [0.5, 2.2, 2.6], "target": [-0.3, 0.2, 0], "fov_y_deg": 50},
    "lights": [{"type": "directional", "direction": [SUN], "intensity": 3, "radius": 0.03},
               {"type": "point", "position": [2.5, 2.5, 2], "intensity": 8, "radius": 0.1}],
    "sdf": [{"shape": "plane", "material": {"roughness": 0.8}}],
    "meshes": [{"file": ")" + sourcePath("content/game/crate.gltf") + R"(", "position": [0, 0.4, 0], "scale": 0.8,
                "rotation_deg": [0, 30, 0]}],
    "settings": {"quality": "reference", "ao.mode": "off", "reflection.enabled": false, SETTINGS}})";
  auto with = [&](const char* sun, const std::string& settings) {
    std::string text = json;
    text.replace(text.find("SUN"), 3, sun);
    text.replace(text.find("SETTINGS"), 8, settings);
    return parse(text);
  };
  const int W = 192, H = 128;
  // Where the march's image is darker than the image without the crate's field: its shadows. Of
  // those, how many the maps' image darkens too, and how far the two images are apart.
  auto compare = [&](const FrameOutputs& withMaps, const char* sun) {
    const Rgba8Image& maps = withMaps.color;
    Rgba8Image march = render(with(sun, R"("mesh.light_map": "off")"), W, H).color;
    int ownPixels = 0, ownDiffer = 0;  // (the crate's own pixels march its field)
    for (size_t i = 0; i < withMaps.layer.pixels.size(); ++i)
      if (withMaps.layer.pixels[i] == 1.0f) {
        ++ownPixels;
        for (int c = 0; c < 3; ++c) ownDiffer += std::abs(int(maps.pixels[4 * i + c]) - int(march.pixels[4 * i + c])) > 1;
      }
    EXPECT_GT(ownPixels, 1000);
    EXPECT_EQ(ownDiffer, 0) << "the crate's own pixels are the march's";
    Rgba8Image none = render(with(sun, R"("mesh.distance_fields": false)"), W, H).color;
    int shadowed = 0, alsoShadowed = 0;
    for (size_t i = 0; i < march.pixels.size(); i += 4) {
      bool inShadow = int(none.pixels[i + 1]) - int(march.pixels[i + 1]) > 12;
      shadowed += inShadow;
      alsoShadowed += inShadow && int(none.pixels[i + 1]) - int(maps.pixels[i + 1]) > 6;
    }
    EXPECT_GT(shadowed, 400) << "the crate's shadows must be in the image";
    EXPECT_GT(alsoShadowed, 0.9 * shadowed) << "the maps' shadows where the march's are";
    EXPECT_GT(psnr(maps, march), 35.0);
  };
  const char* sun = "-0.6, -0.7, -0.3";
  auto f = frame(W, H);
  ASSERT_FALSE(f->setScene(with(sun, R"("mesh.light_map": "on")")));
  f->renderOnce();
  EXPECT_EQ(f->meshLightMapsBuilt(), 2) << "one instance, two lights";
  compare(f->readback(), sun);
  f->renderOnce();
  EXPECT_EQ(f->meshLightMapsBuilt(), 2) << "a still frame builds none";

  // The sun turning: frames in which it moved since the last build none (a drag would build a map
  // every frame); the crate's shadow rays march its field meanwhile, so they are the march's image.
  const char* turning[] = {"0.2, -0.7, -0.3", "0.4, -0.7, -0.3", "0.6, -0.7, -0.3"};
  for (const char* sunNow : turning) {
    ASSERT_FALSE(f->setScene(with(sunNow, R"("mesh.light_map": "on")")));
    f->renderOnce();
    EXPECT_EQ(f->meshLightMapsBuilt(), 2) << "no map built while its light moves";
    EXPECT_GT(psnr(f->readback().color, render(with(sunNow, R"("mesh.light_map": "off")"), W, H).color), 60.0)
        << "a moving light's shadows are marched";
  }
  // Held still for a frame: the sun's map again, not the point light's.
  f->renderOnce();
  EXPECT_EQ(f->meshLightMapsBuilt(), 3) << "the sun's map again, not the point light's";
  compare(f->readback(), turning[2]);
}

// A mesh's self-shadows are finer than its light maps' lattice (creases, thin parts a voxel
// wide): its own pixels march the first steps of its field, the rest of the way from its map. The
// helmet has such shadows (its floor takes its shadow from the maps alone). Without those steps
// the image is 42.4 dB from the march's; with them 47.5 (at this commit).
TEST_F(RenderTest, AMeshsOwnPixelsMarchItsNearFieldWithTheLightMaps) {
  Scene helmet = load("content/scenes/helmet.json");
  helmet.settings.quality = "reference";
  const int W = 192, H = 108;
  Scene withMaps = helmet, without = helmet;
  withMaps.settings.meshLightMap = "on";
  without.settings.meshLightMap = "off";
  FrameOutputs maps = render(withMaps, W, H), march = render(without, W, H);
  int own = 0;
  for (float layer : maps.layer.pixels) own += layer == 1.0f;
  EXPECT_GT(own, 2000) << "the helmet in view";
  EXPECT_GT(psnr(maps.color, march.color), 45.0);
}

// Light maps within their budget: four crates with fields of 96 voxels and two lights would take
// 9.3 M lattice points at a voxel apart, more than the maps' 64 MiB hold; every lattice is then
// two voxels apart (an eighth of the points), and the shadows are still the march's.
TEST_F(RenderTest, ManyMeshesLightMapsStayWithinTheirBudget) {
  std::string crates;
  for (int k = 0; k < 4; ++k)
    crates += std::string(k ? "," : "") + R"({"file": ")" + sourcePath("content/game/crate.gltf") +
              R"(", "position": [)" + std::to_string(-1.8 + 1.2 * k) + R"(, 0.4, 0], "scale": 0.8})";
  std::string json = R"({
    "camera": {"position": [0, 3, 4.5], "target": [0, 0.2, 0], "fov_y_deg": 50},
    "lights": [{"type": "directional", "direction": [-0.6, -0.7, -0.3], "intensity": 3, "radius": 0.03},
               {"type": "point", "position": [2.5, 2.5, 2], "intensity": 8, "radius": 0.1}],
    "sdf": [{"shape": "plane", "material": {"roughness": 0.8}}],
    "meshes": [)" + crates + R"(],
    "settings": {"quality": "reference", "ao.mode": "off", "reflection.enabled": false, "mesh.field_resolution": 96,
                 "mesh.light_map": "MAPS"}})";
  auto with = [&](const char* maps) {
    std::string text = json;
    text.replace(text.find("MAPS"), 4, maps);
    return parse(text);
  };
  const int W = 160, H = 96;
  auto f = frame(W, H);
  ASSERT_FALSE(f->setScene(with("on")));
  f->renderOnce();
  EXPECT_EQ(f->meshLightMapsBuilt(), 8) << "four instances, two lights";
  EXPECT_LE(f->meshLightMapBytes(), size_t(64) << 20);
  EXPECT_GT(f->meshLightMapBytes(), size_t(4) << 20) << "(and not far below it)";
  EXPECT_GT(psnr(f->readback().color, render(with("off"), W, H).color), 35.0);
}

}  // namespace hybrid::test
