#include "app/file_browser.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <system_error>

namespace fs = std::filesystem;

namespace hybrid {

bool addableFile(const std::string& name) {
  std::string ext = fs::path(name).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext == ".gltf" || ext == ".glb" || ext == ".vdb";
}

std::vector<BrowsedEntry> browseFolder(const std::string& folder, std::string* error) {
  std::vector<BrowsedEntry> folders, files;
  std::error_code ec;
  fs::directory_iterator it(folder.empty() ? "." : folder, fs::directory_options::skip_permission_denied, ec);
  if (ec) {
    if (error) *error = folder + ": " + ec.message();
    return {};
  }
  for (; it != fs::directory_iterator(); it.increment(ec)) {
    if (ec) break;
    std::string name = it->path().filename().string();
    if (name.empty() || name[0] == '.') continue;  // (hidden)
    std::error_code kind;
    if (it->is_directory(kind)) folders.push_back({name, true});
    else if (addableFile(name)) files.push_back({name, false});
  }
  auto byName = [](const BrowsedEntry& a, const BrowsedEntry& b) { return a.name < b.name; };
  std::sort(folders.begin(), folders.end(), byName);
  std::sort(files.begin(), files.end(), byName);
  std::vector<BrowsedEntry> out;
  fs::path absolute = fs::absolute(folder.empty() ? "." : folder, ec).lexically_normal();
  if (absolute.has_relative_path() && absolute.relative_path() != fs::path()) out.push_back({"..", true});
  out.insert(out.end(), folders.begin(), folders.end());
  out.insert(out.end(), files.begin(), files.end());
  if (error) error->clear();
  return out;
}

std::string pathForScene(const std::string& file, const std::string& scenePath) {
  std::error_code ec;
  fs::path absolute = fs::absolute(file, ec).lexically_normal();
  if (scenePath.empty()) return absolute.string();  // (no file yet: nothing to be relative to)
  fs::path folder = fs::absolute(fs::path(scenePath).parent_path(), ec).lexically_normal();
  fs::path relative = absolute.lexically_relative(folder);
  return relative.empty() ? absolute.string() : relative.string();
}

}  // namespace hybrid
