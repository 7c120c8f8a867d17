// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// The per-cycle series of a run (series.npy): one row per base cycle from step 0, the sums the
// blocks are made of, so that any estimator can be applied to them after the run.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace sawtooth_ref {

// sum_vx, count; with levels, sum_vx_l and count_l for l = 0 .. nlevels - 1, then count_above.
std::vector<std::string> seriesColumns(int nlevels, bool stratified);

// A matrix of doubles (rows x columns, row after row) in NumPy's .npy format version 1.0:
// dtype '<f8', C order.
std::string npyMatrix(const std::vector<double> &values, std::size_t columns);
// An array of any shape (C order: the last axis varies fastest) in the same format.
std::string npyArray(const std::vector<double> &values, const std::vector<std::size_t> &shape);

class CycleSeries {
public:
  explicit CycleSeries(std::vector<std::string> columns) : columns_(std::move(columns)) {}

  // The row of the cycle that just ended, in the order of columns().
  void add(const std::vector<double> &row);
  long cycles() const { return static_cast<long>(values_.size() / columns_.size()); }
  const std::vector<std::string> &columns() const { return columns_; }
  std::string npy() const { return npyMatrix(values_, columns_.size()); }

private:
  std::vector<std::string> columns_;
  std::vector<double> values_;
};

} // namespace sawtooth_ref
