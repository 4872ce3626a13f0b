#include "gpu/shader_compiler.h"

#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>
#include <glslang/SPIRV/GlslangToSpv.h>

#include <mutex>
#include <regex>
#include <set>
#include <sstream>
#include <string_view>
#include <unordered_map>

#include "core/hash.h"
#include "gpu/shader_sources.h"

namespace hybrid {

namespace {

std::mutex g_mutex;  // glslang's process init and our cache
std::unordered_map<uint64_t, std::vector<uint32_t>> g_cache;

// The path of a line `#include "path"` (spaces allowed around its parts), else empty. (By hand,
// not a regex: a scene's request expands every variant's includes, thousands of lines, and a regex
// a line took it 1.4 ms of the frame's CPU time.)
std::string includedPath(std::string_view line) {
  size_t i = 0;
  auto spaces = [&] {
    size_t from = i;
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    return i > from;
  };
  spaces();
  if (i == line.size() || line[i] != '#') return {};
  ++i;
  spaces();
  if (line.substr(i, 7) != "include") return {};
  i += 7;
  if (!spaces() || i == line.size() || line[i] != '"') return {};
  size_t close = line.find('"', i + 1);
  if (close == std::string_view::npos || close == i + 1) return {};
  std::string path(line.substr(i + 1, close - i - 1));
  i = close + 1;
  spaces();
  return i == line.size() ? path : std::string();
}

void expand(const std::string& source, std::set<std::string>& seen, std::string& out, std::optional<Error>& error) {
  size_t start = 0;
  while (start < source.size()) {
    size_t end = source.find('\n', start);
    if (end == std::string::npos) end = source.size();
    std::string_view line(source.data() + start, end - start);
    start = end + 1;
    std::string path = includedPath(line);
    if (path.empty()) {
      out.append(line).push_back('\n');
      continue;
    }
    if (seen.count(path)) continue;
    seen.insert(path);
    const EmbeddedSource* found = nullptr;
    for (const EmbeddedSource& s : embeddedShaderSources())
      if (path == s.path) found = &s;
    if (!found) {
      error = Error{"", "#include \"" + path + "\"", "no such embedded shader source"};
      return;
    }
    expand(found->text, seen, out, error);
  }
}

EShLanguage language(ShaderStage s) {
  switch (s) {
    case ShaderStage::vertex: return EShLangVertex;
    case ShaderStage::fragment: return EShLangFragment;
    default: return EShLangCompute;
  }
}

// glslang's log lines look like "ERROR: 1000:3: 'x' : undeclared identifier".
std::vector<ShaderError> parseLog(const std::string& log) {
  std::vector<ShaderError> errors;
  static const std::regex line(R"(ERROR: (\d+):(\d+): (.*))");
  std::istringstream in(log);
  std::string l;
  std::smatch m;
  while (std::getline(in, l))
    if (std::regex_search(l, m, line)) errors.push_back({std::stoi(m[1]), std::stoi(m[2]), m[3]});
  return errors;
}

}  // namespace

Expected<std::string> expandIncludes(const std::string& source) {
  std::set<std::string> seen;
  std::string out;
  std::optional<Error> error;
  expand(source, seen, out, error);
  if (error) return *error;
  return out;
}

Expected<CompiledShader> compileGlsl(ShaderStage stage, const std::string& source, const std::string& name,
                                     std::vector<ShaderError>* errors) {
  uint64_t key = hash64(source, hash64(name) ^ uint64_t(stage));
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    static bool initialised = glslang::InitializeProcess();
    (void)initialised;
    auto it = g_cache.find(key);
    if (it != g_cache.end()) return CompiledShader{it->second, true};
  }
  glslang::TShader shader(language(stage));
  const char* text = source.c_str();
  const char* names = name.c_str();
  shader.setStringsWithLengthsAndNames(&text, nullptr, &names, 1);
  shader.setEnvInput(glslang::EShSourceGlsl, language(stage), glslang::EShClientVulkan, 100);
  shader.setEnvClient(glslang::EShClientVulkan, glslang::EShTargetVulkan_1_3);
  shader.setEnvTarget(glslang::EShTargetSpv, glslang::EShTargetSpv_1_6);
  EShMessages messages = EShMessages(EShMsgSpvRules | EShMsgVulkanRules);
  if (!shader.parse(GetDefaultResources(), 460, false, messages)) {
    std::string log = shader.getInfoLog();
    if (errors) *errors = parseLog(log);
    return Error{name, "", log};
  }
  glslang::TProgram program;
  program.addShader(&shader);
  if (!program.link(messages)) return Error{name, "", program.getInfoLog()};
  CompiledShader out;
  glslang::SpvOptions options;
  options.disableOptimizer = true;  // lavapipe's LLVM optimises; spirv-opt would only add time
  glslang::GlslangToSpv(*program.getIntermediate(language(stage)), out.spirv, &options);
  std::lock_guard<std::mutex> lock(g_mutex);
  g_cache[key] = out.spirv;
  return out;
}

}  // namespace hybrid
