#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/error.h"

namespace hybrid {

// A float image, rows top to bottom (row 0 = top, as DESIGN.md's pixel convention).
struct FloatImage {
  int width = 0, height = 0, channels = 1;
  std::vector<float> pixels;  // width * height * channels
  float at(int x, int y, int c = 0) const { return pixels[(size_t(y) * width + x) * channels + c]; }
};

struct Rgba8Image {
  int width = 0, height = 0;
  std::vector<uint8_t> pixels;  // width * height * 4
};

Status writePng(const std::string& path, const Rgba8Image& image);
Expected<Rgba8Image> readImage(const std::string& path);  // PNG, JPEG, ... via stb_image

// PFM: little-endian float32 (scale -1.0), 1 or 3 channels, rows bottom to top on disk.
Status writePfm(const std::string& path, const FloatImage& image);
Expected<FloatImage> readPfm(const std::string& path);

}  // namespace hybrid
