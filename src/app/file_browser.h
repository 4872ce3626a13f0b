#pragma once
// The editor's file picker for meshes and volumes (ImGui has none): a folder's entries, folders
// first, then the files a scene can add (glTF and OpenVDB), each sorted by name; and the path a
// scene file stores for a picked file (relative to the scene's folder, as people write them).
#include <string>
#include <vector>

namespace hybrid {

struct BrowsedEntry {
  std::string name;  // the file or folder name ("..": the parent)
  bool folder = false;
};
// The entries of `folder` (".." first unless it is the root); unreadable: none. `error` (if
// given) gets the reason, one line.
std::vector<BrowsedEntry> browseFolder(const std::string& folder, std::string* error = nullptr);
// Whether a scene can add `name` (.gltf, .glb or .vdb, any case).
bool addableFile(const std::string& name);
// `file` as the scene at `scenePath` stores it: relative to the scene's folder (the scene moves with
// its content), absolute where there is no scene file or no relative path (another root).
std::string pathForScene(const std::string& file, const std::string& scenePath);

}  // namespace hybrid
