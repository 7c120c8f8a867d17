// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// Level assignment and block statistics against hand computations.
#include <gtest/gtest.h>

#include <cmath>

#include "sawtooth_ref/strata.h"

using namespace sawtooth_ref;
using Eigen::Vector2d;

TEST(Levels, FloorClampAndAboveTally)
{
  const double dz = 1.2;
  const int nlevels = 5;
  EXPECT_EQ(levelOf(0.0, 0.0, dz, nlevels), 0);
  EXPECT_EQ(levelOf(1.19, 0.0, dz, nlevels), 0);
  EXPECT_EQ(levelOf(1.21, 0.0, dz, nlevels), 1);
  EXPECT_EQ(levelOf(2.5, 0.0, dz, nlevels), 2);
  EXPECT_EQ(levelOf(-0.3, 0.0, dz, nlevels), 0) << "below the valley line: clamped to level 0";
  EXPECT_EQ(levelOf(-40.0, 0.0, dz, nlevels), 0);
  EXPECT_EQ(levelOf(5.9, 0.0, dz, nlevels), 4);
  EXPECT_EQ(levelOf(6.1, 0.0, dz, nlevels), nlevels) << "level 5 and up: the above tally";
  EXPECT_EQ(levelOf(1e9, 0.0, dz, nlevels), nlevels);
  EXPECT_EQ(levelOf(3.0, 2.0, 0.5, nlevels), 2) << "measured from y0";
}

TEST(Statistics, MeanAndStandardErrorUseSampleDeviation)
{
  const BlockStat me = blockStat({1.0, 2.0, 3.0, 4.0});
  EXPECT_DOUBLE_EQ(me.mean, 2.5);
  EXPECT_NEAR(me.err, std::sqrt(5.0 / 3.0) / 2.0, 1e-15);
  EXPECT_EQ(me.n, 4);
  EXPECT_TRUE(std::isnan(blockStat({3.0}).err)) << "one value gives no error estimate";
  EXPECT_EQ(blockStat({}).n, 0);
}

TEST(Statistics, BlocksOfAHandWorkedExample)
{
  // Three grains, two levels of dz = 1, box width 10.
  FlowRecorder recorder(2, 0.0, 1.0, 10.0, true);
  BlockSeries series;

  // Block 1: levels 0, 1, above; two steps.
  recorder.assignLevels(
      std::vector<Vector2d>{Vector2d(0, 0.5), Vector2d(0, 1.5), Vector2d(0, 7.0)});
  recorder.accumulate(std::vector<Vector2d>{Vector2d(1, 0), Vector2d(2, 0), Vector2d(3, 0)}, true);
  recorder.accumulate(std::vector<Vector2d>{Vector2d(3, 0), Vector2d(4, 0), Vector2d(5, 0)}, true);
  BlockRecord b1 = recorder.closeBlock(200);
  EXPECT_EQ(b1.endStep, 200);
  EXPECT_EQ(b1.steps, 2);
  EXPECT_DOUBLE_EQ(*b1.velocity(0), 2.0);
  EXPECT_DOUBLE_EQ(*b1.velocity(1), 3.0);
  EXPECT_DOUBLE_EQ(b1.ncount(0), 1.0);
  EXPECT_DOUBLE_EQ(b1.density(0), 0.1);
  EXPECT_EQ(b1.aboveCount, 2);
  EXPECT_DOUBLE_EQ(b1.overall, 18.0 / 6.0) << "the grain above the levels still counts overall";
  series.add(b1);

  // Block 2: everyone in level 0; one step; level 1 empty.
  recorder.assignLevels(
      std::vector<Vector2d>{Vector2d(0, 0.5), Vector2d(0, 0.7), Vector2d(0, 0.2)});
  recorder.accumulate(std::vector<Vector2d>{Vector2d(1, 0), Vector2d(1, 0), Vector2d(4, 0)}, true);
  BlockRecord b2 = recorder.closeBlock(300);
  EXPECT_EQ(b2.steps, 1);
  EXPECT_DOUBLE_EQ(*b2.velocity(0), 2.0);
  EXPECT_FALSE(b2.velocity(1).has_value());
  EXPECT_DOUBLE_EQ(b2.ncount(0), 3.0);
  EXPECT_DOUBLE_EQ(b2.overall, 2.0);
  series.add(b2);

  const BlockStat overall = series.overall();
  EXPECT_DOUBLE_EQ(overall.mean, 2.5);
  EXPECT_NEAR(overall.err, 0.5, 1e-15); // sd(3, 2) = 1/sqrt 2, over sqrt 2

  const std::vector<LevelSummary> levels = series.levels();
  ASSERT_EQ(levels.size(), 2u);
  EXPECT_DOUBLE_EQ(levels[0].z, 0.5);
  EXPECT_DOUBLE_EQ(*levels[0].v, 2.0);
  EXPECT_DOUBLE_EQ(*levels[0].err, 0.0);
  EXPECT_EQ(levels[0].blocksUsed, 2);
  EXPECT_DOUBLE_EQ(levels[0].count, 2.0);
  EXPECT_DOUBLE_EQ(levels[0].density, 0.2);
  EXPECT_DOUBLE_EQ(*levels[1].v, 3.0);
  EXPECT_EQ(levels[1].blocksUsed, 1);
  EXPECT_FALSE(levels[1].err.has_value()) << "a single block has no error estimate";
  EXPECT_DOUBLE_EQ(levels[1].count, 0.5);
  EXPECT_EQ(series.levelsUsed(), 2);
  EXPECT_DOUBLE_EQ(series.aboveFraction(), 2.0 / 9.0);
}

TEST(Statistics, UnstratifiedRecorderKeepsOnlyTheOverallFlow)
{
  FlowRecorder recorder(20, 0.0, 1.2, 90.0, false);
  recorder.assignLevels(std::vector<Vector2d>{Vector2d(0, 0.5), Vector2d(0, 50.0)});
  recorder.accumulate(std::vector<Vector2d>{Vector2d(1, 0), Vector2d(-3, 0)}, true);
  const BlockRecord b = recorder.closeBlock(10);
  EXPECT_EQ(b.levels(), 0);
  EXPECT_DOUBLE_EQ(b.overall, -1.0);
  EXPECT_EQ(b.aboveCount, 0);
}
