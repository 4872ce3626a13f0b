#pragma once
// SDF program → GLSL: `float map(vec3 p)` and `vec2 mapMaterial(vec3 p)` (distance, material id),
// holding exactly the scene's nodes. Values are read from the uniform array P[] (sdf_program.h);
// what is baked in is structure only, so equal structure gives equal text.
#include <string>

#include "compile/sdf_program.h"

namespace hybrid {

struct GeneratedMap {
  std::string glsl;
  int paramCount = 0;               // vec4s in P[]
  std::vector<int> customNodes;     // node index of each custom function, by its #line source number
  static constexpr int kCustomSourceBase = 1000;  // custom function k is compiled as source string 1000+k
};

// Every shape's code runs SDF_COUNT_EVAL, which a shader may define to count primitive evaluations.
GeneratedMap generateMap(const SdfProgram& program);

}  // namespace hybrid
