#include <gtest/gtest.h>

#include "sabci/eeg/gap_detector.hpp"

TEST(GapDetector, CountsTheSamplesMissingBetweenIndices) {
  sabci::eeg::GapDetector g;
  EXPECT_EQ(g.observe(10), 0);  // the first index starts the count
  EXPECT_EQ(g.observe(11), 0);
  EXPECT_EQ(g.observe(15), 3);  // 12, 13, 14
  EXPECT_EQ(g.observe(15), 0);  // a repeat is no gap
  EXPECT_EQ(g.observe(20), 4);
  EXPECT_EQ(g.gaps(), 2u);
  EXPECT_EQ(g.missingSamples(), 7);
}
