// Weight functions of the normalised task time.
#include <gtest/gtest.h>

#include <cmath>

#include "live/host/weight.hpp"

namespace live {
namespace {

WeightFunction shape(live_weight_shape s, double value = 1.0) {
  WeightFunction w;
  w.shape = s;
  w.value = value;
  return w;
}

TEST(WeightFunction, Constant) {
  EXPECT_FLOAT_EQ(shape(LIVE_WEIGHT_CONSTANT, 2.5).evaluate(0.0), 2.5f);
  EXPECT_FLOAT_EQ(shape(LIVE_WEIGHT_CONSTANT, 2.5).evaluate(0.7), 2.5f);
}

TEST(WeightFunction, RiseIsLinear) {
  const WeightFunction w = shape(LIVE_WEIGHT_RISE, 2.0);
  EXPECT_FLOAT_EQ(w.evaluate(0.0), 0.0f);
  EXPECT_FLOAT_EQ(w.evaluate(0.25), 0.5f);
  EXPECT_FLOAT_EQ(w.evaluate(1.0), 2.0f);
}

TEST(WeightFunction, EaseInIsSmoothAtBothEnds) {
  const WeightFunction w = shape(LIVE_WEIGHT_EASE_IN);
  EXPECT_FLOAT_EQ(w.evaluate(0.0), 0.0f);
  EXPECT_FLOAT_EQ(w.evaluate(0.5), 0.5f);
  EXPECT_FLOAT_EQ(w.evaluate(1.0), 1.0f);
  // Zero slope at the ends: the first step is far smaller than a linear one.
  EXPECT_LT(w.evaluate(0.01), 0.001f);
}

TEST(WeightFunction, BellIsLowAtBothEndsAndFullInTheMiddle) {
  const WeightFunction w = shape(LIVE_WEIGHT_BELL, 3.0);
  EXPECT_NEAR(w.evaluate(0.0), 0.0f, 1e-6f);
  EXPECT_NEAR(w.evaluate(1.0), 0.0f, 1e-6f);
  EXPECT_FLOAT_EQ(w.evaluate(0.5), 3.0f);
  EXPECT_NEAR(w.evaluate(0.25), 1.5f, 1e-5f);
}

TEST(WeightFunction, KeysArePiecewiseLinearAndHeldPastTheEnds) {
  WeightFunction w = shape(LIVE_WEIGHT_KEYS);
  w.keys = {{0.2, 1.0}, {0.6, 3.0}, {0.8, 0.0}};
  EXPECT_FLOAT_EQ(w.evaluate(0.0), 1.0f);
  EXPECT_FLOAT_EQ(w.evaluate(0.4), 2.0f);
  EXPECT_FLOAT_EQ(w.evaluate(0.7), 1.5f);
  EXPECT_FLOAT_EQ(w.evaluate(1.0), 0.0f);
}

TEST(WeightFunction, ClampsUAndNeverGoesNegative) {
  EXPECT_FLOAT_EQ(shape(LIVE_WEIGHT_RISE).evaluate(-1.0), 0.0f);
  EXPECT_FLOAT_EQ(shape(LIVE_WEIGHT_RISE).evaluate(2.0), 1.0f);
  WeightFunction w = shape(LIVE_WEIGHT_KEYS);
  w.keys = {{0.0, -1.0}};
  EXPECT_FLOAT_EQ(w.evaluate(0.5), 0.0f);
}

TEST(WeightFunction, NamesRoundTripAndOpenEndsNeedConstantOrKeys) {
  for (live_weight_shape s : {LIVE_WEIGHT_CONSTANT, LIVE_WEIGHT_RISE, LIVE_WEIGHT_EASE_IN,
                              LIVE_WEIGHT_BELL, LIVE_WEIGHT_KEYS}) {
    EXPECT_EQ(parse_weight_shape(weight_shape_name(s)), s);
  }
  EXPECT_FALSE(parse_weight_shape("triangle"));
  EXPECT_FALSE(shape(LIVE_WEIGHT_CONSTANT).needs_end());
  EXPECT_FALSE(shape(LIVE_WEIGHT_KEYS).needs_end());
  EXPECT_TRUE(shape(LIVE_WEIGHT_BELL).needs_end());
}

}  // namespace
}  // namespace live
