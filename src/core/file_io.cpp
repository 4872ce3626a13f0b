#include "core/file_io.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace hybrid {

template <class Container>
static Expected<Container> readWhole(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return Error{path, "", "is a directory, not a file"};
  FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return Error{path, "", std::strerror(errno)};
  Container data;
  char chunk[65536];
  size_t n;
  while ((n = std::fread(chunk, 1, sizeof chunk, f)) > 0) data.insert(data.end(), chunk, chunk + n);
  bool failed = std::ferror(f);
  std::fclose(f);
  if (failed) return Error{path, "", "read failed"};
  return data;
}

Expected<std::string> readTextFile(const std::string& path) { return readWhole<std::string>(path); }
Expected<std::vector<uint8_t>> readBinaryFile(const std::string& path) {
  return readWhole<std::vector<uint8_t>>(path);
}

Status writeFileAtomic(const std::string& path, const void* data, size_t size) {
  std::string tmp = path + ".tmp-" + std::to_string(getpid());
  FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) return Error{path, "", std::string("cannot write: ") + std::strerror(errno)};
  bool ok = std::fwrite(data, 1, size, f) == size;
  ok = (std::fflush(f) == 0) && ok;
  int savedErrno = errno;
  ok = (std::fclose(f) == 0) && ok;
  if (!ok) {
    std::remove(tmp.c_str());
    return Error{path, "", std::string("write failed: ") + std::strerror(savedErrno ? savedErrno : EIO)};
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    int e = errno;
    std::remove(tmp.c_str());
    return Error{path, "", std::string("cannot rename into place: ") + std::strerror(e)};
  }
  return std::nullopt;
}

}  // namespace hybrid
