#include "core/log.h"

#include <cstdarg>
#include <cstdlib>

namespace hybrid {

static LogLevel g_level = LogLevel::warn;

void setLogLevel(LogLevel level) { g_level = level; }

void logf(LogLevel level, const char* fmt, ...) {
  if (level < g_level) return;
  static const char* prefix[] = {"debug: ", "", "warning: ", "error: "};
  std::fputs(prefix[int(level)], stderr);
  va_list args;
  va_start(args, fmt);
  std::vfprintf(stderr, fmt, args);
  va_end(args);
  std::fputc('\n', stderr);
}

void fatal(const char* file, int line, const std::string& what) {
  std::fprintf(stderr, "fatal: %s:%d: %s\n", file, line, what.c_str());
  std::abort();
}

}  // namespace hybrid
