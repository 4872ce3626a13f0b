#pragma once
// Run-time GLSL → SPIR-V through the glslang library, for the generated scene shaders. Includes
// resolve against the embedded shader sources; results are cached by source hash.
#include <cstdint>
#include <string>
#include <vector>

#include "core/error.h"

namespace hybrid {

enum class ShaderStage { vertex, fragment, compute };

struct ShaderError {
  int sourceString = 0;  // glslang's source-string number (see GeneratedMap::kCustomSourceBase)
  int line = 0;
  std::string message;
};

struct CompiledShader {
  std::vector<uint32_t> spirv;
  bool fromCache = false;
};

// Expands `#include "x"` from the embedded sources (each file once).
Expected<std::string> expandIncludes(const std::string& source);

// On failure the Error's `what` is glslang's log; `errors` (optional) receives it parsed.
Expected<CompiledShader> compileGlsl(ShaderStage stage, const std::string& source, const std::string& name,
                                     std::vector<ShaderError>* errors = nullptr);

}  // namespace hybrid
