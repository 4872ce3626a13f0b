#pragma once
#include <cstdint>
#include <string_view>

namespace hybrid {
// 64-bit FNV-1a: keys the shader cache by source text.
uint64_t hash64(std::string_view data, uint64_t seed = 0xcbf29ce484222325ull);
}
