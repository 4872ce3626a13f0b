#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/error.h"

namespace hybrid {

Expected<std::string> readTextFile(const std::string& path);
Expected<std::vector<uint8_t>> readBinaryFile(const std::string& path);

// Writes to "path.tmp-<pid>" then renames, so a failed write never leaves a partial file.
Status writeFileAtomic(const std::string& path, const void* data, size_t size);

}  // namespace hybrid
