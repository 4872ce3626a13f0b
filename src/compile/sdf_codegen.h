#pragma once
// SDF program → GLSL: `float map(vec3 p)` and `vec2 mapMaterial(vec3 p)` (distance, material id),
// holding exactly the scene's nodes. Values are read from the uniform array P[] (sdf_program.h);
// what is baked in is structure only, so equal structure gives equal text.
#include <string>
#include <vector>

#include "compile/sdf_program.h"

namespace hybrid {

// A root in the culling grid (sdf_cull.h): its node and the structure (generated function) it uses.
struct CulledRoot {
  int node = 0;
  int structure = 0;
  int tag = 0;  // the list entry's top byte: which shape, for the structure of lone shapes
};

struct GeneratedMap {
  std::string glsl;
  int paramCount = 0;               // vec4s in P[]
  std::vector<int> customNodes;     // node index of each custom function, by its #line source number
  static constexpr int kCustomSourceBase = 1000;  // custom function k is compiled as source string 1000+k
  // With culling: the bounded roots, evaluated from the grid's candidate lists, one loop per
  // structure (several roots of equal code share one). Empty when the scene has fewer bounded
  // roots than asked for.
  // Roots that are one plain shape share a single structure whatever their kind (the entry's tag
  // picks the formula): every loop runs its body at least once on llvmpipe, so fewer loops with a
  // little more arithmetic beat a loop per kind.
  std::vector<CulledRoot> culled;
  int structureCount = 0;
  // The top-level nodes (indices into SdfProgram::roots) with a transmissive material: the glass
  // pass shades their pixels.
  std::vector<int> transmissiveRoots;
  static constexpr uint32_t kTagShift = 24;  // list entry = parameter base | tag << kTagShift
  // sdf.culling = auto culls from this many bounded roots: below it, roots inlined as constants are
  // faster on llvmpipe (100 roots: the grid takes 2.6x the time; 500: 0.6x; 1000: 0.3x;
  // docs/culling.md).
  static constexpr int kAutoCulledRoots = 200;
};

// Every shape's code runs SDF_COUNT_EVAL, which a shader may define to count primitive evaluations.
// `minCulled`: put the bounded roots into the culling grid when there are at least that many (0:
// never, as sdf.culling = off).
GeneratedMap generateMap(const SdfProgram& program, int minCulled = 0);
// What sdf.culling asks generateMap for.
int minCulledRoots(const std::string& culling);

}  // namespace hybrid
