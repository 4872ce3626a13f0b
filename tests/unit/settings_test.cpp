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

// debug.define takes a preprocessor name or nothing: text that could break or extend the generated
// shaders (a second line, a macro with arguments, a number) is refused.
TEST(Settings, DebugDefineTakesOnlyAPreprocessorName) {
  RenderSettings s;
  EXPECT_FALSE(setSetting(s, "debug.define", "EXPERIMENT_2"));
  EXPECT_EQ(s.debugDefine, "EXPERIMENT_2");
  EXPECT_FALSE(setSetting(s, "debug.define", "_x"));
  for (const std::string& bad : {std::string("2X"), std::string("A B"), std::string("X\n#include \"y\""), std::string("F(x)"),
                                 std::string("X=1"), std::string("-X"), std::string(65, 'X')}) {
    auto e = setSetting(s, "debug.define", bad);
    ASSERT_TRUE(e) << bad;
    EXPECT_NE(e->what.find("must be a preprocessor name"), std::string::npos);
  }
  EXPECT_EQ(s.debugDefine, "_x");
  EXPECT_FALSE(setSetting(s, "debug.define", ""));
  EXPECT_EQ(s.debugDefine, "");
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
