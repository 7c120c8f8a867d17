// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* The stratified-flow measurement of docs/model.md as pure functions: level assignment at a base
   minimum, and block statistics (mean and standard error of block means). */

#ifndef SAWTOOTH_STRATA_STATS_H
#define SAWTOOTH_STRATA_STATS_H

#include <cmath>
#include <limits>
#include <vector>

namespace Sawtooth {

// Level of a grain at height y: floor((y - y0)/dz), clamped below at 0; nlevels means "above".
inline int level_of(double y, double y0, double dz, int nlevels)
{
  const double l = std::floor((y - y0) / dz);
  if (!(l >= 0.0)) return 0;
  if (l >= nlevels) return nlevels;
  return (int) l;
}

struct BlockStat {
  double mean;    // mean of the block values
  double err;     // sample standard deviation (n-1) / sqrt(n); NaN (no estimate) for n < 2
  int n;          // number of blocks that had a value
};

inline BlockStat block_stat(const std::vector<double> &values)
{
  BlockStat s{0.0, std::numeric_limits<double>::quiet_NaN(), (int) values.size()};
  if (s.n == 0) return s;
  for (double v : values) s.mean += v;
  s.mean /= s.n;
  if (s.n < 2) return s;
  double ss = 0.0;
  for (double v : values) ss += (v - s.mean) * (v - s.mean);
  s.err = std::sqrt(ss / (s.n - 1)) / std::sqrt((double) s.n);
  return s;
}

}    // namespace Sawtooth

#endif
