#pragma once
// Geometry repairs and completions for imported primitives.
#include "assets/model.h"

namespace hybrid {

// Strips and fans as triangle lists (glTF 2.0 section 3.7.2.1 orders).
std::vector<uint32_t> stripToList(const std::vector<uint32_t>& strip);
std::vector<uint32_t> fanToList(const std::vector<uint32_t>& fan);
// A line strip (with `loop`, closed back to its first vertex) as a line list.
std::vector<uint32_t> stripToLines(const std::vector<uint32_t>& strip, bool loop);
// Area-weighted vertex normals; also replaces zero-length or non-finite given normals. Returns
// how many normals it wrote.
size_t computeNormals(Primitive& p, bool onlyInvalid);
// Per-vertex tangents from UV derivatives (Lengyel's method), w = handedness.
void computeTangents(Primitive& p);

}  // namespace hybrid
