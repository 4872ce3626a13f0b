#include <gtest/gtest.h>

#include "scene/settings.h"

using namespace hybrid;

TEST(Settings, SetsTypedValues) {
  RenderSettings s;
  EXPECT_FALSE(setSetting(s, "sdf.max_steps", "64"));
  EXPECT_EQ(s.sdfMaxSteps, 64);
  EXPECT_FALSE(setSetting(s, "ao.mode", "fast"));
  EXPECT_EQ(s.ao, "fast");
  EXPECT_FALSE(setSetting(s, "shadow.enabled", "false"));
  EXPECT_FALSE(s.shadows);
}

TEST(Settings, RejectsBadValuesWithReasons) {
  RenderSettings s;
  auto e = setSetting(s, "sdf.max_steps", "1.5");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->what, "must be an integer");
  EXPECT_TRUE(setSetting(s, "sdf.max_steps", "0"));
  EXPECT_TRUE(setSetting(s, "sdf.max_steps", "nan"));
  EXPECT_TRUE(setSetting(s, "ao.mode", "fast|normal"));
  EXPECT_TRUE(setSetting(s, "no.such", "1"));
  EXPECT_EQ(s.sdfMaxSteps, 128);  // unchanged by the failures
}
