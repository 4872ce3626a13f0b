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
};

struct GeneratedMap {
  std::string glsl;
  int paramCount = 0;               // vec4s in P[]
  std::vector<int> customNodes;     // node index of each custom function, by its #line source number
  static constexpr int kCustomSourceBase = 1000;  // custom function k is compiled as source string 1000+k
  // With culling: the bounded roots, evaluated from the grid's candidate lists, one loop per
  // structure (several roots of equal code share one). Empty when the scene has fewer bounded
  // roots than kMinCulledRoots: inlined constants beat loads for a handful.
  std::vector<CulledRoot> culled;
  int structureCount = 0;
  static constexpr int kMinCulledRoots = 16;
};

// Every shape's code runs SDF_COUNT_EVAL, which a shader may define to count primitive evaluations.
// `cull`: put the bounded roots into the culling grid (sdf.culling = grid).
GeneratedMap generateMap(const SdfProgram& program, bool cull = false);

}  // namespace hybrid
