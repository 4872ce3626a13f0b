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

TEST(Settings, QualityPicksTheConfigurationAndItsPartsOverrideIt) {
  RenderSettings s;
  EXPECT_EQ(samplingOf(s).stride, 1);  // unset: the reference
  defaultQuality(s, "interactive");
  EXPECT_EQ(samplingOf(s).stride, 2);
  EXPECT_TRUE(samplingOf(s).temporal);
  defaultQuality(s, "reference");  // a choice already made stays
  EXPECT_EQ(s.quality, "interactive");
  EXPECT_FALSE(setSetting(s, "render.scale", "0.25"));
  EXPECT_EQ(samplingOf(s).stride, 4);
  EXPECT_FALSE(setSetting(s, "temporal.reuse", "off"));
  EXPECT_FALSE(samplingOf(s).temporal);
  EXPECT_FALSE(setSetting(s, "quality", "reference"));
  EXPECT_EQ(samplingOf(s).stride, 4);  // the part set explicitly
  EXPECT_FALSE(setSetting(s, "render.scale", "0"));
  EXPECT_EQ(samplingOf(s).stride, 1);
  EXPECT_FALSE(samplingOf(s).temporal);  // nothing to reuse at scale 1
  auto e = setSetting(s, "render.scale", "0.3");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->what, "must be one of 0, 0.25, 0.5, 1");
  EXPECT_TRUE(setSetting(s, "quality", "fast"));
}

TEST(Settings, IntegerRangesReadAsIntegers) {
  RenderSettings s;
  auto e = setSetting(s, "sdf.max_steps", "0");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->what, "must be in [1, 4096]");
}
