// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// The base builder against the geometry of docs/model.md, and the prescribed base motion.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sawtooth_ref/sawtooth_base.h"

using namespace sawtooth_ref;
using Eigen::Vector2d;

namespace {

constexpr double L = 90.0, H = 2.0, spacing = 0.165, gentle = 0.99;

ToothProfile paperProfile(int teeth)
{
  return ToothProfile{L, teeth, gentle, H, spacing};
}

// Expected disks per tooth from the edge lengths: one per interval of each edge.
long expectedPerTooth(int teeth)
{
  const double w = L / teeth;
  return std::lround(std::hypot(gentle * w, H) / spacing) +
         std::lround(std::hypot((1.0 - gentle) * w, H) / spacing);
}

double distanceToSegment(const Vector2d &p, const Vector2d &a, const Vector2d &b)
{
  const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
  return (p - (a + t * (b - a))).norm();
}

double distanceToSawtooth(const Vector2d &p, int teeth)
{
  const double w = L / teeth;
  double best = 1e300;
  for (int k = 0; k < teeth; ++k) {
    const Vector2d valley(k * w, 0), peak(k * w + gentle * w, H), next((k + 1) * w, 0);
    best = std::min({best, distanceToSegment(p, valley, peak), distanceToSegment(p, peak, next)});
  }
  return best;
}

bool hasDiskAt(const std::vector<Vector2d> &centres, const Vector2d &where)
{
  return std::any_of(centres.begin(), centres.end(),
                     [&](const Vector2d &c) { return (c - where).norm() < 1e-9; });
}

} // namespace

class SawtoothTeeth : public ::testing::TestWithParam<int> {};

TEST_P(SawtoothTeeth, DiskCountsFollowFromEdgeLengths)
{
  const int s = GetParam();
  const std::vector<Vector2d> centres = sawtoothCentres(paperProfile(s));
  EXPECT_EQ(static_cast<long>(centres.size()), s * expectedPerTooth(s));
  const double w = L / s;
  for (int k = 0; k < s; ++k) {
    const long inTooth = std::count_if(centres.begin(), centres.end(), [&](const Vector2d &c) {
      return c.x() >= k * w - 1e-9 && c.x() < (k + 1) * w - 1e-9;
    });
    EXPECT_EQ(inTooth, expectedPerTooth(s)) << "tooth " << k;
  }
}

TEST_P(SawtoothTeeth, EveryCentreLiesOnThePolyline)
{
  const int s = GetParam();
  for (const Vector2d &c : sawtoothCentres(paperProfile(s)))
    EXPECT_LT(distanceToSawtooth(c, s), 1e-9) << "centre (" << c.x() << ", " << c.y() << ")";
}

TEST_P(SawtoothTeeth, ValleysAndPeaksCarryADisk)
{
  const int s = GetParam();
  const double w = L / s;
  const std::vector<Vector2d> centres = sawtoothCentres(paperProfile(s));
  for (int k = 0; k < s; ++k) {
    EXPECT_TRUE(hasDiskAt(centres, Vector2d(k * w, 0.0))) << "valley " << k;
    EXPECT_TRUE(hasDiskAt(centres, Vector2d(k * w + gentle * w, H))) << "peak " << k;
  }
}

TEST_P(SawtoothTeeth, NoGapAGrainCouldPass)
{
  // round(length/spacing) intervals give a spacing of at most b (1 + 1/(2n)); the shortest edge is
  // the steep one, n >= round(H/b) = 12, hence < 1.05 b.  (1.01 b is not reachable with
  // round(): the steep edge of s = 20 has 12 intervals of 0.1667.)  Far below a grain size.
  const int s = GetParam();
  const std::vector<Vector2d> centres = sawtoothCentres(paperProfile(s));
  double maxGap = 0.0;
  for (std::size_t k = 0; k < centres.size(); ++k) {
    Vector2d next = centres[(k + 1) % centres.size()];
    if (k + 1 == centres.size()) next.x() += L; // periodic closure
    maxGap = std::max(maxGap, (next - centres[k]).norm());
  }
  EXPECT_LT(maxGap, 1.05 * spacing);
  EXPECT_LT(maxGap, 0.33) << "consecutive base disks of diameter 0.33 overlap";
}

TEST_P(SawtoothTeeth, MirrorReflectsEveryDisk)
{
  const int s = GetParam();
  const std::vector<Vector2d> original = sawtoothCentres(paperProfile(s));
  const std::vector<Vector2d> mirror = mirrored(original, L);
  ASSERT_EQ(mirror.size(), original.size());
  for (const Vector2d &m : mirror) {
    EXPECT_GE(m.x(), 0.0);
    EXPECT_LT(m.x(), L);
    const Vector2d back(std::fmod(L - m.x(), L), m.y());
    EXPECT_TRUE(hasDiskAt(original, back) || hasDiskAt(original, back - Vector2d(L, 0)))
        << "mirrored disk (" << m.x() << ", " << m.y() << ") has no original";
  }
  // Steep edge now on the left of each peak: the peak sits at L - (k w + gentle w).
  const double w = L / s;
  EXPECT_TRUE(hasDiskAt(mirror, Vector2d(L - gentle * w, H)));
}

INSTANTIATE_TEST_SUITE_P(PaperToothCounts, SawtoothTeeth, ::testing::Values(1, 9, 10, 20, 40, 45));

TEST(FlatBase, EqualSpacingOnTheLineYZero)
{
  const std::vector<Vector2d> centres = flatCentres(L, spacing);
  const long n = std::lround(L / spacing);
  ASSERT_EQ(static_cast<long>(centres.size()), n);
  for (long k = 0; k < n; ++k) {
    EXPECT_NEAR(centres[k].x(), k * L / n, 1e-12);
    EXPECT_EQ(centres[k].y(), 0.0);
  }
  EXPECT_LT(L / n, 1.01 * spacing);
}

TEST(BaseMotion, FollowsOneMinusCosine)
{
  const double A = 1.0, f = 0.5;
  const long N = 400;
  const BaseMotion motion{A, f, N};
  const double dt = 1.0 / (f * N), pi = std::acos(-1.0);
  EXPECT_EQ(motion.offset(0), 0.0);
  EXPECT_EQ(motion.velocity(0), 0.0);
  EXPECT_EQ(motion.offset(N), 0.0) << "whole cycles are exact minima";
  EXPECT_EQ(motion.offset(7 * N), 0.0);
  EXPECT_NEAR(motion.offset(N / 2), 2.0 * A, 1e-15);
  EXPECT_NEAR(motion.velocity(N / 4), 2.0 * pi * f * A, 1e-14);
  for (const long step : {1L, 37L, 123L, 399L, 401L, 1234L}) {
    const double t = step * dt;
    EXPECT_NEAR(motion.offset(step), A * (1.0 - std::cos(2.0 * pi * f * t)), 1e-12);
    EXPECT_NEAR(motion.velocity(step), 2.0 * pi * f * A * std::sin(2.0 * pi * f * t), 1e-12);
  }
}
