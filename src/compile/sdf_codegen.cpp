#include "compile/sdf_codegen.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace hybrid {

namespace {

std::string fn(char prefix, int node) {
  std::string name(1, prefix);
  return name += std::to_string(node);
}
std::string num(float v) {
  std::ostringstream s;
  s.precision(9);
  s << v;
  std::string t = s.str();
  if (t.find_first_of(".e") == std::string::npos) t += ".0";
  return t;
}

// A culled root's code is a *structure*: one function per node taking the root's parameter base
// `b`, reading CP() (the parameter texel buffer); every root whose code reads alike shares it.
struct StructureContext {
  bool active = false;
  int root = 0, base = 0;  // the root's node index and first parameter slot
};

struct Generator {
  const SdfProgram& prog;
  int minCulled;
  std::ostringstream out;
  GeneratedMap result;
  StructureContext structure;

  std::string P(int slot) const {
    if (!structure.active) return (prog.dynamic(slot) ? "PD[" : "P[") + std::to_string(slot) + "]";
    return "CP(b + " + std::to_string(slot - structure.base) + ")";
  }
  // Structure functions are named with '@' for the structure's number until their text is compared.
  std::string name(char prefix, int node) const {
    if (!structure.active) return fn(prefix, node);
    std::string s(1, prefix);
    return s += "s@_" + std::to_string(node - structure.root);
  }
  std::string params() const { return structure.active ? "(vec3 p, int b)" : "(vec3 p)"; }
  std::string call(char prefix, int node, const std::string& arg) const {
    return name(prefix, node) + "(" + arg + (structure.active ? ", b)" : ")");
  }
  std::string transform(int slot) const {
    if (!structure.active) return (prog.dynamic(slot) ? "XFD(" : "XF(") + std::to_string(slot) + ", p)";
    return "XFC(b + " + std::to_string(slot - structure.base) + ", p)";
  }

  std::string shapeCall(const FlatNode& n, int index) {
    std::string a = n.slots.a >= 0 ? P(n.slots.a) : "";
    std::string it = std::to_string(n.iterations);
    switch (n.kind) {
      case NodeKind::sphere: return "sdSphere(q, " + a + ".x)";
      case NodeKind::box: return "sdBox(q, " + a + ".xyz)";
      case NodeKind::round_box: return "sdRoundBox(q, " + a + ".xyz, " + a + ".w)";
      case NodeKind::torus: return "sdTorus(q, " + a + ".x, " + a + ".y)";
      case NodeKind::cylinder: return "sdCylinder(q, " + a + ".x, " + a + ".y)";
      case NodeKind::capsule: return "sdCapsule(q, " + a + ".xyz, " + P(n.slots.b) + ".xyz, " + P(n.slots.b) + ".w)";
      case NodeKind::cone: return "sdCone(q, " + a + ".x, " + a + ".y)";
      case NodeKind::plane: return "sdPlane(q, " + a + ".xyz, " + a + ".w)";
      case NodeKind::ellipsoid: return "sdEllipsoid(q, " + a + ".xyz)";
      case NodeKind::octahedron: return "sdOctahedron(q, " + a + ".x)";
      case NodeKind::mandelbulb: return "sdMandelbulb(q, " + a + ".x, " + it + ")";
      case NodeKind::sierpinski: return "sdSierpinski(q, " + a + ".x, " + it + ")";
      case NodeKind::julia: return "sdJulia(q, " + a + ", " + it + ")";
      case NodeKind::custom: return fn('c', index) + "(q)";
      case NodeKind::mesh: return "meshOperandDistance(q, " + it + ")";  // lib/brick_field.glsl
      default: return "1e30";
    }
  }

  static bool isFractal(NodeKind k) {
    return k == NodeKind::mandelbulb || k == NodeKind::sierpinski || k == NodeKind::julia;
  }

  // The body of node `index` in distance form (material = false) or (distance, material) form.
  void node(int index, bool material) {
    const FlatNode& n = prog.nodes[index];
    int o = n.slots.base;
    const char* type = material ? "vec2" : "float";
    char self = material ? 'm' : 'n';
    auto kid = [&](size_t i, const std::string& arg) { return call(self, n.children[i], arg); };
    std::string S = P(o + 3);
    // The transform's class is structure (sdf_program.h); its values stay in P[].
    std::string sc = n.xform == XformClass::general ? " * " + S + ".x" : "";
    if (n.xform == XformClass::translate)
      out << type << " " << name(self, index) << params() << " {\n  vec3 q = p + vec3(" << P(o) << ".w, " << P(o + 1)
          << ".w, " << P(o + 2) << ".w);\n";
    else
      out << type << " " << name(self, index) << params() << " {\n  vec3 q = " << transform(o) << ";\n";

    if (material && nodeClass(n.kind) == NodeClass::shape) {
      out << "  return vec2(" << call('n', index, "p") << ", " << S << ".z);\n}\n";
      return;
    }
    switch (n.kind) {
      case NodeKind::op_union: case NodeKind::op_intersect: case NodeKind::op_subtract:
      case NodeKind::smooth_union: case NodeKind::smooth_intersect: case NodeKind::smooth_subtract: {
        std::string k = n.slots.a >= 0 ? P(n.slots.a) + ".x" : "";
        out << "  " << type << " d = " << kid(0, "q") << ";\n";
        for (size_t i = 1; i < n.children.size(); ++i) {
          if (!material) {
            std::string c = kid(i, "q");
            switch (n.kind) {
              case NodeKind::op_union: out << "  d = min(d, " << c << ");\n"; break;
              case NodeKind::op_intersect: out << "  d = max(d, " << c << ");\n"; break;
              case NodeKind::op_subtract: out << "  d = max(d, -" << c << ");\n"; break;
              case NodeKind::smooth_union: out << "  d = sminPoly(d, " << c << ", " << k << ");\n"; break;
              case NodeKind::smooth_intersect: out << "  d = -sminPoly(-d, -" << c << ", " << k << ");\n"; break;
              default: out << "  d = -sminPoly(-d, " << c << ", " << k << ");\n"; break;
            }
            continue;
          }
          out << "  { vec2 e = " << kid(i, "q") << ";\n";
          switch (n.kind) {
            case NodeKind::op_union: out << "    if (e.x < d.x) d = e; }\n"; break;
            case NodeKind::op_intersect: out << "    if (e.x > d.x) d = e; }\n"; break;
            case NodeKind::op_subtract: out << "    if (-e.x > d.x) d = vec2(-e.x, e.y); }\n"; break;
            case NodeKind::smooth_union:
              out << "    d = vec2(sminPoly(d.x, e.x, " << k << "), sminWeight(d.x, e.x, " << k
                  << ") > 0.5 ? e.y : d.y); }\n";
              break;
            case NodeKind::smooth_intersect:
              out << "    d = vec2(-sminPoly(-d.x, -e.x, " << k << "), sminWeight(-d.x, -e.x, " << k
                  << ") > 0.5 ? e.y : d.y); }\n";
              break;
            default:
              out << "    d = vec2(-sminPoly(-d.x, e.x, " << k << "), sminWeight(-d.x, e.x, " << k
                  << ") > 0.5 ? e.y : d.y); }\n";
              break;
          }
        }
        out << (material ? "  return vec2(d.x" + sc + ", d.y);\n}\n" : "  return d" + sc + ";\n}\n");
        return;
      }
      case NodeKind::twist: case NodeKind::bend: {
        // max() of two lower bounds: the warped child over the warp's Lipschitz bound where the
        // segment to the surface can reach (axis distance rho), and the distance to the bound. Both
        // are continuous, so soft shadows see no ring where one takes over from the other.
        bool twist = n.kind == NodeKind::twist;
        std::string C = P(n.slots.c), rate = P(n.slots.a) + ".x";
        out << "  float db = length(q - " << C << ".xyz) - " << C << ".w;\n";
        out << "  if (db > " << C << ".w) return " << (material ? "vec2(db" + sc + ", " + S + ".z)" : "db" + sc)
            << ";  // far away: the bound alone\n";
        out << "  float rho = max(length(" << (twist ? "q.xz" : "q.xy") << "), " << S << ".w);\n";
        out << "  float L = " << (twist ? "twistLipschitz(" : "bendLipschitz(") << rate << ", rho);\n";
        out << "  " << type << " d = " << kid(0, std::string(twist ? "twistY" : "bendX") + "(q, " + rate + ")") << ";\n";
        out << (material ? "  return vec2(max(d.x / L, db)" + sc + ", d.y);\n}\n"
                         : "  return max(d / L, db)" + sc + ";\n}\n");
        return;
      }
      case NodeKind::repeat: { repeat(n, material); return; }
      case NodeKind::mirror:
        out << "  " << type << " d = " << kid(0, "mix(q, abs(q), " + P(n.slots.a) + ".xyz)") << ";\n";
        break;
      case NodeKind::elongate:
        out << "  vec3 h = " << P(n.slots.a) << ".xyz;\n  " << type << " d = " << kid(0, "q - clamp(q, -h, h)") << ";\n";
        break;
      case NodeKind::round:
        out << "  " << type << " d = " << kid(0, "q") << ";\n  d" << (material ? ".x" : "") << " -= " << P(n.slots.a) << ".x;\n";
        break;
      case NodeKind::onion: {
        std::string dx = material ? "d.x" : "d";
        out << "  " << type << " d = " << kid(0, "q") << ";\n  " << dx << " = abs(" << dx << ") - " << P(n.slots.a) << ".x;\n";
        break;
      }
      default: {  // shapes, distance form
        if (isFractal(n.kind)) {  // iterating far from the set is wasted work: step to its bound
          float r = prog.bounds[index].radius / prog.nodes[index].source->scale;
          out << "  float db = length(q) - " << num(r) << ";\n  if (db > " << num(0.1f * r) << ") return db" << sc << ";\n";
        }
        out << "  SDF_COUNT_EVAL;\n  return " << shapeCall(n, index) << sc << ";\n}\n";
        return;
      }
    }
    out << (material ? "  return vec2(d.x" + sc + ", d.y);\n}\n" : "  return d" + sc + ";\n}\n");
  }

  // Repetition: the own cell (and its neighbours when the child reaches into them), plus a bound
  // on every instance not evaluated, so the march never steps into a neighbour (sdf_shapes.h).
  void repeat(const FlatNode& n, bool material) {
    const glm::vec4& period = prog.params[n.slots.a];
    std::string A = P(n.slots.a), B = P(n.slots.b), C = P(n.slots.c), S = P(n.slots.base + 3);
    std::string sc = n.xform == XformClass::general ? " * " + S + ".x" : "";
    const char* ax[] = {"x", "y", "z"};
    out << "  vec3 per = " << A << ".xyz, cnt = " << B << ".xyz;\n  vec3 id = vec3(0.0);\n";
    for (int i = 0; i < 3; ++i)
      if (period[i] > 0) out << "  id." << ax[i] << " = repeatCell(q." << ax[i] << ", per." << ax[i] << ", cnt." << ax[i] << ");\n";
    out << "  vec3 r = q - per * id;\n";
    bool neighbours = n.repeatMode == RepeatMode::neighbours;
    std::string k = neighbours ? "2.0" : "1.0";
    out << "  vec3 o = vec3(1e18), g = abs(r - " << C << ".xyz);\n";
    for (int i = 0; i < 3; ++i)
      if (period[i] > 0) {
        std::string args = "(r." + std::string(ax[i]) + ", " + C + "." + ax[i] + ", per." + ax[i] + ", cnt." + ax[i] +
                           ", id." + ax[i] + ", ";
        out << "  o." << ax[i] << " = repeatNeighbour" << args << k << ");\n";
        if (neighbours) out << "  g." << ax[i] << " = min(g." << ax[i] << ", repeatNeighbour" << args << "1.0));\n";
      }
    out << "  float others = repeatBound(o, g, " << C << ".w);\n";
    char self = material ? 'm' : 'n';
    auto child = [&](const std::string& arg) { return call(self, n.children[0], arg); };
    if (!neighbours) {
      if (material) out << "  vec2 d = " << child("r") << ";\n  d.x = min(d.x, others);\n";
      else out << "  float d = min(" << child("r") << ", others);\n";
    } else {
      out << (material ? "  vec2 d = vec2(others, " + S + ".z);\n" : "  float d = others;\n");
      for (int i = 0; i < 3; ++i)
        out << "  for (int k" << ax[i] << " = " << (period[i] > 0 ? "-1" : "0") << "; k" << ax[i] << " <= "
            << (period[i] > 0 ? "1" : "0") << "; ++k" << ax[i] << ")\n";
      out << "  {\n    vec3 kk = vec3(kx, ky, kz);\n"
          << "    if (!repeatHas(id.x + kk.x, cnt.x) || !repeatHas(id.y + kk.y, cnt.y) || !repeatHas(id.z + kk.z, cnt.z)) continue;\n";
      if (material) out << "    vec2 e = " << child("r - per * kk") << ";\n    if (e.x < d.x) d = e;\n  }\n";
      else out << "    d = min(d, " << child("r - per * kk") << ");\n  }\n";
    }
    out << (material ? "  return vec2(d.x" + sc + ", d.y);\n}\n" : "  return d" + sc + ";\n}\n");
  }

  // The node functions of a subtree, parents last (children have larger indices).
  void subtree(int first, int end) {
    for (int i = end - 1; i >= first; --i) node(i, false);
    for (int i = end - 1; i >= first; --i) node(i, true);
  }

  static bool plainShape(NodeKind k) {
    return nodeClass(k) == NodeClass::shape && !isFractal(k) && k != NodeKind::custom && k != NodeKind::mesh &&
           k != NodeKind::plane;
  }

  // The structure of lone plain shapes: the shape's formula picked by the list entry's tag (a
  // select among the kinds present, no branch), its transform and scale read like any node's.
  void loneShapes(const std::vector<NodeKind>& kinds) {
    FlatNode probe;
    probe.slots = {0, 4, 5, -1};
    out << "float ns0_0(vec3 p, int entry) {\n  int b = entry & " << ((1 << GeneratedMap::kTagShift) - 1)
        << ", kind = entry >> " << GeneratedMap::kTagShift << ";\n  vec3 q = XFC(b, p);\n  float d = 1e30;\n"
        << "  SDF_COUNT_EVAL;\n";
    structure = {true, 0, 0};
    for (size_t i = 0; i < kinds.size(); ++i) {
      probe.kind = kinds[i];
      out << "  d = kind == " << i << " ? " << shapeCall(probe, 0) << " : d;\n";
    }
    structure = {};
    out << "  return d * CP(b + 3).x;\n}\n"
        << "vec2 ms0_0(vec3 p, int entry) {\n  return vec2(ns0_0(p, entry), CP((entry & "
        << ((1 << GeneratedMap::kTagShift) - 1) << ") + 3).z);\n}\n";
  }

  // Every bounded root goes into the culling grid once there are enough of them to pay for its
  // loops; roots that read alike share one structure (their code, numbered by first use).
  void structures(const std::vector<int>& culled, const std::vector<int>& ends) {
    std::map<std::string, int> ids;
    std::vector<NodeKind> kinds;
    for (int k : culled) {
      const FlatNode& n = prog.nodes[prog.roots[k]];
      if (plainShape(n.kind) && std::find(kinds.begin(), kinds.end(), n.kind) == kinds.end()) kinds.push_back(n.kind);
    }
    bool lone = kinds.size() > 1;  // one kind alone is a structure like any other
    if (lone) {
      ids.emplace("lone shapes", 0);
      loneShapes(kinds);
    }
    for (size_t k = 0; k < culled.size(); ++k) {
      int r = prog.roots[culled[k]];
      if (lone && plainShape(prog.nodes[r].kind)) {
        int tag = int(std::find(kinds.begin(), kinds.end(), prog.nodes[r].kind) - kinds.begin());
        result.culled.push_back({r, 0, tag});
        continue;
      }
      structure = {true, r, prog.nodes[r].slots.base};
      std::ostringstream text;
      std::swap(out, text);
      subtree(r, ends[culled[k]]);
      std::swap(out, text);
      structure = {};
      auto [it, fresh] = ids.emplace(text.str(), int(ids.size()));
      result.culled.push_back({r, it->second, 0});
      if (!fresh) continue;
      std::string code = text.str(), id = std::to_string(it->second);
      for (size_t at = code.find('@'); at != std::string::npos; at = code.find('@', at)) code.replace(at, 1, id);
      out << code;
    }
    result.structureCount = int(ids.size());
  }

  // The culled roots' union: candidates of the point's cell, structure by structure, and a bound on
  // every root not listed (cull_grid.glsl). Loops, not branches: llvmpipe runs both sides of an if.
  // Each loop's exit is tested at the bottom of its last turn too (shaders/lib/march.glsl: on
  // llvmpipe the turn in which every lane leaves at its top still evaluates a candidate).
  void culledMap(bool material) {
    int k = result.structureCount;
    out << (material ? "vec2 mapMaterialCulled(vec3 p) {\n" : "float mapCulled(vec3 p) {\n")
        << "  CullCell c = cullCell(p, " << k + 2 << ");\n"
        << (material ? "  vec2 d = vec2(c.bound, 0.0);\n" : "  float d = c.bound;\n");
    for (int s = 0; s < k; ++s) {
      std::string f = std::string(material ? "ms" : "ns") + std::to_string(s) + "_0(p, CL(i))";
      out << "  for (int i = CL(c.offsets + " << s << "), end = CL(c.offsets + " << s + 1 << "); i < end; ++i) {";
      if (material) out << " vec2 e = " << f << "; if (e.x < d.x) d = e;";
      else out << " d = min(d, " << f << ");";
      out << " if (i + 1 >= end) break; }\n";
    }
    out << "  return d;\n}\n";
  }

  void generate() {
    int count = int(prog.nodes.size());
    result.paramCount = std::max<int>(1, int(prog.params.size()));
    out << "// Generated by hybrid: " << count << " SDF nodes, " << prog.params.size() << " parameter vec4s.\n";
    out << "#define XF(o, p) vec3(dot(P[o], vec4(p, 1.0)), dot(P[o + 1], vec4(p, 1.0)), dot(P[o + 2], vec4(p, 1.0)))\n";
    if (prog.anyDynamic())
      out << "#define XFD(o, p) vec3(dot(PD[o], vec4(p, 1.0)), dot(PD[o + 1], vec4(p, 1.0)), dot(PD[o + 2], vec4(p, 1.0)))\n";
    out << "#define MATERIAL_BASE " << prog.materialBase << "\n";
    out << "#ifndef SDF_COUNT_EVAL\n#define SDF_COUNT_EVAL\n#endif\n";
    for (int i = 0; i < count; ++i)
      if (prog.nodes[i].kind == NodeKind::custom) {
        int k = int(result.customNodes.size());
        result.customNodes.push_back(i);
        out << "float c" << i << "(vec3 p) {\n#line 1 " << GeneratedMap::kCustomSourceBase + k << "\n"
            << prog.nodes[i].source->source << "\n#line 10000 0\n}\n";
      }
    // A root's subtree is the nodes up to the next root (parents before children, sdf_program.h).
    std::vector<int> ends(prog.roots.size(), count), culled;
    for (size_t k = 0; k + 1 < prog.roots.size(); ++k) ends[k] = prog.roots[k + 1];
    for (size_t k = 0; k < prog.roots.size(); ++k)
      if (prog.bounds[prog.roots[k]].finite()) culled.push_back(int(k));
    bool fits = prog.params.size() < (size_t(1) << GeneratedMap::kTagShift);  // bases below the tag
    if (minCulled <= 0 || !fits || int(culled.size()) < minCulled) culled.clear();
    std::vector<bool> isCulled(prog.roots.size(), false);
    for (int k : culled) isCulled[k] = true;
    for (size_t k = 0; k < prog.roots.size(); ++k)
      if (!isCulled[k]) subtree(prog.roots[k], ends[k]);
    if (!culled.empty()) {
      structures(culled, ends);
      culledMap(false);
      culledMap(true);
    }
    out << "float map(vec3 p) {\n  float d = 1e30;\n";
    for (size_t k = 0; k < prog.roots.size(); ++k)
      if (!isCulled[k]) out << "  d = min(d, n" << prog.roots[k] << "(p));\n";
    if (!culled.empty()) out << "  d = min(d, mapCulled(p));\n";
    out << "  return d;\n}\n";
    out << "vec2 mapMaterial(vec3 p) {\n  vec2 d = vec2(1e30, 0.0);\n";
    for (size_t k = 0; k < prog.roots.size(); ++k)
      if (!isCulled[k]) out << "  { vec2 e = m" << prog.roots[k] << "(p); if (e.x < d.x) d = e; }\n";
    if (!culled.empty()) out << "  { vec2 e = mapMaterialCulled(p); if (e.x < d.x) d = e; }\n";
    out << "  return d;\n}\n";
    // And which top-level node it is (its index among the roots; -1: one of the culled roots), for
    // the temporal pass's per-object motion.
    out << "vec3 mapSurface(vec3 p) {\n  vec3 d = vec3(1e30, 0.0, -1.0);\n";
    for (size_t k = 0; k < prog.roots.size(); ++k)
      if (!isCulled[k]) out << "  { vec2 e = m" << prog.roots[k] << "(p); if (e.x < d.x) d = vec3(e, " << k << ".0); }\n";
    if (!culled.empty()) out << "  { vec2 e = mapMaterialCulled(p); if (e.x < d.x) d = vec3(e, -1.0); }\n";
    out << "  return d;\n}\n";
    // Glass: the top-level nodes (mapSurface's object number) with a transmissive material, whose
    // pixels the lighting pass refracts through (not culled roots: their object is -1).
    std::string glass;
    for (size_t k = 0; k < prog.roots.size(); ++k) {
      if (isCulled[k]) continue;
      bool transmissive = false;
      for (int i = prog.roots[k]; i < ends[k] && !transmissive; ++i) {
        int m = prog.nodes[i].material;
        transmissive = m >= 0 && m < prog.materialCount && prog.params[prog.materialBase + 3 * m + 2].x > 0;
      }
      if (!transmissive) continue;
      glass += (glass.empty() ? "" : " || ") + std::string("k == ") + std::to_string(k) + ".0";
      result.transmissiveRoots.push_back(int(k));
    }
    if (!glass.empty()) {
      out << "#define TRANSMISSION\nbool transmissiveRoot(float k) { return " << glass << "; }\n";
      // Shadow rays march the opaque nodes and the glass apart (lib/march.glsl's glassShadow).
      std::vector<bool> isGlass(prog.roots.size(), false);
      for (int k : result.transmissiveRoots) isGlass[k] = true;
      out << "float mapOpaque(vec3 p) {\n  float d = 1e30;\n";
      for (size_t k = 0; k < prog.roots.size(); ++k)
        if (!isCulled[k] && !isGlass[k]) out << "  d = min(d, n" << prog.roots[k] << "(p));\n";
      if (!culled.empty()) out << "  d = min(d, mapCulled(p));\n";
      out << "  return d;\n}\nvec2 mapGlass(vec3 p) {\n  vec2 d = vec2(1e30, 0.0);\n";
      for (int k : result.transmissiveRoots) out << "  { vec2 e = m" << prog.roots[k] << "(p); if (e.x < d.x) d = e; }\n";
      out << "  return d;\n}\n";
    }
    result.glsl = out.str();
  }
};

}  // namespace

int minCulledRoots(const std::string& culling) {
  if (culling == "off") return 0;
  return culling == "auto" ? GeneratedMap::kAutoCulledRoots : 1;
}

GeneratedMap generateMap(const SdfProgram& program, int minCulled) {
  Generator g{program, minCulled, {}, {}, {}};
  g.generate();
  return std::move(g.result);
}

}  // namespace hybrid
