// libFuzzer target: the scene parser, then what the renderer does with a scene before the GPU
// (flattening, bounds, code generation, the culling grid, CPU evaluation). Nothing may crash, hang or read out of
// bounds, whatever the bytes.
#include <cstddef>
#include <cstdint>
#include <string>

#include "compile/sdf_codegen.h"
#include "compile/sdf_cull.h"
#include "compile/sdf_eval.h"
#include "scene/scene_json.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  auto scene = hybrid::parseScene(std::string(reinterpret_cast<const char*>(data), size), "fuzz.json");
  if (!scene) return 0;
  auto program = hybrid::buildSdfProgram(*scene);
  if (!program) return 0;
  hybrid::generateMap(*program);
  hybrid::GeneratedMap culled = hybrid::generateMap(*program, 1);  // the culling grid, as sdf.culling=grid
  hybrid::buildCullGrid(*program, culled);
  hybrid::SdfEvaluator eval(*program);
  if (eval.supported()) {
    eval.distance({0.1, 0.2, 0.3});
    eval.material({1, 2, 3});
  }
  hybrid::sceneToJson(*scene);
  return 0;
}
