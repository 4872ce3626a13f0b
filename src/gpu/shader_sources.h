#pragma once
#include <string>
#include <vector>

namespace hybrid {
struct EmbeddedSource {
  const char* path;  // relative to shaders/
  const char* text;
};
// The shader sources compiled at run time, embedded at build time (cmake/embed.cmake).
const std::vector<EmbeddedSource>& embeddedShaderSources();
}  // namespace hybrid
