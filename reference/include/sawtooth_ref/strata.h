// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// Flow measurement: per-cycle level assignment, per-block averages, block statistics
// (docs/model.md).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

namespace sawtooth_ref {

// Level of a grain at height y: floor((y - y0)/dz) clamped to >= 0; levels >= nlevels all map to
// nlevels, the "above" tally.
inline int levelOf(double y, double y0, double dz, int nlevels)
{
  const double level = std::floor((y - y0) / dz);
  if (level < 0.0) return 0;
  if (level >= nlevels) return nlevels;
  return static_cast<int>(level);
}

struct BlockStat {
  double mean = 0.0;
  // sample standard deviation (ddof = 1) / sqrt(n); NaN when n < 2: one block value gives no
  // estimate, and 0 would read as an exact value (the summary writes null)
  double err = std::numeric_limits<double>::quiet_NaN();
  int n = 0;
};
BlockStat blockStat(const std::vector<double> &values);

// One finished block.
struct BlockRecord {
  long endStep = 0;
  long steps = 0;            // steps in the block
  double overall = 0.0;      // sum vx / count over all grains
  std::vector<double> sumVx; // per level
  std::vector<long long> count;
  long long aboveCount = 0; // grain-steps with level >= nlevels
  long long totalCount = 0; // all grain-steps
  double width = 0.0;
  double dz = 0.0;

  int levels() const { return static_cast<int>(count.size()); }
  double ncount(int l) const { return static_cast<double>(count[l]) / static_cast<double>(steps); }
  double density(int l) const { return ncount(l) / (width * dz); }
  std::optional<double> velocity(int l) const;
};

// Accumulates vx of every grain each step; with levels, also per level, the level being fixed
// at the latest assignment (made at the base minimum that opens each cycle). Two sets of sums:
// the cycle's, for the series (every step), and the block's (the measured steps only).
class FlowRecorder {
public:
  FlowRecorder(int nlevels, double y0, double dz, double width, bool stratified);

  // The heights are y, the velocities' x component is summed: disks in 2D, spheres in 3D.
  void assignLevels(const std::vector<Eigen::Vector2d> &x);
  void assignLevels(const std::vector<Eigen::Vector3d> &x);
  // One step's velocities; inBlock: the step is measured, its sums go to the block as well.
  void accumulate(const std::vector<Eigen::Vector2d> &v, bool inBlock);
  void accumulate(const std::vector<Eigen::Vector3d> &v, bool inBlock);
  BlockRecord closeBlock(long endStep);
  // The cycle's row of the series (seriesColumns' order), and a new cycle.
  std::vector<double> closeCycle();

private:
  template <class Point> void assignLevelsOf(const std::vector<Point> &x);
  template <class Point> void accumulateOf(const std::vector<Point> &v, bool inBlock);

  int nlevels_;
  double y0_, dz_, width_;
  bool stratified_;
  std::vector<int> level_;      // per grain; nlevels_ = above
  std::vector<int> byLevel_;    // grain indices grouped by level
  std::vector<int> levelStart_; // level l holds byLevel_[levelStart_[l] .. levelStart_[l + 1])
  std::vector<double> sumVx_;
  std::vector<long long> count_;
  double totalSumVx_ = 0.0;
  long long totalCount_ = 0;
  long steps_ = 0;
  std::vector<double> cycleSumVx_; // the cycle's, as the block's above
  std::vector<long long> cycleCount_;
  double cycleTotalSumVx_ = 0.0;
  long long cycleTotalCount_ = 0;
};

struct LevelSummary {
  int level = 0;
  double z = 0.0;               // (level + 0.5) dz above the valley line
  double count = 0.0;           // mean over blocks of Ncount
  double density = 0.0;         // mean over blocks
  std::optional<double> v, err; // over blocks in which the level was occupied
  int blocksUsed = 0;
};

// All finished blocks of a run and the statistics reported from them.
class BlockSeries {
public:
  void add(BlockRecord block) { blocks_.push_back(std::move(block)); }
  int blocksDone() const { return static_cast<int>(blocks_.size()); }

  std::vector<double> overallValues() const;
  BlockStat overall() const { return blockStat(overallValues()); }
  std::vector<LevelSummary> levels() const;
  int levelsUsed() const;
  double aboveFraction() const;

private:
  std::vector<BlockRecord> blocks_;
};

} // namespace sawtooth_ref
