#pragma once
#include <cstdio>
#include <string>

namespace hybrid {

enum class LogLevel { debug, info, warn, error };
void setLogLevel(LogLevel level);
void logf(LogLevel level, const char* fmt, ...) __attribute__((format(printf, 2, 3)));

#define HYBRID_INFO(...) ::hybrid::logf(::hybrid::LogLevel::info, __VA_ARGS__)
#define HYBRID_WARN(...) ::hybrid::logf(::hybrid::LogLevel::warn, __VA_ARGS__)
#define HYBRID_DEBUG(...) ::hybrid::logf(::hybrid::LogLevel::debug, __VA_ARGS__)

// Internal invariant broken (not bad input): print where and abort.
[[noreturn]] void fatal(const char* file, int line, const std::string& what);
#define HYBRID_CHECK(cond, what)                              \
  do {                                                        \
    if (!(cond)) ::hybrid::fatal(__FILE__, __LINE__, (what)); \
  } while (0)

}  // namespace hybrid
