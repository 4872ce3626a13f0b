#include "render/static_shaders.h"

#include "spirv_table.h"

namespace hybrid {
StaticSpirv staticSpirv(StaticShader shader) {
  switch (shader) {
    case StaticShader::fullscreen_vert: return {spirv_fullscreen_vert, sizeof(spirv_fullscreen_vert)};
    case StaticShader::resolve_comp: return {spirv_resolve_comp, sizeof(spirv_resolve_comp)};
    default: return {spirv_tonemap_comp, sizeof(spirv_tonemap_comp)};
  }
}
}  // namespace hybrid
