#pragma once
// Render tests run on the Vulkan device (lavapipe here) with the Khronos validation layer on; any
// validation message fails the test that caused it.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "render/frame.h"
#include "scene/scene_json.h"

namespace hybrid::test {

inline std::string sourcePath(const std::string& rel) { return std::string(HYBRID_SOURCE_DIR) + "/" + rel; }

// PSNR of two 8-bit images' colour channels (bench's measure of an image against the reference).
inline double psnr(const Rgba8Image& a, const Rgba8Image& b) {
  double sum = 0;
  size_t n = 0;
  for (size_t i = 0; i < a.pixels.size() && i < b.pixels.size(); ++i)
    if (i % 4 != 3) {
      double d = (double(a.pixels[i]) - b.pixels[i]) / 255.0;
      sum += d * d, ++n;
    }
  return sum > 0 ? -10.0 * std::log10(sum / double(n)) : INFINITY;
}

class RenderTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ContextOptions options;
    options.validation = true;
    auto ctx = Context::create(options);
    ASSERT_TRUE(ctx) << ctx.error().message();
    context_.reset(*ctx);
  }
  static void TearDownTestSuite() { context_.reset(); }
  void SetUp() override { messagesBefore_ = Context::validationMessages; }
  void TearDown() override { EXPECT_EQ(Context::validationMessages - messagesBefore_, 0) << "validation messages"; }

  static Scene load(const std::string& rel) {
    auto s = loadScene(sourcePath(rel));
    EXPECT_TRUE(s) << s.error().message();
    return s ? *s : Scene{};
  }
  static Scene parse(const std::string& json) {
    auto s = parseScene(json, "inline.json");
    EXPECT_TRUE(s) << s.error().message();
    return s ? *s : Scene{};
  }
  std::unique_ptr<Frame> frame(int w, int h) {
    auto f = Frame::create(*context_, {uint32_t(w), uint32_t(h)});
    EXPECT_TRUE(f);
    return std::move(*f);
  }
  FrameOutputs render(const Scene& scene, int w, int h, bool bake = true) {
    auto f = frame(w, h);
    Status e = f->setScene(scene, bake);
    EXPECT_FALSE(e) << (e ? e->message() : "");
    if (e) return {};
    f->renderOnce();
    return f->readback();
  }

  static inline std::unique_ptr<Context> context_;
  int messagesBefore_ = 0;
};

}  // namespace hybrid::test
