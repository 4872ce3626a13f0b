#pragma once
// The editor's model of the scene (no UI): the tree's operations (add, remove, duplicate,
// reparent), undo and redo of every edit as whole-scene states, the selection, and saving. The
// demo's ImGui panels and gizmo call it; tests drive it directly.
#include <string>
#include <vector>

#include "core/error.h"
#include "scene/scene.h"

namespace hybrid {

using NodePath = std::vector<int>;  // indices from Scene::sdf down through children; {} = none

class SceneEditor {
 public:
  explicit SceneEditor(Scene scene);

  const Scene& scene() const { return scene_; }
  // For an edit in progress (a drag, a slider): change scene through it, then commit() once, so the
  // whole drag is one undo step.
  Scene& editing() { return scene_; }
  // Records the current scene as a step when it differs from the last one; returns whether it did.
  bool commit();
  bool undo();
  bool redo();
  bool canUndo() const { return at_ > 0; }
  bool canRedo() const { return at_ + 1 < history_.size(); }

  SdfNode* node(const NodePath& path);
  // A new node, one step: under `parent` (an operator; {} = the top level) at `position` in that
  // parent's space; a new operator holds a sphere. Returns its path (and selects it).
  NodePath add(NodeKind kind, const NodePath& parent, glm::dvec3 position);
  // An operator put in the place of the node at `path`, holding it as its child.
  NodePath wrap(NodeKind op, const NodePath& path);
  bool remove(const NodePath& path);
  NodePath duplicate(const NodePath& path);  // the copy follows the original
  // Moves the node under `parent` (an operator, not the node or one of its own; {} = the top
  // level), last among its children. A domain operator holds one child: it refuses a second.
  NodePath reparent(const NodePath& path, const NodePath& parent);

  NodePath selection;

  // Writes the scene (readable JSON, whole or not at all) and remembers it as saved.
  Status save(const std::string& path);
  bool unsaved() const;
  // A scene read again from its file (it changed on disk): one step, undoable.
  void replace(Scene scene);

 private:
  std::vector<SdfNode>* siblings(const NodePath& path);  // the vector holding the node
  void renumberPaths();  // the JSON pointers of nodes (error messages) after the tree changed
  Scene scene_;
  std::vector<Scene> history_;
  size_t at_ = 0;
  std::string savedText_;
};

// A node with the parameters of a fresh one of its kind (radius 0.4 and the like).
SdfNode defaultNode(NodeKind kind);

}  // namespace hybrid
