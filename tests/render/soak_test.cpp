// A soak: 1000 frames of the default scene headless (as the demo renders, live values edited
// every frame), with host and device memory flat after warm-up.
#include <fstream>

#include "gpu/resources.h"
#include "render/render_fixture.h"

namespace hybrid::test {

static long residentKiB() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * 4;  // 4 KiB pages
}

TEST_F(RenderTest, ThousandFramesKeepMemoryFlat) {
  Scene scene = load("content/scenes/default.json");
  auto f = frame(64, 36);
  ASSERT_FALSE(f->setScene(scene, false));
  long hostAfterWarmUp = 0;
  int deviceAfterWarmUp = 0;
  for (int i = 0; i < 1000; ++i) {
    scene.sdf[2].position.x = 0.2f * std::sin(i * 0.05f);  // a value edit per frame, as in the demo
    ASSERT_FALSE(f->requestScene(scene));
    f->renderOnce();
    if (i == 99) hostAfterWarmUp = residentKiB(), deviceAfterWarmUp = liveDeviceAllocations();
  }
  EXPECT_EQ(liveDeviceAllocations(), deviceAfterWarmUp) << "buffers or images leaked per frame";
#ifndef HYBRID_SANITIZE  // ASan's quarantine holds freed memory, so RSS grows there; LSan checks leaks instead
  EXPECT_LT(residentKiB() - hostAfterWarmUp, 4096) << "host memory grew by more than 4 MiB over 900 frames";
#else
  (void)hostAfterWarmUp;
#endif
}

}  // namespace hybrid::test
