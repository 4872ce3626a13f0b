#include "assets/model_cache.h"

#include "assets/gltf_import.h"

namespace hybrid {

Expected<std::shared_ptr<const Model>> ModelCache::get(const std::string& path) {
  std::error_code e1, e2;
  auto written = std::filesystem::last_write_time(path, e1);
  auto size = std::filesystem::file_size(path, e2);
  auto found = entries_.find(path);
  if (!e1 && !e2 && found != entries_.end() && found->second.written == written && found->second.size == size)
    return found->second.model;
  auto model = importGltf(path);  // (a missing file's error is the importer's)
  ++imports_;
  if (!model) return model.error();
  auto shared = std::make_shared<const Model>(std::move(*model));
  if (!e1 && !e2) entries_[path] = {written, size, shared};
  return shared;
}

void ModelCache::keepOnly(const std::set<std::string>& paths) {
  for (auto it = entries_.begin(); it != entries_.end();) it = paths.count(it->first) ? std::next(it) : entries_.erase(it);
}

}  // namespace hybrid
