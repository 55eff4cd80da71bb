// Training curves: the axis ticks of drawCurves.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "pcl_vote3deep/training/training_curves.h"

// Epoch axes tick on whole epochs only (a plain reference: every tick whole, evenly spaced by a
// 1-2-5 step, covering the range, at most 8), other axes at six even fractions.
TEST(TrainingCurves, EpochTicksAreWholeNumbers) {
  for (int lo = 0; lo <= 3; ++lo)
    for (int hi = lo + 1; hi <= 250; hi += (hi < 30 ? 1 : 17)) {
      const std::vector<double> t = pcl_vote3deep::axisTicks(lo, hi, true);
      ASSERT_GE(t.size(), 2u) << lo << ".." << hi;
      ASSERT_LE(t.size(), 8u) << lo << ".." << hi;
      const double step = t[1] - t[0];
      bool one_two_five = false;
      for (double p = 1; p <= 1000; p *= 10)
        for (double m : {1.0, 2.0, 5.0}) one_two_five = one_two_five || step == m * p;
      EXPECT_TRUE(one_two_five) << step;
      for (std::size_t i = 0; i < t.size(); ++i) {
        EXPECT_EQ(t[i], std::floor(t[i]));
        EXPECT_GE(t[i], lo);
        EXPECT_LE(t[i], hi);
        if (i > 0) {
          EXPECT_EQ(t[i] - t[i - 1], step);
        }
      }
      EXPECT_LT(t.front() - lo, step);  // no gap of a whole step at either end
      EXPECT_LT(hi - t.back(), step);
    }
  const std::vector<double> f = pcl_vote3deep::axisTicks(0.0, 1.0, false);
  ASSERT_EQ(f.size(), 6u);
  EXPECT_DOUBLE_EQ(f[3], 0.6);
}
