#include "even_samples.hpp"

#include <gtest/gtest.h>

namespace simtune::objectives {
namespace {

TEST(EvenSamples, NearestPicksTheCloserSampleAndIncludesBothEnds) {
  const std::vector<double> time = {0, 1, 3};
  const auto points = even_sample_points(time, 2, SampleReading::kNearest);  // t = 0, 1.5, 3
  ASSERT_EQ(points.size(), 3u);
  EXPECT_EQ(points[0].lower, 0u);
  EXPECT_EQ(points[1].lower, 1u);  // 1.5 is 0.5 from t = 1 and 1.5 from t = 3
  EXPECT_EQ(points[2].lower, 2u);
  const std::vector<double> x = {10, 20, 40};
  EXPECT_EQ(points[1].read(x), 20);
}

TEST(EvenSamples, LinearInterpolatesBetweenSamples) {
  const std::vector<double> time = {0, 1, 3};
  const auto points = even_sample_points(time, 2, SampleReading::kLinear);
  const std::vector<double> x = {10, 20, 40};
  EXPECT_DOUBLE_EQ(points[0].read(x), 10);
  EXPECT_DOUBLE_EQ(points[1].read(x), 25);  // a quarter of the way from 20 to 40
  EXPECT_DOUBLE_EQ(points[2].read(x), 40);
}

TEST(EvenSamples, TiesGoToTheEarlierSample) {
  const std::vector<double> time = {0, 1, 2, 3};
  const auto points = even_sample_points(time, 2, SampleReading::kNearest);  // t = 1.5 between
  EXPECT_EQ(points[1].lower, 1u);
}

TEST(EvenSamples, MorePointsThanSamplesRepeatSamples) {
  const std::vector<double> time = {0, 1};
  const auto points = even_sample_points(time, 4, SampleReading::kNearest);
  ASSERT_EQ(points.size(), 5u);
  EXPECT_EQ(points[1].lower, 0u);
  EXPECT_EQ(points[3].lower, 1u);
}

}  // namespace
}  // namespace simtune::objectives
