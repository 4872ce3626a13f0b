#include "app/scene_editor.h"

#include "core/file_io.h"
#include "scene/scene_json.h"

namespace hybrid {

SceneEditor::SceneEditor(Scene scene) : scene_(std::move(scene)) {
  history_.push_back(scene_);
  savedText_ = sceneToJson(scene_);
}

// Whether two states differ in more than the camera (a view is not an edit).
static bool sameButCamera(const Scene& a, Scene b) {
  b.camera = a.camera;
  return sceneToJson(a) == sceneToJson(b);
}

bool SceneEditor::commit() {
  if (sameButCamera(scene_, history_[at_])) return false;
  history_.resize(at_ + 1);
  history_.push_back(scene_);
  at_ = history_.size() - 1;
  return true;
}

bool SceneEditor::undo() {
  commit();  // an edit in progress is a step of its own
  if (!canUndo()) return false;
  scene_ = history_[--at_];
  selection.clear();
  return true;
}

bool SceneEditor::redo() {
  if (!canRedo()) return false;
  scene_ = history_[++at_];
  selection.clear();
  return true;
}

std::vector<SdfNode>* SceneEditor::siblings(const NodePath& path) {
  if (path.empty()) return nullptr;
  std::vector<SdfNode>* list = &scene_.sdf;
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    if (path[i] < 0 || path[i] >= int(list->size())) return nullptr;
    list = &(*list)[path[i]].children;
  }
  return path.back() >= 0 && path.back() < int(list->size()) ? list : nullptr;
}

SdfNode* SceneEditor::node(const NodePath& path) {
  std::vector<SdfNode>* list = siblings(path);
  return list ? &(*list)[path.back()] : nullptr;
}

static void renumber(std::vector<SdfNode>& nodes, const std::string& prefix) {
  for (size_t i = 0; i < nodes.size(); ++i) {
    nodes[i].path = prefix + "/" + std::to_string(i);
    renumber(nodes[i].children, nodes[i].path + "/children");
  }
}

void SceneEditor::renumberPaths() { renumber(scene_.sdf, "/sdf"); }

SdfNode defaultNode(NodeKind kind) {
  SdfNode n;
  n.kind = kind;
  switch (kind) {
    case NodeKind::sphere: case NodeKind::octahedron: n.a.x = 0.4f; break;
    case NodeKind::box: n.a = glm::vec4(0.4f, 0.4f, 0.4f, 0); break;
    case NodeKind::round_box: n.a = glm::vec4(0.4f, 0.4f, 0.4f, 0.05f); break;
    case NodeKind::torus: n.a = glm::vec4(0.4f, 0.1f, 0, 0); break;
    case NodeKind::cylinder: case NodeKind::cone: n.a = glm::vec4(0.3f, 0.4f, 0, 0); break;
    case NodeKind::capsule: n.a = glm::vec4(0, -0.3f, 0, 0), n.b = glm::vec4(0, 0.3f, 0, 0.2f); break;
    case NodeKind::plane: n.a = glm::vec4(0, 1, 0, 0); break;
    case NodeKind::ellipsoid: n.a = glm::vec4(0.5f, 0.3f, 0.3f, 0); break;
    case NodeKind::mandelbulb: n.a.x = 8, n.iterations = 8; break;
    case NodeKind::sierpinski: n.a.x = 2, n.iterations = 8; break;
    case NodeKind::julia: n.a = glm::vec4(-0.2f, 0.6f, 0.2f, 0.2f), n.iterations = 11; break;
    case NodeKind::custom: n.source = "return length(p) - 0.4;", n.b.w = 0.5f; break;
    case NodeKind::smooth_union: case NodeKind::smooth_intersect: case NodeKind::smooth_subtract: n.a.x = 0.1f; break;
    case NodeKind::twist: case NodeKind::bend: n.a.x = 1; break;
    case NodeKind::repeat: n.a = glm::vec4(2, 0, 2, 0), n.b = glm::vec4(2, 0, 2, 0); break;
    case NodeKind::mirror: n.a = glm::vec4(1, 0, 0, 0); break;
    case NodeKind::elongate: n.a = glm::vec4(0.3f, 0, 0, 0); break;
    case NodeKind::round: n.a.x = 0.05f; break;
    case NodeKind::onion: n.a.x = 0.03f; break;
    default: break;
  }
  return n;
}

NodePath SceneEditor::add(NodeKind kind, const NodePath& parent, glm::dvec3 position) {
  SdfNode n = defaultNode(kind);
  n.position = position;
  if (nodeClass(kind) != NodeClass::shape) n.children.push_back(defaultNode(NodeKind::sphere));
  std::vector<SdfNode>* list = &scene_.sdf;
  if (!parent.empty()) {
    SdfNode* p = node(parent);
    if (!p || nodeClass(p->kind) == NodeClass::shape) return {};
    if (nodeClass(p->kind) == NodeClass::domain && !p->children.empty()) return {};
    list = &p->children;
  }
  list->push_back(n);
  NodePath path = parent;
  path.push_back(int(list->size()) - 1);
  renumberPaths();
  commit();
  return selection = path;
}

NodePath SceneEditor::wrap(NodeKind op, const NodePath& path) {
  SdfNode* n = node(path);
  if (!n || nodeClass(op) == NodeClass::shape) return {};
  SdfNode w = defaultNode(op);
  w.position = n->position;  // the operator takes the node's place; the node sits at its origin
  SdfNode child = *n;
  child.position = glm::dvec3(0.0);
  w.children.push_back(std::move(child));
  *n = std::move(w);
  renumberPaths();
  commit();
  return selection = path;
}

bool SceneEditor::remove(const NodePath& path) {
  std::vector<SdfNode>* list = siblings(path);
  if (!list) return false;
  // An operator needs a child (a domain operator exactly one): removing its last removes it too.
  if (list->size() == 1 && path.size() > 1) return remove(NodePath(path.begin(), path.end() - 1));
  list->erase(list->begin() + path.back());
  renumberPaths();
  commit();
  selection.clear();
  return true;
}

NodePath SceneEditor::duplicate(const NodePath& path) {
  std::vector<SdfNode>* list = siblings(path);
  if (!list) return {};
  if (path.size() > 1) {
    SdfNode* parent = node(NodePath(path.begin(), path.end() - 1));
    if (parent && nodeClass(parent->kind) == NodeClass::domain) return {};  // one child only
  }
  SdfNode copy = (*list)[path.back()];
  copy.position += glm::dvec3(0.25, 0, 0);  // beside it, so both are seen
  list->insert(list->begin() + path.back() + 1, copy);
  NodePath p = path;
  ++p.back();
  renumberPaths();
  commit();
  return selection = p;
}

NodePath SceneEditor::reparent(const NodePath& path, const NodePath& parent) {
  if (!node(path)) return {};
  if (parent.size() >= path.size() && std::equal(path.begin(), path.end(), parent.begin())) return {};  // into itself
  if (!parent.empty()) {
    SdfNode* p = node(parent);
    if (!p || nodeClass(p->kind) == NodeClass::shape) return {};
    if (nodeClass(p->kind) == NodeClass::domain && !p->children.empty()) return {};
  }
  std::vector<SdfNode>* from = siblings(path);
  if (from->size() == 1 && path.size() > 1) return {};  // its operator would be left empty
  SdfNode moved = (*from)[path.back()];
  // Removing it shifts the later siblings (and the parent's path, when it was one of them).
  NodePath target = parent;
  if (target.size() >= path.size() && std::equal(path.begin(), path.end() - 1, target.begin()) &&
      target[path.size() - 1] > path.back())
    --target[path.size() - 1];
  from->erase(from->begin() + path.back());
  std::vector<SdfNode>* to = target.empty() ? &scene_.sdf : &node(target)->children;
  to->push_back(std::move(moved));
  target.push_back(int(to->size()) - 1);
  renumberPaths();
  commit();
  return selection = target;
}

Status SceneEditor::save(const std::string& path) {
  commit();
  std::string text = sceneToJson(scene_);
  if (Status e = writeFileAtomic(path, text.data(), text.size())) return e;
  savedText_ = std::move(text);
  return {};
}

bool SceneEditor::unsaved() const { return sceneToJson(scene_) != savedText_; }

void SceneEditor::replace(Scene scene) {
  scene_ = std::move(scene);
  if (!node(selection)) selection.clear();  // (a file edited elsewhere keeps its node selected)
  commit();
  savedText_ = sceneToJson(scene_);
}

}  // namespace hybrid
