#include "app/demo_script.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/file_io.h"

namespace hybrid {

using json = nlohmann::json;

const std::vector<std::string>& scriptKeyNames() {
  static const std::vector<std::string> names = {"W", "A", "S", "D", "Q", "E", "R", "M", "UP", "DOWN", "LEFT", "RIGHT",
                                                 "SPACE", "TAB", "F1", "SHIFT", "P", "CTRL", "Z", "Y", "N", "DELETE",
                                                 "1", "2", "3", "L"};
  return names;
}

Expected<DemoScript> DemoScript::load(const std::string& path) {
  auto text = readTextFile(path);
  if (!text) return text.error();
  json root = json::parse(*text, nullptr, false);
  if (root.is_discarded()) return Error{path, "", "invalid JSON"};
  DemoScript s;
  auto keys = [&](const json& e, const char* field, const std::string& where, std::vector<std::string>& out) -> Status {
    auto it = e.find(field);
    if (it == e.end()) return {};
    if (!it->is_array()) return Error{path, where + "/" + field, "must be an array of key names"};
    for (size_t k = 0; k < it->size(); ++k) {
      const json& name = (*it)[k];
      std::string w = where + "/" + field + "/" + std::to_string(k);
      if (!name.is_string()) return Error{path, w, "must be a key name"};
      std::string n = name.get<std::string>();
      std::transform(n.begin(), n.end(), n.begin(), ::toupper);
      const auto& known = scriptKeyNames();
      if (std::find(known.begin(), known.end(), n) == known.end()) {
        std::string list;
        for (const std::string& k2 : known) list += (list.empty() ? "" : " ") + k2;
        return Error{path, w, "unknown key \"" + name.get<std::string>() + "\" (" + list + ")"};
      }
      out.push_back(n);
    }
    return {};
  };
  if (!root.is_object() || !root.contains("events") || !root["events"].is_array())
    return Error{path, "/events", "must be an array of events"};
  const json& events = root["events"];
  for (size_t i = 0; i < events.size(); ++i) {
    const json& e = events[i];
    std::string where = "/events/" + std::to_string(i);
    if (!e.is_object()) return Error{path, where, "must be an object"};
    for (auto& [k, v] : e.items())
      if (k != "frame" && k != "down" && k != "up" && k != "mouse" && k != "button" && k != "action" && k != "resize")
        return Error{path, where + "/" + k, "unknown key"};
    if (!e.contains("frame") || !e["frame"].is_number_integer() || e["frame"].get<long long>() < 0 ||
        e["frame"].get<long long>() > 100000000)
      return Error{path, where + "/frame", "must be a frame number (an integer from 0)"};
    Events& at = s.events_[e["frame"].get<int>()];
    if (Status err = keys(e, "down", where, at.down)) return *err;
    if (Status err = keys(e, "up", where, at.up)) return *err;
    if (e.contains("resize")) {
      const json& r = e["resize"];
      auto side = [](const json& v) { return v.is_number_integer() && v.get<long long>() >= 16 && v.get<long long>() <= 8192; };
      if (!r.is_array() || r.size() != 2 || !side(r[0]) || !side(r[1]))
        return Error{path, where + "/resize", "must be [width, height] in pixels, each 16 to 8192"};
      at.resize = VkExtent2D{r[0].get<uint32_t>(), r[1].get<uint32_t>()};
    }
    if (e.contains("mouse")) {
      const json& m = e["mouse"];
      if (!m.is_array() || m.size() != 2 || !m[0].is_number() || !m[1].is_number())
        return Error{path, where + "/mouse", "must be [x, y] in window pixels"};
      MouseEvent me{m[0].get<double>(), m[1].get<double>(), "left", "move"};
      if (e.contains("button")) {
        if (!e["button"].is_string()) return Error{path, where + "/button", "must be left, right or middle"};
        me.button = e["button"].get<std::string>();
        if (me.button != "left" && me.button != "right" && me.button != "middle")
          return Error{path, where + "/button", "must be left, right or middle"};
      }
      if (e.contains("action")) {
        if (!e["action"].is_string()) return Error{path, where + "/action", "must be press, release or move"};
        me.action = e["action"].get<std::string>();
        if (me.action != "press" && me.action != "release" && me.action != "move")
          return Error{path, where + "/action", "must be press, release or move"};
      }
      at.mouse.push_back(me);
    } else if (e.contains("button") || e.contains("action")) {
      return Error{path, where, "\"button\" and \"action\" need \"mouse\": [x, y]"};
    }
  }
  return s;
}

void DemoScript::apply(int frame, KeyInput& keys, std::vector<MouseEvent>& mouse, std::optional<VkExtent2D>* resize) const {
  auto it = events_.find(frame);
  if (it == events_.end()) return;
  if (resize && it->second.resize) *resize = it->second.resize;
  for (const std::string& k : it->second.down)
    if (keys.down.insert(k).second) keys.pressed.insert(k);
  for (const std::string& k : it->second.up) keys.down.erase(k);
  mouse.insert(mouse.end(), it->second.mouse.begin(), it->second.mouse.end());
}

DemoLog::~DemoLog() {
  if (file_) {
    std::fclose(file_);
    std::filesystem::remove(path_ + ".tmp");
  }
}

Status DemoLog::open(const std::string& path) {
  path_ = path;
  file_ = std::fopen((path + ".tmp").c_str(), "w");
  if (!file_) return Error{path, "", "cannot write the log"};
  return {};
}

static json vec3(glm::dvec3 v) {
  auto r = [](double x) { return std::round(x * 1e6) / 1e6; };
  return json::array({r(v.x), r(v.y), r(v.z)});
}

void DemoLog::frame(int index, double time, double frameMs, const Game* game, const std::string& mode,
                    const nlohmann::json& extra) {
  if (!file_) return;
  json j = {{"frame", index}, {"time", std::round(time * 1e6) / 1e6}, {"frame_ms", std::round(frameMs * 1000) / 1000}};
  if (game) {
    j["state"] = gameStateName(game->state());
    j["timer"] = std::round(game->time() * 1e6) / 1e6;
    j["checkpoints"] = game->checkpointsPassed();
    j["marble"] = {{"position", vec3(game->marble().position)}, {"velocity", vec3(game->marble().velocity)},
                   {"grounded", game->marble().grounded}};
    Camera c = game->camera();  // (the view drawn: a frame can be benched at it, bench's --path FILE)
    j["camera"] = {{"position", vec3(c.position)}, {"target", vec3(c.target)}};
  } else {
    j["state"] = "none";
  }
  j["mode"] = mode;
  for (auto& [key, value] : extra.items()) j[key] = value;
  std::string line = j.dump() + "\n";
  std::fwrite(line.data(), 1, line.size(), file_);
}

Status DemoLog::finish() {
  if (!file_) return {};
  bool ok = std::fflush(file_) == 0 && std::ferror(file_) == 0;
  ok = std::fclose(file_) == 0 && ok;
  file_ = nullptr;
  std::error_code ec;
  if (ok) std::filesystem::rename(path_ + ".tmp", path_, ec);
  if (!ok || ec) {
    std::filesystem::remove(path_ + ".tmp", ec);
    return Error{path_, "", "cannot write the log"};
  }
  return {};
}

}  // namespace hybrid
