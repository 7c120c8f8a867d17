// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// The flow field (--field yes): per-bin sums over the measured steps, the bins being x folded
// onto one tooth, the height above the valley line and the phase of the base cycle; what fix
// flow/field does in LAMMPS, in its file layout (field.json and field.npy).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "sawtooth_ref/json.h"

namespace sawtooth_ref {

struct Grains;

struct FieldGrid {
  int nx = 1, nz = 1, nphase = 1;
  double toothWidth = 1.0;
  double x0 = 0.0;        // a valley's x
  double y0 = 0.0;        // the valley line at the base's lowest position
  double dz = 1.0;        // bin height
  bool moving = false;    // height above the base where it is now, else at the cycle's start
  double amplitude = 0.0; // of the base, for moving
  long stepsPerCycle = 1;
  long every = 1; // steps between samples, dividing stepsPerCycle
};

// The sums kept per bin, in this order (the names of the file).
inline constexpr int fieldQuantities = 8;
inline const char *const fieldQuantityNames[fieldQuantities] = {
    "count", "sum_vx", "sum_vy", "sum_m", "sum_mvx", "sum_mvy", "sum_mv2", "sum_mvxvy"};

class FieldRecorder {
public:
  explicit FieldRecorder(const FieldGrid &grid);

  // At a base minimum: each grain's height bin for the cycle (height cycle).
  void assignHeights(const std::vector<Eigen::Vector2d> &x);
  // One sampled step, inCycle = steps since the cycle's base minimum modulo N.
  void accumulate(long inCycle, const Grains &grains);
  void closeBlock();
  int blocksDone() const { return static_cast<int>(blocks_.size()); }
  // The finished blocks' sums, shape (blocks, quantity, phase, z, x), as .npy.
  std::string npy() const;
  // The grid, the steps of a cycle in each phase bin, the layout and the per-block tallies.
  Json describe() const;

private:
  int bins() const { return grid_.nx * grid_.nz * grid_.nphase; }
  FieldGrid grid_;
  std::vector<long> phaseSteps_;
  std::vector<int> zbin_;            // per grain, height cycle
  std::vector<double> sums_;         // the current block, fieldQuantities per bin
  double above_ = 0.0, total_ = 0.0; // grain-steps above the top bin, all grain-steps
  std::vector<std::vector<double>> blocks_;
  std::vector<double> blockAbove_, blockTotal_;
};

} // namespace sawtooth_ref
