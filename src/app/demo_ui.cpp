#include "app/demo_ui.h"

#include <imgui.h>
#include <vulkan/vulkan.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>

#include "app/editor_tools.h"
#include "app/file_browser.h"

namespace hybrid {

namespace {

bool editSettings(RenderSettings& s) {
  bool changed = false;
  for (const SettingInfo& info : settingsTable()) {
    std::string key = info.key, value = getSetting(s, key), kind = info.kind;
    std::string next = value;
    if (key == "render.scale") {  // (a number of a few values: a choice)
      const char* names[] = {"0 (the quality's)", "1", "0.5", "0.25"};
      const char* values[] = {"0", "1", "0.5", "0.25"};
      float v = std::stof(value);
      int current = v == 0 ? 0 : v == 1 ? 1 : v == 0.5f ? 2 : 3;
      if (ImGui::Combo(info.key, &current, names, 4)) next = values[current];
    } else if (kind == "int") {
      int v = std::stoi(value);
      if (ImGui::DragInt(info.key, &v, 1, 1, 4096)) next = std::to_string(v);
    } else if (kind == "float") {
      float v = std::stof(value);
      if (ImGui::DragFloat(info.key, &v, std::max(0.001f, std::abs(v) * 0.01f), 0.0f, 1e6f, "%.3f")) next = std::to_string(v);
    } else if (kind == "bool") {
      bool v = value == "true";
      if (ImGui::Checkbox(info.key, &v)) next = v ? "true" : "false";
    } else if (kind == "name") {  // (taken on Enter: a name half typed is not one yet)
      char text[80];
      std::snprintf(text, sizeof text, "%s", value.c_str());
      if (ImGui::InputText(info.key, text, sizeof text, ImGuiInputTextFlags_EnterReturnsTrue)) next = text;
    } else {  // "a|b|c"
      if (ImGui::BeginCombo(info.key, value.c_str())) {
        size_t start = 0;
        while (start <= kind.size()) {
          size_t bar = kind.find('|', start);
          std::string choice = kind.substr(start, bar == std::string::npos ? std::string::npos : bar - start);
          if (ImGui::Selectable(choice.c_str(), choice == value)) next = choice;
          if (bar == std::string::npos) break;
          start = bar + 1;
        }
        ImGui::EndCombo();
      }
    }
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", info.help);
    if (next != value && !setSetting(s, key, next)) changed = true;  // out-of-range edits are refused
  }
  return changed;
}

bool editMaterial(Material& m) {
  bool c = ImGui::ColorEdit3("colour", &m.color.x);
  c |= ImGui::SliderFloat("metallic", &m.metallic, 0, 1);
  c |= ImGui::SliderFloat("roughness", &m.roughness, 0, 1);
  c |= ImGui::ColorEdit3("emissive", &m.emissive.x, ImGuiColorEditFlags_HDR | ImGuiColorEditFlags_Float);
  return c;
}

// Positions are doubles (scene.h).
bool dragPosition(glm::dvec3& p) {
  return ImGui::DragScalarN("position", ImGuiDataType_Double, &p.x, 3, 0.01f, nullptr, nullptr, "%.3f");
}

// Positive parameters stay positive; the loader's rules, enforced by the widgets' ranges.
// A custom function's GLSL with its line numbers; its compile error (when the renderer's last one
// is this node's) marks its line in the gutter and the text, and is written after that line's text.
// The text box is as tall as the source, so the child window scrolls the gutter and the text together.
bool editCustomSource(SdfNode& n, const std::string& error) {
  static char source[8192];
  std::snprintf(source, sizeof source, "%s", n.source.c_str());
  std::optional<SourceError> bad = customSourceError(error, n.path);
  std::vector<std::string> lines(1);
  for (char c : n.source) {
    if (c == '\n') lines.emplace_back();
    else lines.back().push_back(c);
  }
  if (bad && bad->line > int(lines.size())) bad->line = int(lines.size());  // (past the end: the last line)
  std::string note = bad ? "<- " + bad->message : "";
  const ImGuiStyle& style = ImGui::GetStyle();
  float lineHeight = ImGui::GetFontSize(), gap = ImGui::CalcTextSize("  ").x;
  float gutter = ImGui::CalcTextSize("000").x + 2 * style.FramePadding.x;
  // Wide enough for every line and the error after its line, so the child scrolls to all of it.
  float widest = 200;
  for (size_t i = 0; i < lines.size(); ++i)
    widest = std::max(widest, ImGui::CalcTextSize(lines[i].c_str()).x + (bad && bad->line == int(i) + 1 ? gap + ImGui::CalcTextSize(note.c_str()).x : 0));
  bool edited = false;
  ImGui::BeginChild("glsl", ImVec2(-1, lineHeight * 10 + 2 * style.FramePadding.y + 4), true,
                    ImGuiWindowFlags_HorizontalScrollbar);
  ImVec2 origin = ImGui::GetCursorScreenPos();
  ImGui::SetCursorPosX(ImGui::GetCursorPosX() + gutter);
  ImVec2 box(std::max(ImGui::GetContentRegionAvail().x, widest + 2 * style.FramePadding.x + gap),
             (float(lines.size()) + 1) * lineHeight + 2 * style.FramePadding.y);
  if (ImGui::InputTextMultiline("##source", source, sizeof source, box, ImGuiInputTextFlags_AllowTabInput))
    n.source = source, edited = true;
  ImDrawList* draw = ImGui::GetWindowDrawList();
  float textTop = origin.y + style.FramePadding.y, textLeft = ImGui::GetItemRectMin().x + style.FramePadding.x;
  const ImU32 red = IM_COL32(255, 90, 90, 255);
  for (int i = 1; i <= int(lines.size()); ++i) {
    char number[16];
    std::snprintf(number, sizeof number, "%3d", i);
    draw->AddText(ImVec2(origin.x, textTop + (i - 1) * lineHeight), bad && bad->line == i ? red : IM_COL32(140, 140, 140, 255), number);
  }
  if (bad) {
    float y = textTop + (bad->line - 1) * lineHeight;
    ImVec2 from(textLeft - 2, y), to(ImGui::GetItemRectMax().x, y + lineHeight);
    draw->AddRectFilled(from, to, IM_COL32(255, 60, 60, 50));
    draw->AddText(ImVec2(textLeft + ImGui::CalcTextSize(lines[bad->line - 1].c_str()).x + gap, y), red, note.c_str());
    if (ImGui::IsMouseHoveringRect(ImVec2(origin.x, y), to)) ImGui::SetTooltip("line %d: %s", bad->line, bad->message.c_str());
  }
  ImGui::EndChild();
  if (bad) {
    ImGui::TextColored(ImVec4(1, 0.4f, 0.4f, 1), "line %d: %s", bad->line, bad->message.c_str());
    // A new error scrolls the panel to it once (the editor may sit below the panel's end).
    static std::string shown;
    if (shown != error) ImGui::SetScrollHereY(1.0f), shown = error;
  }
  return edited;
}

bool editNode(Scene& scene, SdfNode& n) {
  bool c = dragPosition(n.position);
  c |= ImGui::DragFloat3("rotation", &n.rotationDeg.x, 0.5f);
  c |= ImGui::DragFloat("scale", &n.scale, 0.01f, 0.01f, 1000.0f);
  const char* current = n.material >= 0 ? (scene.materials[n.material].name.empty() ? "(inline)" : scene.materials[n.material].name.c_str()) : "(inherit)";
  if (ImGui::BeginCombo("material", current)) {
    if (ImGui::Selectable("(inherit)", n.material < 0)) n.material = -1, c = true;
    for (size_t i = 0; i < scene.materials.size(); ++i)
      if (!scene.materials[i].name.empty() && ImGui::Selectable(scene.materials[i].name.c_str(), int(i) == n.material))
        n.material = int(i), c = true;
    ImGui::EndCombo();
  }
  switch (n.kind) {
    case NodeKind::sphere: case NodeKind::octahedron: case NodeKind::round: c |= ImGui::DragFloat("radius", &n.a.x, 0.005f, 0.001f, 1e4f); break;
    case NodeKind::box: case NodeKind::ellipsoid: c |= ImGui::DragFloat3("size", &n.a.x, 0.005f, 0.001f, 1e4f); break;
    case NodeKind::round_box:
      c |= ImGui::DragFloat3("half size", &n.a.x, 0.005f, 0.001f, 1e4f);
      c |= ImGui::DragFloat("radius", &n.a.w, 0.002f, 0.0f, std::min({n.a.x, n.a.y, n.a.z}));
      break;
    case NodeKind::torus: case NodeKind::cylinder: case NodeKind::cone: c |= ImGui::DragFloat2("sizes", &n.a.x, 0.005f, 0.001f, 1e4f); break;
    case NodeKind::capsule:
      c |= ImGui::DragFloat3("a", &n.a.x, 0.01f);
      c |= ImGui::DragFloat3("b", &n.b.x, 0.01f);
      c |= ImGui::DragFloat("radius", &n.b.w, 0.005f, 0.001f, 1e4f);
      break;
    case NodeKind::mandelbulb: c |= ImGui::DragFloat("power", &n.a.x, 0.02f, 1.0f, 16.0f); break;
    case NodeKind::julia: c |= ImGui::DragFloat4("c", &n.a.x, 0.002f, -2.0f, 2.0f); break;
    case NodeKind::smooth_union: case NodeKind::smooth_intersect: case NodeKind::smooth_subtract:
      c |= ImGui::DragFloat("blend radius", &n.a.x, 0.005f, 0.001f, 10.0f);
      break;
    case NodeKind::twist: case NodeKind::bend: c |= ImGui::DragFloat("rate", &n.a.x, 0.01f, -20.0f, 20.0f); break;
    case NodeKind::onion: c |= ImGui::DragFloat("thickness", &n.a.x, 0.001f, 0.0005f, 10.0f); break;
    default: break;
  }
  return c;
}

}  // namespace

DemoActions drawDemoUi(SceneEditor& editor, const std::string& scenePath, const DemoStats& stats, const std::string& error,
                       float& renderScale) {
  DemoActions act;
  Scene& scene = editor.editing();
  ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(420, 560), ImGuiCond_FirstUseEver);
  ImGui::Begin("hybrid");
  ImGui::Text("%.1f ms/frame (%.1f fps), %ux%u", stats.frameMs, stats.frameMs > 0 ? 1000.0 / stats.frameMs : 0.0,
              stats.renderSize.width, stats.renderSize.height);
  double gpu = 0;
  for (auto& [name, ms] : stats.passMs) {
    ImGui::Text("  %-10s %6.2f ms", name.c_str(), ms);
    gpu += ms;
  }
  ImGui::Text("  %-10s %6.2f ms  (%s)", "GPU total", gpu, stats.baked ? "values baked in" : "live values");
  ImGui::TextWrapped("%s", stats.configuration.c_str());
  act.compareWithReference = ImGui::Button("Compare with the reference (P)");
  ImGui::SameLine();
  act.switchMode = ImGui::Button(scene.settings.mode == "splat" ? "March (M)" : "Splat (M)");
  if (stats.referencePsnrDb >= 0) {
    ImGui::SameLine();
    if (std::isfinite(stats.referencePsnrDb))
      ImGui::Text("%.1f dB PSNR, RMSE %.4f (reference %.0f ms)", stats.referencePsnrDb, stats.referenceRmse, stats.referenceMs);
    else
      ImGui::Text("identical (reference %.0f ms)", stats.referenceMs);
  }
  if (stats.compiling) ImGui::TextColored(ImVec4(1, 0.8f, 0.2f, 1), "compiling the new scene shader...");
  else if (stats.lastSwapMs > 0)
    ImGui::Text("last structural change: %.0f ms to draw, compile %.0f ms,\nlongest frame meanwhile %.0f ms",
                stats.lastSwapMs, stats.lastCompileMs, stats.longestFrameDuringMs);
  if (!error.empty()) ImGui::TextColored(ImVec4(1, 0.35f, 0.3f, 1), "%s", error.c_str());
  ImGui::TextWrapped("%s", scenePath.c_str());
  act.reload = ImGui::Button("Reload (F5)");
  ImGui::SameLine();
  act.save = ImGui::Button("Save");
  ImGui::SliderFloat("output scale", &renderScale, 0.25f, 1.0f, "%.2f");  // (of the window; render.scale is a setting)
  ImGui::TextDisabled("WASD/QE move, Shift faster, right mouse looks, P compares with the reference, M marches or splats");

  if (ImGui::CollapsingHeader("Settings")) act.edited |= editSettings(scene.settings);
  if (ImGui::CollapsingHeader("Lights")) {
    for (size_t i = 0; i < scene.lights.size(); ++i) {
      Light& l = scene.lights[i];
      ImGui::PushID(int(i));
      if (ImGui::TreeNode(l.type == Light::Type::point ? "point light" : "directional light")) {
        if (l.type == Light::Type::point) act.edited |= dragPosition(l.position);
        else if (ImGui::DragFloat3("direction", &l.direction.x, 0.01f) && glm::length(l.direction) > 1e-3f)
          l.direction = glm::normalize(l.direction), act.edited = true;
        act.edited |= ImGui::ColorEdit3("colour", &l.color.x);
        act.edited |= ImGui::DragFloat("intensity", &l.intensity, 0.05f, 0.0f, 1e4f);
        act.edited |= ImGui::DragFloat("radius", &l.radius, 0.002f, 0.0f, 10.0f);
        ImGui::TreePop();
      }
      ImGui::PopID();
    }
  }
  if (ImGui::CollapsingHeader("Materials")) {
    for (size_t i = 1; i < scene.materials.size(); ++i) {
      Material& m = scene.materials[i];
      ImGui::PushID(int(i));
      if (ImGui::TreeNode(m.name.empty() ? "(inline)" : m.name.c_str())) {
        act.edited |= editMaterial(m);
        ImGui::TreePop();
      }
      ImGui::PopID();
    }
  }
  if (ImGui::CollapsingHeader("Sky")) {
    act.edited |= ImGui::ColorEdit3("zenith", &scene.sky.zenith.x);
    act.edited |= ImGui::ColorEdit3("horizon", &scene.sky.horizon.x);
    act.edited |= ImGui::ColorEdit3("ground", &scene.sky.ground.x);
    act.edited |= ImGui::DragFloat("intensity", &scene.sky.intensity, 0.01f, 0.0f, 100.0f);
  }
  if (ImGui::CollapsingHeader("Meshes and volumes")) {
    for (size_t i = 0; i < scene.meshes.size(); ++i) {
      ImGui::PushID(int(1000 + i));
      ImGui::TextUnformatted(scene.meshes[i].file.c_str());
      act.edited |= dragPosition(scene.meshes[i].position);
      act.edited |= ImGui::DragFloat3("rotation", &scene.meshes[i].rotationDeg.x, 0.5f);
      act.edited |= ImGui::DragFloat("scale", &scene.meshes[i].scale, 0.01f, 0.01f, 1000.0f);
      if (ImGui::SmallButton("remove")) scene.meshes.erase(scene.meshes.begin() + i), act.edited = true;
      ImGui::PopID();
    }
    for (size_t i = 0; i < scene.volumes.size(); ++i) {
      ImGui::PushID(int(2000 + i));
      ImGui::TextUnformatted(scene.volumes[i].file.c_str());
      act.edited |= dragPosition(scene.volumes[i].position);
      act.edited |= ImGui::DragFloat("density", &scene.volumes[i].density, 0.05f, 0.0f, 1000.0f);
      if (ImGui::SmallButton("remove")) scene.volumes.erase(scene.volumes.begin() + i), act.edited = true;
      ImGui::PopID();
    }
    static char file[512] = "";
    ImGui::InputText("file", file, sizeof file);
    ImGui::SameLine();
    // Browse: a folder's glTF and OpenVDB files (starting at the scene's), a click picks one.
    static std::string folder;
    if (ImGui::Button("browse")) {
      if (folder.empty()) folder = std::filesystem::absolute(std::filesystem::path(scenePath).parent_path()).lexically_normal().string();
      ImGui::OpenPopup("browse files");
    }
    if (ImGui::BeginPopup("browse files")) {
      std::string error;
      ImGui::TextUnformatted(folder.c_str());
      for (const BrowsedEntry& e : browseFolder(folder, &error)) {
        std::string label = e.folder ? e.name + "/" : e.name;
        if (!ImGui::Selectable(label.c_str(), false, e.folder ? ImGuiSelectableFlags_DontClosePopups : 0)) continue;
        std::filesystem::path picked = (std::filesystem::path(folder) / e.name).lexically_normal();
        if (e.folder) folder = picked.string();
        else std::snprintf(file, sizeof file, "%s", pathForScene(picked.string(), scenePath).c_str());
      }
      if (!error.empty()) ImGui::TextUnformatted(error.c_str());
      ImGui::EndPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("add") && file[0]) {  // a .vdb is a cloud, anything else a glTF mesh
      std::string f = file;
      glm::dvec3 at = scene.camera.position + glm::normalize(scene.camera.target - scene.camera.position) * 3.0;
      if (f.size() > 4 && f.substr(f.size() - 4) == ".vdb") {
        VolumeInstance v;
        v.file = f, v.position = at;
        scene.volumes.push_back(v);
      } else {
        MeshInstance m;
        m.file = f, m.position = at;
        scene.meshes.push_back(m);
      }
      act.edited = true;
    }
  }
  if (ImGui::CollapsingHeader("Objects", ImGuiTreeNodeFlags_DefaultOpen)) {
    if (ImGui::Button("Undo (Ctrl+Z)")) act.undo = true;
    ImGui::SameLine();
    if (ImGui::Button("Redo (Ctrl+Y)")) act.redo = true;
    ImGui::SameLine();
    // Every shape, operator and domain operator: under the selected operator, else at the top,
    // 3 m in front of the camera.
    if (ImGui::BeginCombo("##add", "Add...")) {
      for (int k = 0; k < int(NodeKind::count_); ++k) {
        NodeKind kind = NodeKind(k);
        if (kind == NodeKind::mesh) continue;  // (needs a file: add one in the file's panel)
        if (ImGui::Selectable(std::string(nodeKindName(kind)).c_str())) {
          NodePath parent;
          SdfNode* sel = editor.node(editor.selection);
          if (sel && nodeClass(sel->kind) == NodeClass::combine) parent = editor.selection;
          glm::dvec3 at = parent.empty() ? scene.camera.position + glm::normalize(scene.camera.target - scene.camera.position) * 3.0
                                         : glm::dvec3(0.0);
          editor.add(kind, parent, at);
          act.edited = true;
        }
      }
      ImGui::EndCombo();
    }
    // The tree: click selects; drag a node onto an operator (or onto "top level") to reparent it.
    struct Move { NodePath from, to; bool pending = false; } move;
    std::function<void(std::vector<SdfNode>&, const NodePath&)> tree = [&](std::vector<SdfNode>& nodes, const NodePath& prefix) {
      for (size_t i = 0; i < nodes.size(); ++i) {
        NodePath p = prefix;
        p.push_back(int(i));
        SdfNode& n = nodes[i];
        std::string kind(nodeKindName(n.kind));
        std::string label = n.name.empty() ? kind : n.name + "  (" + kind + ")";
        ImGuiTreeNodeFlags flags = ImGuiTreeNodeFlags_OpenOnArrow | ImGuiTreeNodeFlags_DefaultOpen |
                                   (n.children.empty() ? ImGuiTreeNodeFlags_Leaf : 0) |
                                   (p == editor.selection ? ImGuiTreeNodeFlags_Selected : 0);
        ImGui::PushID(int(i));
        bool open = ImGui::TreeNodeEx("node", flags, "%s", label.c_str());
        if (ImGui::IsItemClicked() && !ImGui::IsItemToggledOpen()) editor.selection = p;
        if (ImGui::BeginDragDropSource()) {
          ImGui::SetDragDropPayload("HYBRID_NODE", p.data(), p.size() * sizeof(int));
          ImGui::TextUnformatted(label.c_str());
          ImGui::EndDragDropSource();
        }
        if (nodeClass(n.kind) != NodeClass::shape && ImGui::BeginDragDropTarget()) {
          if (const ImGuiPayload* pl = ImGui::AcceptDragDropPayload("HYBRID_NODE")) {
            const int* d = static_cast<const int*>(pl->Data);
            move = {NodePath(d, d + pl->DataSize / sizeof(int)), p, true};
          }
          ImGui::EndDragDropTarget();
        }
        if (open) {
          tree(n.children, p);
          ImGui::TreePop();
        }
        ImGui::PopID();
      }
    };
    tree(scene.sdf, {});
    ImGui::TextDisabled("top level (drop here)");
    if (ImGui::BeginDragDropTarget()) {
      if (const ImGuiPayload* pl = ImGui::AcceptDragDropPayload("HYBRID_NODE")) {
        const int* d = static_cast<const int*>(pl->Data);
        move = {NodePath(d, d + pl->DataSize / sizeof(int)), {}, true};
      }
      ImGui::EndDragDropTarget();
    }
    if (move.pending && !editor.reparent(move.from, move.to).empty()) act.edited = true;

    if (SdfNode* sel = editor.node(editor.selection)) {
      ImGui::Separator();
      char name[128];
      std::snprintf(name, sizeof name, "%s", sel->name.c_str());
      if (ImGui::InputText("name", name, sizeof name)) sel->name = name, act.edited = true;
      act.edited |= editNode(scene, *sel);
      if (sel->kind == NodeKind::custom) act.edited |= editCustomSource(*sel, error);
      if (ImGui::Button("Duplicate (Ctrl+D)")) act.duplicate = true;
      ImGui::SameLine();
      if (ImGui::Button("Delete (Del)")) act.remove = true;
      ImGui::SameLine();
      if (ImGui::BeginCombo("##wrap", "Wrap in...")) {
        for (int k = 0; k < int(NodeKind::count_); ++k)
          if (nodeClass(NodeKind(k)) != NodeClass::shape && ImGui::Selectable(std::string(nodeKindName(NodeKind(k))).c_str())) {
            editor.wrap(NodeKind(k), editor.selection);
            act.edited = true;
          }
        ImGui::EndCombo();
      }
    }
  }
  ImGui::End();
  return act;
}

}  // namespace hybrid
