#include "scene/scene_json.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "core/file_io.h"

namespace hybrid {

using json = nlohmann::json;
using ojson = nlohmann::ordered_json;  // (written keys keep the order a person writes them in)

namespace {

// Thrown inside the loader only; loadScene turns it into an Error value.
struct LoadError {
  std::string where, what;
};

[[noreturn]] void fail(const std::string& where, const std::string& what) { throw LoadError{where, what}; }

std::string child(const std::string& path, const std::string& key) { return path + "/" + key; }
std::string child(const std::string& path, size_t i) { return path + "/" + std::to_string(i); }

const json* field(const json& obj, const char* key) {
  auto it = obj.find(key);
  return it == obj.end() ? nullptr : &*it;
}

void requireObject(const json& j, const std::string& path) {
  if (!j.is_object()) fail(path.empty() ? "/" : path, "must be an object");
}

void allowOnly(const json& obj, const std::string& path, std::initializer_list<const char*> keys) {
  std::set<std::string> allowed(keys.begin(), keys.end());
  for (auto& [k, v] : obj.items())
    if (!allowed.count(k)) fail(child(path, k), "unknown key");
}

float number(const json& j, const std::string& path) {
  if (!j.is_number()) fail(path, "must be a number");
  double v = j.get<double>();
  if (!std::isfinite(v) || std::fabs(v) > 3.0e38) fail(path, "must be a finite number");
  return float(v);
}

float positive(const json& j, const std::string& path) {
  if (!j.is_number() || !(j.get<double>() > 0)) fail(path, "must be a positive number");
  return number(j, path);
}

float nonNegative(const json& j, const std::string& path) {
  if (!j.is_number() || !(j.get<double>() >= 0)) fail(path, "must be a non-negative number");
  return number(j, path);
}

int integer(const json& j, const std::string& path, int lo, int hi) {
  if (!j.is_number_integer() || j.get<long long>() < lo || j.get<long long>() > hi)
    fail(path, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return j.get<int>();
}

template <int N>
glm::vec<N, float> vec(const json& j, const std::string& path) {
  if (!j.is_array() || j.size() != N) fail(path, "must be an array of " + std::to_string(N) + " numbers");
  glm::vec<N, float> v;
  for (int i = 0; i < N; ++i) v[i] = number(j[i], child(path, size_t(i)));
  return v;
}

template <int N>
glm::vec<N, float> positiveVec(const json& j, const std::string& path) {
  auto v = vec<N>(j, path);
  for (int i = 0; i < N; ++i)
    if (!(v[i] > 0)) fail(child(path, size_t(i)), "must be a positive number");
  return v;
}

// Positions stay in double precision: a scene 100 km from the origin keeps its millimetres (the
// GPU sees them relative to the camera).
glm::dvec3 position(const json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 3) fail(path, "must be an array of 3 numbers");
  glm::dvec3 v;
  for (int i = 0; i < 3; ++i) {
    const json& e = j[i];
    if (!e.is_number()) fail(child(path, size_t(i)), "must be a number");
    v[i] = e.get<double>();
    if (!std::isfinite(v[i]) || std::fabs(v[i]) > 1e9) fail(child(path, size_t(i)), "must be a finite number within 1e9 m");
  }
  return v;
}

glm::vec3 color(const json& j, const std::string& path) {
  auto c = vec<3>(j, path);
  for (int i = 0; i < 3; ++i)
    if (c[i] < 0) fail(child(path, size_t(i)), "must be a non-negative number");
  return c;
}

std::string string(const json& j, const std::string& path) {
  if (!j.is_string()) fail(path, "must be a string");
  return j.get<std::string>();
}

template <class T>
T required(const json& obj, const char* key, const std::string& path, T (*read)(const json&, const std::string&)) {
  const json* f = field(obj, key);
  if (!f) fail(path, std::string("missing \"") + key + "\"");
  return read(*f, child(path, key));
}

template <class T>
T optional(const json& obj, const char* key, const std::string& path, T fallback,
           T (*read)(const json&, const std::string&)) {
  const json* f = field(obj, key);
  return f ? read(*f, child(path, key)) : fallback;
}

struct Loader {
  Scene& scene;
  std::filesystem::path dir;

  std::string resolve(const std::string& rel) const { return (dir / rel).lexically_normal().string(); }

  Material material(const json& j, const std::string& path, const std::string& name) {
    requireObject(j, path);
    allowOnly(j, path, {"color", "metallic", "roughness", "emissive", "transmission", "ior"});
    Material m;
    m.name = name;
    m.color = optional(j, "color", path, m.color, color);
    m.metallic = optional(j, "metallic", path, m.metallic, number);
    m.roughness = optional(j, "roughness", path, m.roughness, number);
    m.emissive = optional(j, "emissive", path, m.emissive, color);
    m.transmission = optional(j, "transmission", path, m.transmission, number);
    m.ior = optional(j, "ior", path, m.ior, number);
    if (m.transmission < 0 || m.transmission > 1) fail(child(path, "transmission"), "must be in [0, 1]");
    if (m.ior < 1 || m.ior > 4) fail(child(path, "ior"), "must be in [1, 4]");
    if (m.metallic < 0 || m.metallic > 1) fail(child(path, "metallic"), "must be in [0, 1]");
    if (m.roughness < 0 || m.roughness > 1) fail(child(path, "roughness"), "must be in [0, 1]");
    return m;
  }

  int materialRef(const json& j, const std::string& path) {
    if (j.is_string()) {
      for (size_t i = 0; i < scene.materials.size(); ++i)
        if (scene.materials[i].name == j.get<std::string>()) return int(i);
      fail(path, "no material named \"" + j.get<std::string>() + "\"");
    }
    if (!j.is_object()) fail(path, "must be a material name or a material object");
    scene.materials.push_back(material(j, path, ""));
    return int(scene.materials.size() - 1);
  }

  void shapeParams(SdfNode& n, const json& j, const std::string& p) {
    switch (n.kind) {
      case NodeKind::sphere: n.a.x = required(j, "radius", p, positive); break;
      case NodeKind::box: n.a = glm::vec4(required(j, "half_size", p, positiveVec<3>), 0); break;
      case NodeKind::round_box:
        n.a = glm::vec4(required(j, "half_size", p, positiveVec<3>), required(j, "radius", p, nonNegative));
        break;
      case NodeKind::torus:
        n.a.x = required(j, "major_radius", p, positive);
        n.a.y = required(j, "minor_radius", p, positive);
        break;
      case NodeKind::cylinder:
      case NodeKind::cone:
        n.a.x = required(j, "radius", p, positive);
        n.a.y = required(j, "half_height", p, positive);
        break;
      case NodeKind::capsule:
        n.a = glm::vec4(required(j, "a", p, vec<3>), 0);
        n.b = glm::vec4(required(j, "b", p, vec<3>), required(j, "radius", p, positive));
        break;
      case NodeKind::plane: {
        glm::vec3 normal = optional(j, "normal", p, glm::vec3(0, 1, 0), vec<3>);
        if (glm::length(normal) < 1e-6f) fail(child(p, "normal"), "must not be the zero vector");
        n.a = glm::vec4(glm::normalize(normal), optional(j, "offset", p, 0.0f, number));
        break;
      }
      case NodeKind::ellipsoid: n.a = glm::vec4(required(j, "radii", p, positiveVec<3>), 0); break;
      case NodeKind::octahedron: n.a.x = required(j, "radius", p, positive); break;
      case NodeKind::mandelbulb:
        n.a.x = optional(j, "power", p, 8.0f, positive);
        n.iterations = field(j, "iterations") ? integer(j["iterations"], child(p, "iterations"), 1, 64) : 8;
        break;
      case NodeKind::sierpinski:
        n.a.x = optional(j, "factor", p, 2.0f, positive);  // "scale" is the node's transform
        if (n.a.x <= 1) fail(child(p, "factor"), "must be greater than 1");
        n.iterations = field(j, "iterations") ? integer(j["iterations"], child(p, "iterations"), 1, 64) : 8;
        break;
      case NodeKind::julia:
        n.a = optional(j, "c", p, glm::vec4(-0.2f, 0.6f, 0.2f, 0.2f), vec<4>);
        n.iterations = field(j, "iterations") ? integer(j["iterations"], child(p, "iterations"), 1, 64) : 11;
        break;
      case NodeKind::custom:
        n.source = required(j, "glsl", p, string);
        n.b.w = optional(j, "bound_radius", p, 0.0f, nonNegative);  // 0 = unbounded
        break;
      case NodeKind::mesh: n.file = resolve(required(j, "file", p, string)); break;
      default: break;
    }
  }

  void opParams(SdfNode& n, const json& j, const std::string& p) {
    switch (n.kind) {
      case NodeKind::smooth_union:
      case NodeKind::smooth_intersect:
      case NodeKind::smooth_subtract: n.a.x = required(j, "radius", p, positive); break;
      case NodeKind::twist:
      case NodeKind::bend: n.a.x = required(j, "rate", p, number); break;
      case NodeKind::repeat: {
        n.a = glm::vec4(required(j, "period", p, vec<3>), 0);
        for (int i = 0; i < 3; ++i)
          if (n.a[i] < 0) fail(child(child(p, "period"), size_t(i)), "must be a non-negative number (0 = no repetition)");
        if (const json* c = field(j, "count")) {
          if (!c->is_array() || c->size() != 3) fail(child(p, "count"), "must be an array of 3 integers");
          for (int i = 0; i < 3; ++i) n.b[i] = float(integer((*c)[i], child(child(p, "count"), size_t(i)), 0, 100000));
        }
        break;
      }
      case NodeKind::mirror: {
        n.a = glm::vec4(1, 0, 0, 0);
        if (const json* axes = field(j, "axes")) {
          n.a = glm::vec4(0);
          if (!axes->is_string() || axes->get<std::string>().empty() ||
              axes->get<std::string>().find_first_not_of("xyz") != std::string::npos)
            fail(child(p, "axes"), "must be a string of axes, e.g. \"xz\"");
          for (char c : axes->get<std::string>()) n.a[c - 'x'] = 1;
        }
        break;
      }
      case NodeKind::elongate: n.a = glm::vec4(required(j, "h", p, vec<3>), 0); break;
      case NodeKind::round: n.a.x = required(j, "radius", p, positive); break;
      case NodeKind::onion: n.a.x = required(j, "thickness", p, positive); break;
      default: break;
    }
  }

  NodeAnimation animation(const json& j, const std::string& p) {
    requireObject(j, p);
    allowOnly(j, p, {"spin_deg_per_s", "offset", "period_s"});
    NodeAnimation a;
    a.spinDegPerS = optional(j, "spin_deg_per_s", p, a.spinDegPerS, vec<3>);
    a.offset = optional(j, "offset", p, a.offset, vec<3>);
    a.periodS = optional(j, "period_s", p, a.periodS, positive);
    if (a.offset != glm::vec3(0) && a.periodS == 0) fail(child(p, "offset"), "needs \"period_s\"");
    return a;
  }

  GameSpec::Sphere gameSphere(const json& j, const std::string& p) {
    requireObject(j, p);
    allowOnly(j, p, {"position", "radius"});
    GameSpec::Sphere s;
    s.position = required(j, "position", p, position);
    s.radius = required(j, "radius", p, positive);
    return s;
  }

  void game(const json& j, const std::string& p) {
    requireObject(j, p);
    allowOnly(j, p, {"marble", "goal", "checkpoints", "fall_y", "par_s"});
    GameSpec g;
    const json* marble = field(j, "marble");
    if (!marble) fail(p, "missing \"marble\"");
    std::string mp = child(p, "marble");
    requireObject(*marble, mp);
    allowOnly(*marble, mp, {"position", "radius", "material"});
    g.marbleStart = required(*marble, "position", mp, position);
    g.marbleRadius = optional(*marble, "radius", mp, g.marbleRadius, positive);
    if (const json* m = field(*marble, "material")) g.marbleMaterial = materialRef(*m, child(mp, "material"));
    const json* goal = field(j, "goal");
    if (!goal) fail(p, "missing \"goal\"");
    g.goal = gameSphere(*goal, child(p, "goal"));
    if (const json* c = field(j, "checkpoints")) {
      if (!c->is_array()) fail(child(p, "checkpoints"), "must be an array of {\"position\", \"radius\"}");
      for (size_t i = 0; i < c->size(); ++i) g.checkpoints.push_back(gameSphere((*c)[i], child(child(p, "checkpoints"), i)));
    }
    g.fallY = optional(j, "fall_y", p, float(g.fallY), number);
    g.parTimeS = optional(j, "par_s", p, g.parTimeS, positive);
    if (g.marbleStart.y - g.marbleRadius <= g.fallY) fail(child(mp, "position"), "is below fall_y");
    scene.game = g;
  }

  SdfNode node(const json& j, const std::string& p) {
    requireObject(j, p);
    SdfNode n;
    n.path = p;
    const json* shape = field(j, "shape");
    const json* op = field(j, "op");
    if (bool(shape) == bool(op)) fail(p, "a node needs exactly one of \"shape\" or \"op\"");
    std::string kindKey = shape ? "shape" : "op";
    std::string name = string(shape ? *shape : *op, child(p, kindKey));
    if (!nodeKindFromName(name, &n.kind) || (nodeClass(n.kind) == NodeClass::shape) != bool(shape))
      fail(child(p, kindKey), "unknown " + kindKey + " \"" + name + "\"");

    n.position = optional(j, "position", p, n.position, position);
    n.rotationDeg = optional(j, "rotation_deg", p, n.rotationDeg, vec<3>);
    n.scale = optional(j, "scale", p, n.scale, positive);
    if (const json* m = field(j, "material")) n.material = materialRef(*m, child(p, "material"));
    if (const json* a = field(j, "animate")) n.animation = animation(*a, child(p, "animate"));
    if (const json* nm = field(j, "name")) n.name = string(*nm, child(p, "name"));

    static const std::set<std::string> common = {"shape", "op", "position", "rotation_deg", "scale", "material",
                                                 "children", "name", "animate"};
    static const std::map<NodeKind, std::set<std::string>> extra = {
        {NodeKind::sphere, {"radius"}}, {NodeKind::box, {"half_size"}}, {NodeKind::round_box, {"half_size", "radius"}},
        {NodeKind::torus, {"major_radius", "minor_radius"}}, {NodeKind::cylinder, {"radius", "half_height"}},
        {NodeKind::capsule, {"a", "b", "radius"}}, {NodeKind::cone, {"radius", "half_height"}},
        {NodeKind::plane, {"normal", "offset"}}, {NodeKind::ellipsoid, {"radii"}}, {NodeKind::octahedron, {"radius"}},
        {NodeKind::mandelbulb, {"power", "iterations"}}, {NodeKind::sierpinski, {"factor", "iterations"}},
        {NodeKind::julia, {"c", "iterations"}}, {NodeKind::mesh, {"file"}}, {NodeKind::custom, {"glsl", "bound_radius"}},
        {NodeKind::smooth_union, {"radius"}}, {NodeKind::smooth_intersect, {"radius"}},
        {NodeKind::smooth_subtract, {"radius"}}, {NodeKind::twist, {"rate"}}, {NodeKind::bend, {"rate"}},
        {NodeKind::repeat, {"period", "count"}}, {NodeKind::mirror, {"axes"}}, {NodeKind::elongate, {"h"}},
        {NodeKind::round, {"radius"}}, {NodeKind::onion, {"thickness"}}};
    for (auto& [k, v] : j.items()) {
      auto it = extra.find(n.kind);
      if (!common.count(k) && (it == extra.end() || !it->second.count(k))) fail(child(p, k), "unknown key");
    }

    if (nodeClass(n.kind) == NodeClass::shape) {
      if (field(j, "children")) fail(child(p, "children"), "a shape has no children");
      shapeParams(n, j, p);
      return n;
    }
    opParams(n, j, p);
    const json* kids = field(j, "children");
    if (!kids) fail(p, "missing \"children\"");
    if (!kids->is_array() || kids->empty()) fail(child(p, "children"), "must be a non-empty array of nodes");
    if (nodeClass(n.kind) == NodeClass::domain && kids->size() != 1)
      fail(child(p, "children"), "operator \"" + name + "\" takes exactly one child");
    for (size_t i = 0; i < kids->size(); ++i) n.children.push_back(node((*kids)[i], child(child(p, "children"), i)));
    return n;
  }

  void camera(const json& j, const std::string& p) {
    requireObject(j, p);
    allowOnly(j, p, {"position", "target", "up", "fov_y_deg", "near", "far"});
    Camera& c = scene.camera;
    c.position = optional(j, "position", p, c.position, position);
    c.target = optional(j, "target", p, c.target, position);
    c.up = optional(j, "up", p, c.up, vec<3>);
    c.fovYDeg = optional(j, "fov_y_deg", p, c.fovYDeg, positive);
    c.near = optional(j, "near", p, c.near, positive);
    c.far = optional(j, "far", p, c.far, positive);
    if (c.fovYDeg >= 179) fail(child(p, "fov_y_deg"), "must be below 179");
    if (c.far <= c.near) fail(child(p, "far"), "must be greater than near");
    glm::vec3 forward = c.target - c.position;
    if (glm::length(forward) < 1e-6f) fail(child(p, "target"), "must differ from the position");
    if (glm::length(glm::cross(forward, c.up)) < 1e-6f * glm::length(forward) * glm::length(c.up))
      fail(child(p, "up"), "must not be parallel to the view direction");
  }

  Light light(const json& j, const std::string& p) {
    requireObject(j, p);
    allowOnly(j, p, {"type", "direction", "position", "color", "intensity", "radius"});
    Light l;
    std::string type = required(j, "type", p, string);
    if (type == "directional") {
      l.type = Light::Type::directional;
      l.direction = required(j, "direction", p, vec<3>);
      if (glm::length(l.direction) < 1e-6f) fail(child(p, "direction"), "must not be the zero vector");
      if (std::fabs(glm::length(l.direction) - 1.0f) > 1e-6f) l.direction = glm::normalize(l.direction);  // saved ones stay as they are
      l.radius = optional(j, "radius", p, 0.02f, nonNegative);  // angular radius in radians
    } else if (type == "point") {
      l.type = Light::Type::point;
      l.position = required(j, "position", p, position);
      l.radius = optional(j, "radius", p, l.radius, nonNegative);
    } else {
      fail(child(p, "type"), "unknown light type \"" + type + "\" (directional or point)");
    }
    l.color = optional(j, "color", p, l.color, color);
    l.intensity = optional(j, "intensity", p, l.intensity, nonNegative);
    return l;
  }

  void sky(const json& j, const std::string& p) {
    requireObject(j, p);
    allowOnly(j, p, {"type", "zenith", "horizon", "ground", "faces", "intensity"});
    Sky& s = scene.sky;
    std::string type = optional(j, "type", p, std::string("gradient"), string);
    s.zenith = optional(j, "zenith", p, s.zenith, color);
    s.horizon = optional(j, "horizon", p, s.horizon, color);
    s.ground = optional(j, "ground", p, s.ground, color);
    s.intensity = optional(j, "intensity", p, s.intensity, nonNegative);
    if (type == "gradient") {
      s.type = Sky::Type::gradient;
    } else if (type == "cubemap") {
      s.type = Sky::Type::cubemap;
      const json* faces = field(j, "faces");
      if (!faces) fail(p, "missing \"faces\"");
      if (!faces->is_array() || faces->size() != 6)
        fail(child(p, "faces"), "must be an array of 6 image paths (+x -x +y -y +z -z)");
      for (size_t i = 0; i < 6; ++i) s.faces[i] = resolve(string((*faces)[i], child(child(p, "faces"), i)));
    } else {
      fail(child(p, "type"), "unknown sky type \"" + type + "\" (gradient or cubemap)");
    }
  }

  void settings(const json& j, const std::string& p) {
    requireObject(j, p);
    for (auto& [k, v] : j.items()) {
      std::string text = v.is_string() ? v.get<std::string>() : v.dump();
      if (Status e = setSetting(scene.settings, k, text)) fail(child(p, k), e->what);
    }
  }

  void load(const json& root) {
    requireObject(root, "");
    allowOnly(root, "", {"camera", "lights", "sky", "materials", "sdf", "meshes", "volumes", "settings", "game"});
    scene.materials.push_back(Material{"default", glm::vec3(0.8f), 0, 0.5f, glm::vec3(0)});
    if (const json* c = field(root, "camera")) camera(*c, "/camera");
    if (const json* l = field(root, "lights")) {
      if (!l->is_array()) fail("/lights", "must be an array");
      for (size_t i = 0; i < l->size(); ++i) scene.lights.push_back(light((*l)[i], child("/lights", i)));
    }
    if (const json* s = field(root, "sky")) sky(*s, "/sky");
    if (const json* m = field(root, "materials")) {
      requireObject(*m, "/materials");
      for (auto& [name, v] : m->items()) scene.materials.push_back(material(v, child("/materials", name), name));
    }
    if (const json* s = field(root, "sdf")) {
      if (!s->is_array()) fail("/sdf", "must be an array of nodes");
      for (size_t i = 0; i < s->size(); ++i) scene.sdf.push_back(node((*s)[i], child("/sdf", i)));
    }
    if (const json* m = field(root, "meshes")) {
      if (!m->is_array()) fail("/meshes", "must be an array");
      for (size_t i = 0; i < m->size(); ++i) {
        std::string p = child("/meshes", i);
        const json& e = (*m)[i];
        requireObject(e, p);
        allowOnly(e, p, {"file", "position", "rotation_deg", "scale"});
        MeshInstance mi;
        mi.file = resolve(required(e, "file", p, string));
        mi.position = optional(e, "position", p, mi.position, position);
        mi.rotationDeg = optional(e, "rotation_deg", p, mi.rotationDeg, vec<3>);
        mi.scale = optional(e, "scale", p, mi.scale, positive);
        scene.meshes.push_back(mi);
      }
    }
    if (const json* v = field(root, "volumes")) {
      if (!v->is_array()) fail("/volumes", "must be an array");
      for (size_t i = 0; i < v->size(); ++i) {
        std::string p = child("/volumes", i);
        const json& e = (*v)[i];
        requireObject(e, p);
        allowOnly(e, p, {"file", "grid", "position", "rotation_deg", "scale", "density", "albedo", "phase_g"});
        VolumeInstance vi;
        vi.file = resolve(required(e, "file", p, string));
        vi.grid = optional(e, "grid", p, vi.grid, string);
        vi.position = optional(e, "position", p, vi.position, position);
        vi.rotationDeg = optional(e, "rotation_deg", p, vi.rotationDeg, vec<3>);
        vi.scale = optional(e, "scale", p, vi.scale, positive);
        vi.density = optional(e, "density", p, vi.density, nonNegative);
        vi.albedo = optional(e, "albedo", p, vi.albedo, nonNegative);
        if (vi.albedo > 1) fail(p + "/albedo", "must be in [0, 1]");
        vi.phaseG = optional(e, "phase_g", p, vi.phaseG, number);
        if (!(std::fabs(vi.phaseG) < 1)) fail(p + "/phase_g", "must be in (-1, 1)");
        scene.volumes.push_back(vi);
      }
    }
    if (const json* s = field(root, "settings")) settings(*s, "/settings");
    if (const json* g = field(root, "game")) game(*g, "/game");
  }
};

// Line and column of a byte offset, for JSON syntax errors.
std::string lineOf(const std::string& text, size_t offset) {
  size_t line = 1, col = 1;
  for (size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') ++line, col = 1;
    else ++col;
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(col);
}

}  // namespace

Expected<Scene> parseScene(const std::string& text, const std::string& path) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    std::string what = e.what();
    size_t pos = what.find("syntax error");
    return Error{path, lineOf(text, e.byte > 0 ? e.byte - 1 : 0),
                 "invalid JSON: " + (pos == std::string::npos ? what : what.substr(pos))};
  } catch (const json::exception& e) {  // e.g. out_of_range for 1e999
    std::string what = e.what();
    size_t end = what.find("] ");
    return Error{path, "", "invalid JSON: " + (end == std::string::npos ? what : what.substr(end + 2))};
  }
  Scene scene;
  scene.path = path;
  try {
    Loader{scene, std::filesystem::path(path).parent_path()}.load(root);
  } catch (const LoadError& e) {
    return Error{path, e.where, e.what};
  } catch (const std::exception& e) {  // nlohmann type errors we did not foresee
    return Error{path, "", e.what()};
  }
  return scene;
}

Expected<Scene> loadScene(const std::string& path) {
  auto text = readTextFile(path);
  if (!text) return text.error();
  return parseScene(*text, path);
}

namespace {
// The shortest decimal that reads back as the same float: 0.05, not 0.05000000074505806.
double shortest(float v) {
  char buf[32];
  auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
  return std::strtod(std::string(buf, end).c_str(), nullptr);
}
ojson toJson(glm::vec3 v) { return ojson::array({shortest(v.x), shortest(v.y), shortest(v.z)}); }
ojson toJson(glm::dvec3 v) { return ojson::array({v.x, v.y, v.z}); }
ojson toJson(float v) { return shortest(v); }
// Paths are written relative to the scene file, as they are read.
std::string relativePath(const Scene& scene, const std::string& file) {
  if (scene.path.empty()) return file;
  auto dir = std::filesystem::path(scene.path).parent_path();
  auto rel = std::filesystem::path(file).lexically_relative(dir);
  return rel.empty() ? file : rel.string();
}

ojson materialJson(const Material& m) {
  ojson j = {{"color", toJson(m.color)}};
  if (m.metallic != 0) j["metallic"] = toJson(m.metallic);
  j["roughness"] = toJson(m.roughness);
  if (m.emissive != glm::vec3(0)) j["emissive"] = toJson(m.emissive);
  if (m.transmission != 0) j["transmission"] = toJson(m.transmission), j["ior"] = toJson(m.ior);
  return j;
}

// A node's (or the marble's) material: its name, or the unnamed material written in place.
ojson materialRefJson(const Scene& scene, int index) {
  const Material& m = scene.materials[index];
  return m.name.empty() ? materialJson(m) : ojson(m.name);
}

ojson sphereJson(const GameSpec::Sphere& s) { return {{"position", toJson(s.position)}, {"radius", toJson(s.radius)}}; }

ojson nodeToJson(const Scene& scene, const SdfNode& n) {
  ojson j;
  if (!n.name.empty()) j["name"] = n.name;
  j[nodeClass(n.kind) == NodeClass::shape ? "shape" : "op"] = std::string(nodeKindName(n.kind));
  if (n.position != glm::dvec3(0)) j["position"] = toJson(n.position);
  if (n.rotationDeg != glm::vec3(0)) j["rotation_deg"] = toJson(n.rotationDeg);
  if (n.scale != 1) j["scale"] = toJson(n.scale);
  if (n.material >= 0) j["material"] = materialRefJson(scene, n.material);
  if (n.animation.any()) {
    ojson& a = j["animate"];
    if (n.animation.spinDegPerS != glm::vec3(0)) a["spin_deg_per_s"] = toJson(n.animation.spinDegPerS);
    if (n.animation.periodS > 0) a["offset"] = toJson(n.animation.offset), a["period_s"] = toJson(n.animation.periodS);
  }
  glm::vec3 a(n.a);
  switch (n.kind) {
    case NodeKind::sphere: case NodeKind::octahedron: j["radius"] = toJson(n.a.x); break;
    case NodeKind::box: j["half_size"] = toJson(a); break;
    case NodeKind::round_box: j["half_size"] = toJson(a); j["radius"] = toJson(n.a.w); break;
    case NodeKind::torus: j["major_radius"] = toJson(n.a.x); j["minor_radius"] = toJson(n.a.y); break;
    case NodeKind::cylinder: case NodeKind::cone: j["radius"] = toJson(n.a.x); j["half_height"] = toJson(n.a.y); break;
    case NodeKind::capsule: j["a"] = toJson(a); j["b"] = toJson(glm::vec3(n.b)); j["radius"] = toJson(n.b.w); break;
    case NodeKind::plane: j["normal"] = toJson(a); j["offset"] = toJson(n.a.w); break;
    case NodeKind::ellipsoid: j["radii"] = toJson(a); break;
    case NodeKind::mandelbulb: j["power"] = toJson(n.a.x); j["iterations"] = n.iterations; break;
    case NodeKind::sierpinski: j["factor"] = toJson(n.a.x); j["iterations"] = n.iterations; break;
    case NodeKind::julia: j["c"] = {n.a.x, n.a.y, n.a.z, toJson(n.a.w)}; j["iterations"] = n.iterations; break;
    case NodeKind::custom: j["glsl"] = n.source; if (n.b.w > 0) j["bound_radius"] = toJson(n.b.w); break;
    case NodeKind::mesh: j["file"] = relativePath(scene, n.file); break;
    case NodeKind::smooth_union: case NodeKind::smooth_intersect: case NodeKind::smooth_subtract:
    case NodeKind::round: j["radius"] = toJson(n.a.x); break;
    case NodeKind::twist: case NodeKind::bend: j["rate"] = toJson(n.a.x); break;
    case NodeKind::repeat: j["period"] = toJson(a); if (n.b != glm::vec4(0)) j["count"] = {int(n.b.x), int(n.b.y), int(n.b.z)}; break;
    case NodeKind::mirror: { std::string axes; for (int i = 0; i < 3; ++i) if (n.a[i] > 0) axes += char('x' + i); j["axes"] = axes; break; }
    case NodeKind::elongate: j["h"] = toJson(a); break;
    case NodeKind::onion: j["thickness"] = toJson(n.a.x); break;
    default: break;
  }
  if (!n.children.empty()) {
    j["children"] = ojson::array();
    for (const SdfNode& c : n.children) j["children"].push_back(nodeToJson(scene, c));
  }
  return j;
}
}  // namespace

static std::string readableJson(const ojson& j);

std::string sceneToJson(const Scene& s) {
  ojson j;
  const Camera& c = s.camera;
  j["camera"] = {{"position", toJson(c.position)}, {"target", toJson(c.target)}, {"up", toJson(c.up)},
                 {"fov_y_deg", toJson(c.fovYDeg)}, {"near", toJson(c.near)}, {"far", toJson(c.far)}};
  j["lights"] = ojson::array();
  for (const Light& l : s.lights) {
    ojson lj;
    if (l.type == Light::Type::directional) lj["type"] = "directional", lj["direction"] = toJson(l.direction);
    else lj["type"] = "point", lj["position"] = toJson(l.position);
    lj["color"] = toJson(l.color), lj["intensity"] = toJson(l.intensity), lj["radius"] = toJson(l.radius);
    j["lights"].push_back(lj);
  }
  j["sky"] = {{"type", s.sky.type == Sky::Type::gradient ? "gradient" : "cubemap"}, {"zenith", toJson(s.sky.zenith)},
              {"horizon", toJson(s.sky.horizon)}, {"ground", toJson(s.sky.ground)}, {"intensity", toJson(s.sky.intensity)}};
  if (s.sky.type == Sky::Type::cubemap)
    for (const std::string& f : s.sky.faces) j["sky"]["faces"].push_back(relativePath(s, f));
  j["materials"] = ojson::object();
  for (size_t i = 1; i < s.materials.size(); ++i) {
    const Material& m = s.materials[i];
    if (m.name.empty()) continue;
    j["materials"][m.name] = materialJson(m);
  }
  j["sdf"] = ojson::array();
  for (const SdfNode& n : s.sdf) j["sdf"].push_back(nodeToJson(s, n));
  for (const MeshInstance& m : s.meshes) {
    ojson mj = {{"file", relativePath(s, m.file)}, {"position", toJson(m.position)}};
    if (m.rotationDeg != glm::vec3(0)) mj["rotation_deg"] = toJson(m.rotationDeg);
    if (m.scale != 1) mj["scale"] = toJson(m.scale);
    j["meshes"].push_back(mj);
  }
  for (const VolumeInstance& v : s.volumes) {
    ojson vj = {{"file", relativePath(s, v.file)}, {"position", toJson(v.position)}, {"density", toJson(v.density)},
               {"albedo", toJson(v.albedo)}, {"phase_g", toJson(v.phaseG)}};
    if (!v.grid.empty()) vj["grid"] = v.grid;
    if (v.rotationDeg != glm::vec3(0)) vj["rotation_deg"] = toJson(v.rotationDeg);
    if (v.scale != 1) vj["scale"] = toJson(v.scale);
    j["volumes"].push_back(vj);
  }
  if (s.game) {
    const GameSpec& g = *s.game;
    ojson& gj = j["game"];
    gj["marble"] = {{"position", toJson(g.marbleStart)}, {"radius", toJson(g.marbleRadius)}};
    if (g.marbleMaterial >= 0) gj["marble"]["material"] = materialRefJson(s, g.marbleMaterial);
    gj["goal"] = sphereJson(g.goal);
    for (const GameSpec::Sphere& c : g.checkpoints) gj["checkpoints"].push_back(sphereJson(c));
    gj["fall_y"] = g.fallY;
    if (g.parTimeS > 0) gj["par_s"] = toJson(g.parTimeS);
  }
  j["settings"] = ojson::object();
  RenderSettings defaults;
  for (const SettingInfo& info : settingsTable())
    if (getSetting(s.settings, info.key) != getSetting(defaults, info.key))
      j["settings"][info.key] = getSetting(s.settings, info.key);
  return readableJson(j) + "\n";
}

namespace {
bool scalar(const ojson& j) { return !j.is_object() && !j.is_array(); }
bool flat(const ojson& j) {  // scalars, or an array of scalars
  if (scalar(j)) return true;
  if (!j.is_array()) return false;
  for (const ojson& e : j)
    if (!scalar(e)) return false;
  return true;
}
std::string oneLine(const ojson& j) {
  if (j.is_number_float() && std::fabs(j.get<double>()) < 1e15 && j.get<double>() == std::floor(j.get<double>()))
    return std::to_string((long long)j.get<double>());  // 2, not 2.0
  if (scalar(j)) return j.dump();
  std::string s = j.is_array() ? "[" : "{ ";
  bool first = true;
  if (j.is_array())
    for (const ojson& e : j) s += (first ? "" : ", ") + oneLine(e), first = false;
  else
    for (auto& [k, v] : j.items()) s += (first ? "" : ", ") + ojson(k).dump() + ": " + oneLine(v), first = false;
  return s + (j.is_array() ? "]" : " }");
}
// `column`: where the value starts on its line.
void write(const ojson& j, int indent, size_t column, std::string& out) {
  constexpr size_t kLine = 120;  // columns, the indent included
  std::string pad(indent, ' '), inner(indent + 2, ' ');
  bool small = true;  // an object of flat values, or an array of flat values, that fits a line
  if (j.is_object() || j.is_array())
    for (const ojson& e : j) small = small && flat(e);
  std::string line = oneLine(j);
  if (scalar(j) || (small && column + line.size() + 1 <= kLine) || j.empty()) {  // (+1: a comma)
    out += j.empty() ? (j.is_array() ? "[]" : j.is_object() ? "{}" : line) : line;
    return;
  }
  out += j.is_array() ? "[\n" : "{\n";
  size_t i = 0;
  if (j.is_array()) {
    for (const ojson& e : j) {
      out += inner;
      write(e, indent + 2, inner.size(), out);
      out += ++i < j.size() ? ",\n" : "\n";
    }
  } else {
    for (auto& [k, v] : j.items()) {
      std::string key = inner + ojson(k).dump() + ": ";
      out += key;
      write(v, indent + 2, key.size(), out);
      out += ++i < j.size() ? ",\n" : "\n";
    }
  }
  out += pad + (j.is_array() ? "]" : "}");
}
}  // namespace

static std::string readableJson(const ojson& j) {
  std::string out;
  write(j, 0, 0, out);
  return out;
}

}  // namespace hybrid
