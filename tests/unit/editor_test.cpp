// The editor's model and tools without a window: tree operations, undo/redo and saving, picking a
// node by a click, and the gizmo's drag.
#include <gtest/gtest.h>

#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>

#include "app/editor_tools.h"
#include "app/file_browser.h"
#include "app/scene_editor.h"
#include "compile/sdf_program.h"
#include "core/file_io.h"
#include "scene/scene_json.h"

using namespace hybrid;

namespace {

Scene sceneOf(const std::string& json) {
  auto s = parseScene(json, "editor-test.json");
  EXPECT_TRUE(s) << s.error().message();
  return s ? *s : Scene{};
}

std::string readAll(const std::string& path) {
  auto t = readTextFile(path);
  return t ? *t : "";
}

}  // namespace

// Every edit is a step; undoing them all gives back the saved file byte for byte, and redo the edits.
TEST(Editor, UndoRestoresTheSavedFileByteForByte) {
  auto loaded = loadScene(std::string(HYBRID_SOURCE_DIR) + "/content/game/course.json");
  ASSERT_TRUE(loaded);
  std::string path = (std::filesystem::temp_directory_path() / "hybrid-editor-test.json").string();
  SceneEditor editor(*loaded);
  ASSERT_FALSE(editor.save(path));
  const std::string saved = readAll(path);
  size_t roots = editor.scene().sdf.size();

  NodePath added = editor.add(NodeKind::torus, {}, {0, 1, -3});
  EXPECT_EQ(added, NodePath{int(roots)});
  EXPECT_EQ(editor.scene().sdf.size(), roots + 1);
  NodePath copy = editor.duplicate({1});
  EXPECT_EQ(copy, NodePath{2});
  EXPECT_EQ(editor.scene().sdf[2].name, "bridge");
  editor.editing().sdf[0].position.y += 0.5;  // a drag, committed once
  EXPECT_TRUE(editor.commit());
  EXPECT_FALSE(editor.commit());  // nothing new
  EXPECT_TRUE(editor.remove({3}));
  EXPECT_TRUE(editor.unsaved());
  ASSERT_FALSE(editor.save(path));
  EXPECT_NE(readAll(path), saved);

  int undos = 0;
  while (editor.undo()) ++undos;
  EXPECT_EQ(undos, 4);
  EXPECT_TRUE(editor.unsaved());  // (saved with the edits; this is the state before them)
  ASSERT_FALSE(editor.save(path));
  EXPECT_EQ(readAll(path), saved);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(editor.redo());
  EXPECT_FALSE(editor.redo());
  EXPECT_EQ(editor.scene().sdf.size(), roots + 1);
  EXPECT_DOUBLE_EQ(editor.scene().sdf[0].position.y, -0.5 + 0.5);
  std::filesystem::remove(path);
}

TEST(Editor, ReparentDuplicateAndWrapKeepTheTreeValid) {
  SceneEditor editor(sceneOf(R"({"sdf": [
      {"shape": "sphere", "radius": 1},
      {"op": "union", "children": [{"shape": "box", "half_size": [1, 1, 1]}]},
      {"op": "twist", "rate": 1, "children": [{"shape": "box", "half_size": [1, 1, 1]}]}]})"));
  // The sphere into the union: the union's path shifts down by one.
  NodePath moved = editor.reparent({0}, {1});
  EXPECT_EQ(moved, (NodePath{0, 1}));
  EXPECT_EQ(editor.scene().sdf[0].children.size(), 2u);
  EXPECT_EQ(editor.scene().sdf[0].children[1].kind, NodeKind::sphere);
  EXPECT_EQ(editor.scene().sdf[0].children[1].path, "/sdf/0/children/1");
  // A domain operator holds one child; a node cannot go into itself.
  EXPECT_TRUE(editor.reparent({0, 0}, {1}).empty());
  EXPECT_TRUE(editor.reparent({0}, {0, 1}).empty());
  EXPECT_TRUE(editor.duplicate({1, 0}).empty());
  // An operator wraps a node in its place; every change is valid to build.
  NodePath wrapped = editor.wrap(NodeKind::smooth_union, {0, 1});
  EXPECT_EQ(editor.node(wrapped)->kind, NodeKind::smooth_union);
  EXPECT_EQ(editor.node(wrapped)->children[0].kind, NodeKind::sphere);
  for (NodeKind k : {NodeKind::mandelbulb, NodeKind::repeat, NodeKind::mirror, NodeKind::onion, NodeKind::capsule})
    editor.add(k, {}, {2, 0, 0});
  auto reread = parseScene(sceneToJson(editor.scene()), "again.json");
  EXPECT_TRUE(reread) << reread.error().message();
  EXPECT_TRUE(buildSdfProgram(editor.scene()));
  // Removing an operator's only child removes the operator.
  size_t before = editor.scene().sdf.size();
  EXPECT_TRUE(editor.remove({1, 0}));
  EXPECT_EQ(editor.scene().sdf.size(), before - 1);
}

TEST(Editor, AClickPicksTheNodeUnderIt) {
  Scene s = sceneOf(R"({"camera": {"position": [0, 0, 6], "target": [0, 0, 0]},
    "sdf": [{"shape": "sphere", "radius": 0.5, "position": [-1.2, 0, 0]},
            {"op": "union", "position": [1.2, 0, 0], "children": [
               {"shape": "box", "half_size": [0.4, 0.4, 0.4], "position": [0, 0.6, 0]},
               {"shape": "sphere", "radius": 0.4, "position": [0, -0.6, 0]}]}]})");
  const int w = 320, h = 240;
  auto at = [&](glm::dvec3 p) { return projectToView(s.camera, w, h, p); };
  EXPECT_EQ(pickNode(s, w, h, at({-1.2, 0, 0})), (NodePath{0}));
  EXPECT_EQ(pickNode(s, w, h, at({1.2, 0.6, 0})), (NodePath{1, 0}));
  EXPECT_EQ(pickNode(s, w, h, at({1.2, -0.6, 0})), (NodePath{1, 1}));
  EXPECT_FALSE(pickNode(s, w, h, {5, 5}));  // the sky
  EXPECT_NEAR(nodeWorldOrigin(s, {1, 1}).y, -0.6, 1e-12);
  EXPECT_NEAR(nodeWorldOrigin(s, {1, 1}).x, 1.2, 1e-12);
}

// A drag from the handle's point to where the axis's point 0.7 m on appears moves it 0.7 m,
// whatever the view.
TEST(Editor, TheGizmoMovesANodeByTheDraggedAmount) {
  for (glm::dvec3 eye : {glm::dvec3(0, 1.5, 6), glm::dvec3(4, 3, 2), glm::dvec3(-3, 0.5, -5)}) {
    Camera c;
    c.position = eye;
    c.target = {0.2, 0.4, -0.3};
    for (glm::dvec3 axis : {glm::dvec3(1, 0, 0), glm::dvec3(0, 1, 0), glm::dvec3(0, 0, 1)}) {
      glm::dvec3 origin(0.2, 0.4, -0.3);
      glm::dvec2 from = projectToView(c, 640, 360, origin), to = projectToView(c, 640, 360, origin + axis * 0.7);
      if (glm::length(to - from) < 5) continue;  // (the axis points at the eye)
      EXPECT_NEAR(axisDragDistance(c, 640, 360, origin, axis, from, to), 0.7, 1e-9);
      EXPECT_NEAR(axisDragDistance(c, 640, 360, origin, axis, to, from), -0.7, 1e-9);
    }
  }
}

// Plane, rotation and scale drags: the plane's point under the cursor follows it; a turn about a
// world axis is that rotation composed with the node's (its parents' too), as Rz * Ry * Rx angles.
TEST(Editor, PlaneRotationAndScaleDragsDoWhatTheHandleSays) {
  Camera c;
  c.position = {3, 4, 6};
  c.target = {0, 0, 0};
  glm::dvec3 origin(0.5, 0, -0.5);
  glm::dvec3 goal = origin + glm::dvec3(0.8, 0, -0.3);
  glm::dvec3 d = planeDragDelta(c, 640, 360, origin, {0, 1, 0}, projectToView(c, 640, 360, origin), projectToView(c, 640, 360, goal));
  EXPECT_NEAR(glm::length(d - (goal - origin)), 0.0, 1e-9);

  for (glm::vec3 deg : {glm::vec3(10, 20, 30), glm::vec3(-70, 5, 100), glm::vec3(0, 89.9f, 0)}) {
    glm::dvec3 back = eulerDegreesOf(glm::dmat3(rotationFromDegrees(deg)));
    glm::dmat3 a(rotationFromDegrees(deg)), b(rotationFromDegrees(glm::vec3(back)));
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(glm::length(a[i] - b[i]), 0.0, 1e-4) << deg.x << " " << deg.y << " " << deg.z;
  }
  Scene s;
  SdfNode parent = defaultNode(NodeKind::op_union);
  parent.rotationDeg = {0, 90, 0};
  parent.children.push_back(defaultNode(NodeKind::box));
  parent.children[0].rotationDeg = {15, 0, 0};
  s.sdf.push_back(parent);
  glm::vec3 turned = rotatedDegrees(s, {0, 0}, {0, 1, 0}, glm::radians(30.0), {15, 0, 0});
  // World: P * R' = Rot(y, 30) * P * R.
  glm::dmat3 P(rotationFromDegrees({0, 90, 0})), R(rotationFromDegrees({15, 0, 0})), R2(rotationFromDegrees(turned));
  glm::dmat3 want = glm::dmat3(glm::rotate(glm::dmat4(1), glm::radians(30.0), glm::dvec3(0, 1, 0))) * P * R, got = P * R2;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(glm::length(want[i] - got[i]), 0.0, 1e-5);

  // A quarter turn of the mouse around the origin's point: a quarter turn about the axis.
  glm::dvec2 o = projectToView(c, 640, 360, origin);
  double angle = rotationDragAngle(c, 640, 360, origin, {0, 1, 0}, o + glm::dvec2(50, 0), o + glm::dvec2(0, -50));
  EXPECT_NEAR(std::fabs(angle), M_PI / 2, 1e-9);
  EXPECT_GT(angle, 0.0);  // counter-clockwise on screen, the axis towards the viewer: positive
  EXPECT_NEAR(scaleDragFactor(c, 640, 360, origin, o + glm::dvec2(40, 0), o + glm::dvec2(0, 60)), 1.5, 1e-9);
}

// Rotation rings: a press on the ring's point at angle a, dragged to its point at angle b, turns
// by b - a about the axis (right-handed), from views at several slants; the press finds the ring
// as drawn. The node's own axes (its parents' turns and its own) are the local gizmo's frame.
TEST(Editor, ARingDragTurnsByTheAngleBetweenItsPointsAndLocalAxesFollowTheNode) {
  glm::dvec3 origin(0.3, 0.2, -0.4);
  for (glm::dvec3 eye : {glm::dvec3(0, 1.5, 6), glm::dvec3(4, 3, 2), glm::dvec3(-3, -2, -5)}) {
    Camera c;
    c.position = eye;
    c.target = origin;
    for (glm::dvec3 axis : {glm::dvec3(1, 0, 0), glm::dvec3(0, 1, 0), glm::normalize(glm::dvec3(1, 2, -1))}) {
      glm::dvec3 u = glm::normalize(glm::cross(axis, std::fabs(axis.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0)));
      glm::dvec3 v = glm::cross(axis, u);
      auto ringAt = [&](double a) { return projectToView(c, 640, 360, origin + 0.8 * (std::cos(a) * u + std::sin(a) * v)); };
      glm::dvec3 toEye = glm::normalize(eye - origin);
      if (std::fabs(glm::dot(toEye, axis)) < 0.3) continue;  // (edge-on: the screen sweep's case)
      for (double a : {0.3, 2.0, -1.2}) {
        EXPECT_LT(ringDistancePixels(c, 640, 360, origin, axis, 0.8, ringAt(a)), 0.5);
        EXPECT_GT(ringDistancePixels(c, 640, 360, origin, axis, 0.8, projectToView(c, 640, 360, origin)), 10.0);
        double b = a + 0.7;
        EXPECT_NEAR(ringDragAngle(c, 640, 360, origin, axis, ringAt(a), ringAt(b)), 0.7, 1e-6);
        EXPECT_NEAR(ringDragAngle(c, 640, 360, origin, axis, ringAt(b), ringAt(a)), -0.7, 1e-6);
      }
    }
  }
  // Edge-on, the drag still turns (the screen sweep) and by a bounded amount.
  Camera side;
  side.position = {0, 0, 5};
  side.target = {0, 0, 0};
  glm::dvec2 o = projectToView(side, 640, 360, {0, 0, 0});
  double edgeOn = ringDragAngle(side, 640, 360, {0, 0, 0}, {1, 0, 0}, o + glm::dvec2(0, -50), o + glm::dvec2(50, 0));
  EXPECT_NEAR(std::fabs(edgeOn), M_PI / 2, 1e-9);

  Scene s;
  SdfNode parent = defaultNode(NodeKind::op_union);
  parent.rotationDeg = {0, 90, 0};
  parent.scale = 2;
  parent.children.push_back(defaultNode(NodeKind::box));
  parent.children[0].rotationDeg = {0, 0, 90};
  s.sdf.push_back(parent);
  glm::dmat3 axes = nodeWorldAxes(s, {0, 0});
  // World = Ry(90) * Rz(90) (rotations held in floats: 1e-6): x -> y -> y, z -> z -> +x.
  EXPECT_NEAR(glm::length(axes[0] - glm::dvec3(0, 1, 0)), 0.0, 1e-6);
  EXPECT_NEAR(glm::length(axes[2] - glm::dvec3(1, 0, 0)), 0.0, 1e-6);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(glm::length(axes[i]), 1.0, 1e-12);  // (the parent's scale left out)
  // A move along the local x axis changes the child's position (in its parent's space) along the
  // parent's view of that axis, by the world distance over the parent's scale.
  glm::dvec3 moved = worldDeltaInParent(s, {0, 0}, axes[0] * 1.0);
  EXPECT_NEAR(glm::length(moved - glm::dvec3(0, 0.5, 0)), 0.0, 1e-6);
  // A local ring turn about the child's own z is a turn of its own about z, whatever its parents.
  glm::vec3 turned = rotatedDegrees(s, {0, 0}, axes[2], glm::radians(30.0), {0, 0, 90});
  EXPECT_NEAR(turned.z, 120.0, 1e-3);
  EXPECT_NEAR(turned.x, 0.0, 1e-3);
  EXPECT_NEAR(turned.y, 0.0, 1e-3);
}

// The editor marks a custom function's compile error at its line: the renderer's message is read
// back into the node's own line and what is wrong, and only for that node.
TEST(Editor, ACustomFunctionsErrorIsFoundAtItsLine) {
  std::string error = "/tmp/a.json: /sdf/1/children/0/glsl: line 2: 'radius' : undeclared identifier";
  auto e = customSourceError(error, "/sdf/1/children/0");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->line, 2);
  EXPECT_EQ(e->message, "'radius' : undeclared identifier");
  EXPECT_FALSE(customSourceError(error, "/sdf/1"));
  EXPECT_FALSE(customSourceError(error, "/sdf/1/children/1"));
  EXPECT_FALSE(customSourceError(error, "/children/0"));  // (a path's tail is not the node)
  EXPECT_FALSE(customSourceError(error, ""));
  EXPECT_FALSE(customSourceError("/tmp/a.json: /sdf/1/children/0/glsl: line x: what", "/sdf/1/children/0"));
  EXPECT_FALSE(customSourceError("/tmp/a.json: generated shader: line 2: what", "/sdf/1/children/0"));
}

// The file changed on disk and read again (the window's reload): one step, undone to the scene
// before it; it is what is saved now (not unsaved); the selected node stays selected while its
// path is still there, and a path that is gone is dropped.
TEST(Editor, AFileReadAgainIsOneUndoableStepAndKeepsTheSelection) {
  Scene before = sceneOf(R"({"sdf": [{"shape": "sphere", "radius": 1}, {"shape": "box", "half_size": [1, 1, 1], "position": [2, 0, 0]}]})");
  Scene after = sceneOf(R"({"sdf": [{"shape": "sphere", "radius": 2}, {"shape": "box", "half_size": [1, 1, 1], "position": [3, 0, 0]}]})");
  SceneEditor editor(before);
  editor.selection = {1};
  editor.replace(after);
  EXPECT_FALSE(editor.unsaved()) << "the file's own contents";
  EXPECT_EQ(editor.selection, NodePath{1});
  EXPECT_FLOAT_EQ(editor.scene().sdf[0].a.x, 2.0f);
  ASSERT_TRUE(editor.undo());
  EXPECT_FLOAT_EQ(editor.scene().sdf[0].a.x, 1.0f);
  EXPECT_DOUBLE_EQ(editor.scene().sdf[1].position.x, 2.0);
  ASSERT_TRUE(editor.redo());
  EXPECT_DOUBLE_EQ(editor.scene().sdf[1].position.x, 3.0);
  editor.selection = {1};
  editor.replace(sceneOf(R"({"sdf": [{"shape": "sphere", "radius": 1}]})"));
  EXPECT_TRUE(editor.selection.empty()) << "node 1 is gone";
}

// The file picker lists a folder's subfolders, then the files a scene can add, each by name (the
// parent first); a picked file is stored relative to the scene's folder; a missing folder is one
// line naming it.
TEST(Editor, TheFilePickerListsWhatASceneCanAddAndStoresItRelative) {
  namespace fs = std::filesystem;
  fs::path root = fs::temp_directory_path() / "hybrid-browse-test";
  fs::remove_all(root);
  fs::create_directories(root / "models" / "deep");
  for (const char* f : {"b.glb", "a.GLTF", "cloud.vdb", "notes.txt", ".hidden.gltf", "scene.json"})
    ASSERT_FALSE(writeFileAtomic((root / f).string(), "x", 1));
  std::string error;
  std::vector<BrowsedEntry> entries = browseFolder(root.string(), &error);
  EXPECT_TRUE(error.empty()) << error;
  std::vector<std::string> names;
  for (const BrowsedEntry& e : entries) names.push_back(e.name + (e.folder ? "/" : ""));
  EXPECT_EQ(names, (std::vector<std::string>{"../", "models/", "a.GLTF", "b.glb", "cloud.vdb"}));
  EXPECT_EQ(browseFolder((root / "models").string())[0].name, "..");

  std::string scene = (root / "scene.json").string();
  EXPECT_EQ(pathForScene((root / "models" / "deep" / ".." / "m.gltf").string(), scene), "models/m.gltf");
  EXPECT_EQ(pathForScene((root.parent_path() / "other.vdb").string(), scene), "../other.vdb");
  EXPECT_EQ(pathForScene((root / "a.GLTF").string(), ""), (root / "a.GLTF").string());

  EXPECT_TRUE(browseFolder((root / "missing").string(), &error).empty());
  EXPECT_NE(error.find("missing"), std::string::npos) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos);
  fs::remove_all(root);
}
