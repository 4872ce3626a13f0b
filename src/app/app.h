#pragma once
// Shared pieces of the `hybrid` subcommands.
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "gpu/context.h"
#include "scene/scene.h"

namespace hybrid {

// Exit codes of DESIGN.md: 0 success, 2 bad usage or bad input, 1 any other failure.
constexpr int kExitOk = 0, kExitFailure = 1, kExitBadInput = 2;

int reportError(const Error& e, int code = kExitBadInput);  // prints "error: <file>: <where>: <what>"
int usageError(const std::string& what);

Expected<Scene> loadSceneWithOverrides(const std::string& path, const std::vector<std::string>& sets);
Expected<std::pair<int, int>> parseSize(const std::string& text);
Expected<std::unique_ptr<Context>> createContext(bool window = false);

int cmdRender(const std::vector<std::string>& args);
int cmdInspect(const std::vector<std::string>& args);
int cmdBench(const std::vector<std::string>& args);
int cmdDemo(const std::vector<std::string>& args);

}  // namespace hybrid
