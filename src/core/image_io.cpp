#include "core/image_io.h"

#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

#include <cstring>
#include <sstream>

#include "core/file_io.h"

namespace hybrid {

Status writePng(const std::string& path, const Rgba8Image& image) {
  std::vector<uint8_t> encoded;
  auto sink = [](void* ctx, void* data, int size) {
    auto* out = static_cast<std::vector<uint8_t>*>(ctx);
    out->insert(out->end(), static_cast<uint8_t*>(data), static_cast<uint8_t*>(data) + size);
  };
  if (!stbi_write_png_to_func(sink, &encoded, image.width, image.height, 4, image.pixels.data(),
                              image.width * 4))
    return Error{path, "", "PNG encoding failed"};
  return writeFileAtomic(path, encoded.data(), encoded.size());
}

Expected<Rgba8Image> readImage(const std::string& path) {
  auto bytes = readBinaryFile(path);
  if (!bytes) return bytes.error();
  int w, h, n;
  uint8_t* data = stbi_load_from_memory(bytes->data(), int(bytes->size()), &w, &h, &n, 4);
  if (!data) return Error{path, "", std::string("not a readable image: ") + stbi_failure_reason()};
  Rgba8Image img{w, h, std::vector<uint8_t>(data, data + size_t(w) * h * 4)};
  stbi_image_free(data);
  return img;
}

Status writePfm(const std::string& path, const FloatImage& image) {
  if (image.channels != 1 && image.channels != 3) return Error{path, "", "PFM needs 1 or 3 channels"};
  std::string header = std::string(image.channels == 1 ? "Pf" : "PF") + "\n" +
                       std::to_string(image.width) + " " + std::to_string(image.height) + "\n-1.0\n";
  std::vector<uint8_t> out(header.begin(), header.end());
  size_t rowBytes = size_t(image.width) * image.channels * sizeof(float);
  size_t offset = out.size();
  out.resize(offset + rowBytes * image.height);
  for (int y = 0; y < image.height; ++y)  // PFM stores the bottom row first
    std::memcpy(out.data() + offset + rowBytes * y,
                image.pixels.data() + size_t(image.height - 1 - y) * image.width * image.channels, rowBytes);
  return writeFileAtomic(path, out.data(), out.size());
}

Expected<FloatImage> readPfm(const std::string& path) {
  auto bytes = readBinaryFile(path);
  if (!bytes) return bytes.error();
  std::string text(bytes->begin(), bytes->begin() + std::min<size_t>(bytes->size(), 64));
  std::istringstream in(text);
  std::string magic;
  FloatImage img;
  float scale = 0;
  if (!(in >> magic >> img.width >> img.height >> scale) || (magic != "Pf" && magic != "PF") ||
      img.width <= 0 || img.height <= 0 || scale >= 0)
    return Error{path, "", "not a little-endian PFM file"};
  img.channels = magic == "PF" ? 3 : 1;
  size_t headerEnd = size_t(in.tellg()) + 1;
  size_t rowFloats = size_t(img.width) * img.channels;
  if (bytes->size() < headerEnd + rowFloats * img.height * 4) return Error{path, "", "PFM file is truncated"};
  img.pixels.resize(rowFloats * img.height);
  for (int y = 0; y < img.height; ++y)
    std::memcpy(img.pixels.data() + rowFloats * (img.height - 1 - y), bytes->data() + headerEnd + rowFloats * 4 * y,
                rowFloats * 4);
  return img;
}

}  // namespace hybrid
