// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// Level bookkeeping and block statistics, line by line as docs/model.md defines them.
#include "sawtooth_ref/strata.h"

#include <algorithm>

namespace sawtooth_ref {

BlockStat blockStat(const std::vector<double> &values)
{
  BlockStat out;
  out.n = static_cast<int>(values.size());
  if (out.n == 0) return out;
  double sum = 0.0;
  for (const double x : values)
    sum += x;
  out.mean = sum / out.n;
  if (out.n < 2) return out;
  double squares = 0.0;
  for (const double x : values)
    squares += (x - out.mean) * (x - out.mean);
  out.err = std::sqrt(squares / (out.n - 1)) / std::sqrt(static_cast<double>(out.n));
  return out;
}

std::optional<double> BlockRecord::velocity(int l) const
{
  if (count[l] == 0) return std::nullopt;
  return sumVx[l] / static_cast<double>(count[l]);
}

FlowRecorder::FlowRecorder(int nlevels, double y0, double dz, double width, bool stratified)
    : nlevels_(stratified ? nlevels : 0), y0_(y0), dz_(dz), width_(width), stratified_(stratified),
      sumVx_(nlevels_ + 1, 0.0), count_(nlevels_ + 1, 0), cycleSumVx_(nlevels_ + 1, 0.0),
      cycleCount_(nlevels_ + 1, 0)
{
}

namespace {

// term(0) + ... + term(n - 1) in four interleaved partial sums: one running sum would make every
// addition wait for the previous one (the recorder then cost 5 % of a step).
template <class Term> double sum4(std::size_t n, Term term)
{
  double s[4] = {0.0, 0.0, 0.0, 0.0};
  std::size_t k = 0;
  for (; k + 4 <= n; k += 4)
    for (std::size_t u = 0; u < 4; ++u)
      s[u] += term(k + u);
  for (; k < n; ++k)
    s[0] += term(k);
  return (s[0] + s[1]) + (s[2] + s[3]);
}

} // namespace

template <class Point> void FlowRecorder::assignLevelsOf(const std::vector<Point> &x)
{
  if (!stratified_) return;
  // The grains grouped by level (counting sort, ascending index within a level): each step then
  // sums a level's vx without a store per grain.
  level_.resize(x.size());
  levelStart_.assign(nlevels_ + 2, 0);
  for (std::size_t i = 0; i < x.size(); ++i) {
    level_[i] = levelOf(x[i].y(), y0_, dz_, nlevels_);
    ++levelStart_[level_[i] + 1];
  }
  for (int l = 0; l <= nlevels_; ++l)
    levelStart_[l + 1] += levelStart_[l];
  std::vector<int> cursor(levelStart_.begin(), levelStart_.end() - 1);
  byLevel_.resize(x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    byLevel_[cursor[level_[i]]++] = static_cast<int>(i);
}

template <class Point> void FlowRecorder::accumulateOf(const std::vector<Point> &v, bool inBlock)
{
  const long long grains = static_cast<long long>(v.size());
  cycleTotalCount_ += grains;
  if (inBlock) {
    totalCount_ += grains;
    ++steps_;
  }
  if (!stratified_) {
    const double step = sum4(v.size(), [&](std::size_t i) { return v[i].x(); });
    cycleTotalSumVx_ += step;
    if (inBlock) totalSumVx_ += step;
    return;
  }
  double step = 0.0;
  for (int l = 0; l <= nlevels_; ++l) {
    const int first = levelStart_[l], last = levelStart_[l + 1];
    const int *members = byLevel_.data() + first;
    const double s = sum4(static_cast<std::size_t>(last - first),
                          [&](std::size_t k) { return v[members[k]].x(); });
    cycleSumVx_[l] += s;
    cycleCount_[l] += last - first;
    if (inBlock) {
      sumVx_[l] += s;
      count_[l] += last - first;
    }
    step += s;
  }
  cycleTotalSumVx_ += step;
  if (inBlock) totalSumVx_ += step;
}

void FlowRecorder::assignLevels(const std::vector<Eigen::Vector2d> &x)
{
  assignLevelsOf(x);
}

void FlowRecorder::assignLevels(const std::vector<Eigen::Vector3d> &x)
{
  assignLevelsOf(x);
}

void FlowRecorder::accumulate(const std::vector<Eigen::Vector2d> &v, bool inBlock)
{
  accumulateOf(v, inBlock);
}

void FlowRecorder::accumulate(const std::vector<Eigen::Vector3d> &v, bool inBlock)
{
  accumulateOf(v, inBlock);
}

std::vector<double> FlowRecorder::closeCycle()
{
  std::vector<double> row = {cycleTotalSumVx_, static_cast<double>(cycleTotalCount_)};
  if (stratified_) {
    for (int l = 0; l < nlevels_; ++l) {
      row.push_back(cycleSumVx_[l]);
      row.push_back(static_cast<double>(cycleCount_[l]));
    }
    row.push_back(static_cast<double>(cycleCount_[nlevels_]));
  }
  std::fill(cycleSumVx_.begin(), cycleSumVx_.end(), 0.0);
  std::fill(cycleCount_.begin(), cycleCount_.end(), 0);
  cycleTotalSumVx_ = 0.0;
  cycleTotalCount_ = 0;
  return row;
}

BlockRecord FlowRecorder::closeBlock(long endStep)
{
  BlockRecord block;
  block.endStep = endStep;
  block.steps = steps_;
  block.overall = totalCount_ > 0 ? totalSumVx_ / static_cast<double>(totalCount_) : 0.0;
  block.sumVx.assign(sumVx_.begin(), sumVx_.begin() + nlevels_);
  block.count.assign(count_.begin(), count_.begin() + nlevels_);
  block.aboveCount = count_[nlevels_];
  block.totalCount = totalCount_;
  block.width = width_;
  block.dz = dz_;

  std::fill(sumVx_.begin(), sumVx_.end(), 0.0);
  std::fill(count_.begin(), count_.end(), 0);
  totalSumVx_ = 0.0;
  totalCount_ = 0;
  steps_ = 0;
  return block;
}

std::vector<double> BlockSeries::overallValues() const
{
  std::vector<double> values;
  for (const BlockRecord &b : blocks_)
    values.push_back(b.overall);
  return values;
}

std::vector<LevelSummary> BlockSeries::levels() const
{
  std::vector<LevelSummary> out;
  if (blocks_.empty()) return out;
  const int nlevels = blocks_.front().levels();
  const double dz = blocks_.front().dz;
  for (int l = 0; l < nlevels; ++l) {
    LevelSummary s;
    s.level = l;
    s.z = (l + 0.5) * dz;
    std::vector<double> velocities;
    for (const BlockRecord &b : blocks_) {
      s.count += b.ncount(l);
      s.density += b.density(l);
      if (const auto v = b.velocity(l)) velocities.push_back(*v);
    }
    s.count /= blocksDone();
    s.density /= blocksDone();
    s.blocksUsed = static_cast<int>(velocities.size());
    if (s.blocksUsed > 0) {
      const BlockStat me = blockStat(velocities);
      s.v = me.mean;
      if (me.n >= 2) s.err = me.err;
    }
    out.push_back(s);
  }
  return out;
}

int BlockSeries::levelsUsed() const
{
  int used = 0;
  for (const LevelSummary &s : levels())
    if (s.blocksUsed > 0) ++used;
  return used;
}

double BlockSeries::aboveFraction() const
{
  long long above = 0, total = 0;
  for (const BlockRecord &b : blocks_) {
    above += b.aboveCount;
    total += b.totalCount;
  }
  return total > 0 ? static_cast<double>(above) / static_cast<double>(total) : 0.0;
}

} // namespace sawtooth_ref
