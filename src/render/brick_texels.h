#pragma once
// A brick volume's values as the GPU reads them (shaders/lib/brick_field.glsl, clouds.comp.glsl):
// each RGBA16F texel holds a stored voxel's value and its +x, +y and +xy neighbours', so that a
// trilinear sample is two fetches (z and z + 1), not eight: on llvmpipe a fetch costs the same at
// any width, and the fetches were most of a lookup's cost. (The last row and column repeat the edge.)
#include <algorithm>
#include <glm/glm.hpp>
#include <glm/gtc/packing.hpp>
#include <glm/gtc/type_precision.hpp>

#include "compile/brick_volume.h"

namespace hybrid {

// out: brickCount() * kStored^3 texels; every value times `scale`.
inline void packBrickTexels(const BrickVolume& v, float scale, glm::u16vec4* out) {
  constexpr int S = BrickVolume::kStored;
  const size_t perBrick = size_t(S) * S * S;
  for (size_t brick = 0; brick < v.values.size(); brick += perBrick) {
    auto at = [&](int x, int y, int z) {
      x = std::min(x, S - 1), y = std::min(y, S - 1);
      return glm::packHalf1x16(v.values[brick + (size_t(z) * S + y) * S + x] * scale);
    };
    for (int z = 0; z < S; ++z)
      for (int y = 0; y < S; ++y)
        for (int x = 0; x < S; ++x)
          *out++ = glm::u16vec4(at(x, y, z), at(x + 1, y, z), at(x, y + 1, z), at(x + 1, y + 1, z));
  }
}

}  // namespace hybrid
