// The marble game's physics and rules against the world's distance field (no GPU).
#include <gtest/gtest.h>

#include <cmath>

#include "compile/sdf_codegen.h"
#include "compile/sdf_program.h"
#include "game/game.h"
#include "scene/camera.h"
#include "scene/scene_json.h"

using namespace hybrid;

namespace {

const std::string kBox = std::string(HYBRID_SOURCE_DIR) + "/../shared/assets/gltf/khronos-sample-models/Box/glTF-Embedded/Box.gltf";

Scene sceneOf(const std::string& json) {
  auto s = parseScene(json, "game-test.json");
  EXPECT_TRUE(s) << s.error().message();
  return s ? *s : Scene{};
}

std::unique_ptr<Game> gameOf(const std::string& json) {
  auto g = Game::create(sceneOf(json));
  EXPECT_TRUE(g) << g.error().message();
  return g ? std::move(*g) : nullptr;
}

KeyInput holding(std::initializer_list<const char*> keys) {
  KeyInput k;
  for (const char* key : keys) k.down.insert(key);
  return k;
}

// A floor at y = 0; the marble (radius 0.25) starts on it; the goal far away along -z.
const char* kFloor = R"({"sdf": [{"shape": "plane", "normal": [0, 1, 0], "offset": 0}%s],
  "game": {"marble": {"position": [0, 0.25, 0], "radius": 0.25}, "goal": {"position": [0, 0, -100], "radius": 1},
           "fall_y": -5}})";

std::string floorWith(const std::string& extra) {
  char buf[2048];
  std::snprintf(buf, sizeof buf, kFloor, extra.c_str());
  return buf;
}

}  // namespace

TEST(Game, RollingForwardMovesAwayFromTheCameraAndStaysOnTheFloor) {
  auto game = gameOf(floorWith(""));
  ASSERT_TRUE(game);
  Camera c0 = game->camera();
  glm::dvec3 away = glm::normalize(glm::dvec3(c0.target.x - c0.position.x, 0, c0.target.z - c0.position.z));
  glm::dvec3 start = game->marble().position;
  const double dt = 1.0 / 60;
  double worstHeight = 0;
  for (int i = 0; i < 120; ++i) {  // W held for two seconds
    game->update(holding({"W"}), dt);
    worstHeight = std::max(worstHeight, std::fabs(game->marble().position.y - 0.25) / 0.25);
  }
  glm::dvec3 moved = game->marble().position - start;
  EXPECT_GT(glm::dot(moved, away), 3.0) << "rolled " << glm::length(moved) << " m";
  EXPECT_LT(glm::length(moved - away * glm::dot(moved, away)), 0.01);  // straight ahead
  EXPECT_LT(worstHeight, 0.01) << "height off the radius by " << worstHeight * 100 << " %";
  EXPECT_TRUE(game->marble().grounded);
  EXPECT_EQ(game->state(), GameState::playing);
}

TEST(Game, LeftAndRightAreTheCamerasAndTheCameraFollows) {
  auto game = gameOf(floorWith(""));
  Camera c0 = game->camera();
  glm::dvec3 forward = glm::normalize(glm::dvec3(c0.target - c0.position) * glm::dvec3(1, 0, 1));
  glm::dvec3 right = glm::cross(forward, glm::dvec3(0, 1, 0));
  for (int i = 0; i < 60; ++i) game->update(holding({"D"}), 1.0 / 60);
  EXPECT_GT(glm::dot(game->marble().position, right), 1.0);
  for (int i = 0; i < 120; ++i) game->update({}, 1.0 / 60);
  Camera c1 = game->camera();  // it follows: the marble stays ahead of it
  EXPECT_LT(glm::length(glm::dvec3(c1.target) - game->marble().position), 0.5);
}

// Once the marble rests the camera comes to stand, exactly, within two seconds: the frame then
// reuses a still history (and splat mode's points) instead of taking every frame for a move. (The
// ease alone stopped changing the camera's doubles after 316 frames; with the snap, 91.) The marble
// is driven against a wall and let go there.
TEST(Game, TheCameraStandsOnceTheMarbleRests) {
  auto game = gameOf(floorWith(R"(, {"shape": "box", "position": [0, 1, -3.1], "half_size": [5, 1, 0.1]})"));
  ASSERT_TRUE(game);
  for (int i = 0; i < 180; ++i) game->update(holding({"W"}), 1.0 / 60);
  int standing = -1;
  Camera last = game->camera();
  for (int i = 0; i < 600 && standing < 0; ++i) {  // ten seconds
    game->update({}, 1.0 / 60);
    Camera now = game->camera();
    if (sameCamera(now, last) && glm::length(game->marble().velocity) == 0.0) standing = i;
    last = now;
  }
  std::printf("the camera stands after %d frames\n", standing);
  EXPECT_GE(standing, 0);
  EXPECT_LT(standing, 120);
}

// A wall across the way at z = -3 (an SDF box 0.2 m thick), or a glTF box there: driven into it at
// full push from 1/120 to 1/5 s a frame, the marble stops at it and never passes.
static void expectWallStops(const std::string& json, double wallFront, const char* what) {
  for (double dt : {1.0 / 120, 1.0 / 60, 1.0 / 30, 1.0 / 10, 1.0 / 5}) {
    auto game = gameOf(json);
    ASSERT_TRUE(game);
    double nearest = 1e30, closest = 1e30;
    int frames = int(std::ceil(6.0 / dt));
    for (int i = 0; i < frames; ++i) {
      game->update(holding({"W"}), dt);
      nearest = std::min(nearest, game->marble().position.z);
      closest = std::min(closest, game->marbleBody().closestApproach());
    }
    // Stopped at the wall: resting against its face, never beyond it.
    EXPECT_GT(nearest, wallFront + 0.25 * 0.97) << what << " at dt " << dt;
    EXPECT_NEAR(game->marble().position.z, wallFront + 0.25, 0.02) << what << " at dt " << dt;
    EXPECT_GT(closest, 0.7) << what << " at dt " << dt << ": the centre came within " << closest << " radii";
  }
}

TEST(Game, AnSdfWallStopsTheMarbleAtAnyFrameTime) {
  expectWallStops(floorWith(R"(, {"shape": "box", "position": [0, 1, -3.1], "half_size": [5, 1, 0.1]})"), -3.0, "SDF wall");
}

TEST(Game, AGltfWallStopsTheMarbleAtAnyFrameTime) {
  // Box.gltf is the unit cube: scaled 2, its face towards the marble at z = -3.
  std::string json = floorWith("");
  json.insert(json.find("}],") + 3, R"( "meshes": [{"file": ")" + kBox + R"(", "position": [0, 1, -4], "scale": 2}],)");
  expectWallStops(json, -3.0, "glTF wall");
}

TEST(Game, AThinWallIsNotTunnelledThroughAtSpeed) {
  // 2 cm thick, met at 25 m/s with 0.2 s frames (5 m a frame).
  auto game = gameOf(floorWith(R"(, {"shape": "box", "position": [0, 1, -6], "half_size": [5, 1, 0.01]})"));
  game->marbleBody().state().velocity = glm::dvec3(0, 0, -25);
  for (int i = 0; i < 10; ++i) {
    game->update({}, 0.2);
    EXPECT_GT(game->marble().position.z, -6 + 0.01 + 0.25 * 0.97) << "frame " << i;
  }
  EXPECT_GT(game->marble().velocity.z, 0.0);  // it bounced back
}

TEST(Game, JumpingOnlyFromTheGround) {
  auto game = gameOf(floorWith(""));
  game->update({}, 1.0 / 60);
  KeyInput jump;
  jump.pressed.insert("SPACE");
  game->update(jump, 1.0 / 60);
  double peak = 0;
  for (int i = 0; i < 20; ++i) {
    game->update(i == 10 ? jump : KeyInput{}, 1.0 / 60);  // a second press in the air does nothing
    peak = std::max(peak, game->marble().position.y);
  }
  EXPECT_GT(peak, 0.25 + 0.8);
  EXPECT_LT(peak, 0.25 + 1.3);
  for (int i = 0; i < 120; ++i) game->update({}, 1.0 / 60);
  EXPECT_NEAR(game->marble().position.y, 0.25, 0.0025);  // back on the floor, at rest
}

TEST(Game, FallingRespawnsAtTheLastCheckpointAndTheGoalWins) {
  // A floor from z = 1 to z = -6 over nothing; a checkpoint at z = -2, the goal at z = -5.
  auto game = gameOf(R"({"sdf": [{"shape": "box", "position": [0, -0.5, -2.5], "half_size": [1, 0.5, 3.5]}],
    "game": {"marble": {"position": [0, 0.25, 0], "radius": 0.25}, "checkpoints": [{"position": [0, 0.25, -2], "radius": 0.6}],
             "goal": {"position": [0, 0.25, -5], "radius": 0.5}, "fall_y": -3}})");
  ASSERT_TRUE(game);
  int frame = 0;
  for (; frame < 600 && game->checkpointsPassed() == 0; ++frame) game->update(holding({"W"}), 1.0 / 60);
  EXPECT_EQ(game->checkpointsPassed(), 1);
  for (; frame < 900 && game->state() == GameState::playing; ++frame) game->update(holding({"D"}), 1.0 / 60);
  ASSERT_EQ(game->state(), GameState::fell) << "rolled off the side";
  for (int i = 0; i < 70; ++i) game->update({}, 1.0 / 60);
  EXPECT_EQ(game->state(), GameState::playing);
  EXPECT_LT(glm::length(game->marble().position - glm::dvec3(0, 0.25, -2)), 0.05);
  for (; frame < 2000 && game->state() == GameState::playing; ++frame) game->update(holding({"W"}), 1.0 / 60);
  EXPECT_EQ(game->state(), GameState::won);
  double t = game->time();
  for (int i = 0; i < 180; ++i) game->update(holding({"W"}), 1.0 / 60);
  EXPECT_EQ(game->time(), t);  // the timer stopped
  // The marble comes to rest at the goal, on the floor (it ends a metre past the goal's centre).
  EXPECT_NEAR(game->marble().position.y, 0.25, 0.01);
  EXPECT_LT(glm::length(game->marble().velocity), 0.01);
  EXPECT_EQ(game->state(), GameState::won);
  KeyInput r;
  r.pressed.insert("R");
  game->update(r, 1.0 / 60);
  EXPECT_EQ(game->state(), GameState::playing);
  EXPECT_LT(game->time(), 0.02);
  EXPECT_EQ(game->checkpointsPassed(), 0);
}

TEST(Game, AMovingPlatformCarriesTheMarble) {
  // A platform sliding 2 m along x and back every 4 s (from rest); the marble rests on it.
  auto game = gameOf(R"({"sdf": [{"shape": "box", "position": [0, -0.1, 0], "half_size": [1.5, 0.1, 1.5],
                                  "animate": {"offset": [2, 0, 0], "period_s": 4}}],
    "game": {"marble": {"position": [0, 0.25, 0], "radius": 0.25}, "goal": {"position": [0, 0, -100], "radius": 1}}})");
  ASSERT_TRUE(game);
  for (int i = 0; i < 120; ++i) game->update({}, 1.0 / 60);  // two seconds: the platform is at x = 2
  EXPECT_NEAR(game->marble().position.x, 2.0, 0.1);
  EXPECT_NEAR(game->marble().position.y, 0.25, 0.01);
  EXPECT_EQ(game->state(), GameState::playing);
  Scene drawn = game->drawnScene();
  EXPECT_NEAR(drawn.sdf[0].position.x, 2.0, 1e-6);  // drawn where it collides
}

TEST(Game, AMovingPlatformInsideAGroupCarriesTheMarble) {
  // The same platform, a union's child (beside a still pillar) under a turned and moved group: the
  // chain of transforms down to the nearest node moves the marble.
  auto game = gameOf(R"({"sdf": [{"op": "union", "position": [1, 0, 0], "rotation_deg": [0, 90, 0], "children": [
      {"shape": "box", "position": [0, -0.1, 0], "half_size": [1.5, 0.1, 1.5], "animate": {"offset": [0, 0, -2], "period_s": 4}},
      {"shape": "box", "position": [0, 1, 6], "half_size": [0.3, 1, 0.3]}]}],
    "game": {"marble": {"position": [1, 0.25, 0], "radius": 0.25}, "goal": {"position": [0, 0, -100], "radius": 1}}})");
  ASSERT_TRUE(game);
  for (int i = 0; i < 120; ++i) game->update({}, 1.0 / 60);  // two seconds: the platform is 2 m along the group's -z, world x
  EXPECT_NEAR(game->marble().position.x, 1.0 - 2.0, 0.1);
  EXPECT_NEAR(game->marble().position.z, 0.0, 0.1);
  EXPECT_NEAR(game->marble().position.y, 0.25, 0.01);
}

TEST(Game, AMovingPlatformBelowADomainOperatorCarriesTheMarble) {
  // A platform below a mirror (its copy at x = -2) and below a repeat (its copies 5 m apart along
  // x): the marble on a copy moves with it, the domain map's change taken back up through its
  // Jacobian (the mirror's flips x; the platforms move along z, which it keeps).
  auto played = [](const std::string& domainOp, glm::dvec3 start) {
    auto game = gameOf(R"({"sdf": [)" + domainOp + R"(
        {"shape": "box", "position": [2, -0.1, 0], "half_size": [1, 0.1, 1], "animate": {"offset": [0.5, 0, -2], "period_s": 4}}]}],
      "game": {"marble": {"position": [)" + std::to_string(start.x) + ", " + std::to_string(start.y) + ", " + std::to_string(start.z) +
                       R"(], "radius": 0.25}, "goal": {"position": [0, 0, -100], "radius": 1}}})");
    EXPECT_TRUE(game);
    for (int i = 0; game && i < 120; ++i) game->update({}, 1.0 / 60);  // two seconds: the platform there, 0.5 m along x, 2 m along -z
    return game ? game->marble().position : glm::dvec3(NAN);
  };
  glm::dvec3 mirrored = played(R"({"op": "mirror", "axes": "x", "children": [)", {-2, 0.25, 0});
  EXPECT_NEAR(mirrored.x, -2.5, 0.1) << "the mirrored copy moves to -x as the platform moves to +x";
  EXPECT_NEAR(mirrored.z, -2.0, 0.1);
  EXPECT_NEAR(mirrored.y, 0.25, 0.01);
  glm::dvec3 repeated = played(R"({"op": "repeat", "period": [5, 0, 0], "count": [3, 0, 0], "children": [)", {7, 0.25, 0});
  EXPECT_NEAR(repeated.x, 7.5, 0.1);
  EXPECT_NEAR(repeated.z, -2.0, 0.1);
  EXPECT_NEAR(repeated.y, 0.25, 0.01);
}

TEST(Game, SceneKeysRoundTripAndBadOnesNameTheirPlace) {
  Scene s = sceneOf(R"({"sdf": [{"shape": "sphere", "radius": 1, "animate": {"spin_deg_per_s": [0, 90, 0]}}],
    "game": {"marble": {"position": [0, 2, 0], "radius": 0.3, "material": {"color": [1, 0, 0]}},
             "goal": {"position": [5, 0, 0], "radius": 1}, "checkpoints": [{"position": [2, 0, 0], "radius": 0.5}],
             "fall_y": -4, "par_s": 30}})");
  ASSERT_TRUE(s.game);
  auto again = parseScene(sceneToJson(s), "again.json");
  ASSERT_TRUE(again) << again.error().message();
  ASSERT_TRUE(again->game);
  EXPECT_EQ(again->game->marbleRadius, 0.3f);
  EXPECT_EQ(again->game->checkpoints.size(), 1u);
  EXPECT_EQ(again->game->fallY, -4);
  EXPECT_EQ(again->game->parTimeS, 30.0f);
  EXPECT_EQ(again->materials[again->game->marbleMaterial].color, glm::vec3(1, 0, 0));
  EXPECT_EQ(again->sdf[0].animation.spinDegPerS, glm::vec3(0, 90, 0));

  auto bad = [](const std::string& json) {
    auto r = parseScene(json, "bad.json");
    return r ? std::string("loaded") : r.error().message();
  };
  EXPECT_EQ(bad(R"({"game": {"goal": {"position": [0, 0, 0], "radius": 1}}})"), "bad.json: /game: missing \"marble\"");
  EXPECT_EQ(bad(R"({"game": {"marble": {"position": [0, 0, 0]}, "goal": {"position": [0, 0, 0], "radius": -1}}})"),
            "bad.json: /game/goal/radius: must be a positive number");
  EXPECT_EQ(bad(R"({"game": {"marble": {"position": [0, -20, 0]}, "goal": {"position": [0, 0, 0], "radius": 1}}})"),
            "bad.json: /game/marble/position: is below fall_y");
  EXPECT_EQ(bad(R"({"sdf": [{"shape": "sphere", "radius": 1, "animate": {"offset": [1, 0, 0]}}]})"),
            "bad.json: /sdf/0/animate/offset: needs \"period_s\"");
  EXPECT_EQ(bad(R"({"game": {"marble": {"position": [0, 0, 0]}, "goal": {"position": [0, 0, 0], "radius": 1}, "speed": 2}})"),
            "bad.json: /game/speed: unknown key");
}

TEST(Game, ASceneWithoutAGameOrWithCustomCodeIsRefused) {
  auto none = Game::create(sceneOf(R"({"sdf": []})"));
  ASSERT_FALSE(none);
  EXPECT_EQ(none.error().message(), "game-test.json: has no \"game\" key: nothing to play");
  auto custom = Game::create(sceneOf(R"({"sdf": [{"shape": "custom", "glsl": "return length(p) - 1.0;"}],
    "game": {"marble": {"position": [0, 2, 0]}, "goal": {"position": [5, 0, 0], "radius": 1}}})"));
  ASSERT_FALSE(custom);
  EXPECT_NE(custom.error().message().find("custom GLSL node cannot be collided with"), std::string::npos);
}

// Passing a checkpoint turns its ring blue without touching what the baked shaders hold as
// constants: the generated map and its static values are the same before and after (only the
// uniform buffer's dynamic values change), so the window keeps drawing with the baked shaders.
TEST(Game, PassingACheckpointChangesOnlyDynamicValues) {
  auto game = gameOf(R"({"sdf": [{"shape": "plane", "normal": [0, 1, 0], "offset": 0}],
    "game": {"marble": {"position": [0, 0.25, 0], "radius": 0.25}, "checkpoints": [{"position": [0, 0.25, -2], "radius": 0.6}],
             "goal": {"position": [0, 0.25, -50], "radius": 0.5}, "fall_y": -3}})");
  ASSERT_TRUE(game);
  auto compiled = [&](const Scene& s) {
    auto program = buildSdfProgram(s, glm::dvec3(0.0));
    EXPECT_TRUE(program) << program.error().message();
    return std::make_pair(generateMap(*program).glsl, program->staticParams());
  };
  Scene before = game->drawnScene();
  for (int frame = 0; frame < 600 && game->checkpointsPassed() == 0; ++frame) game->update(holding({"W"}), 1.0 / 60);
  ASSERT_EQ(game->checkpointsPassed(), 1);
  Scene after = game->drawnScene();
  auto a = compiled(before), b = compiled(after);
  EXPECT_EQ(a.first, b.first);
  ASSERT_EQ(a.second.size(), b.second.size());
  for (size_t i = 0; i < a.second.size(); ++i) EXPECT_EQ(a.second[i], b.second[i]) << "static value " << i;
  auto full = [&](const Scene& s) { return buildSdfProgram(s, glm::dvec3(0.0))->params; };
  EXPECT_NE(full(before), full(after)) << "the ring's material did change";
}
