#include "core/hash.h"

namespace hybrid {
uint64_t hash64(std::string_view data, uint64_t seed) {
  uint64_t h = seed;
  for (unsigned char c : data) h = (h ^ c) * 0x100000001b3ull;
  return h;
}
}  // namespace hybrid
