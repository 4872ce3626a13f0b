#pragma once
// The glTF files a frame uses, imported once: the SDF tree's mesh shapes and the drawn meshes may
// name the same file, and a change that keeps the files (a moved instance, a new mesh shape) must
// not import them again. A file is imported anew when its size or modification time changes.
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <string>

#include "assets/model.h"
#include "core/error.h"

namespace hybrid {

class ModelCache {
 public:
  Expected<std::shared_ptr<const Model>> get(const std::string& path);
  // Forgets every file but these (a frame keeps what its scene uses).
  void keepOnly(const std::set<std::string>& paths);
  int imports() const { return imports_; }  // files imported so far (tests)

 private:
  struct Entry {
    std::filesystem::file_time_type written;
    uintmax_t size = 0;
    std::shared_ptr<const Model> model;
  };
  std::map<std::string, Entry> entries_;
  int imports_ = 0;
};

}  // namespace hybrid
