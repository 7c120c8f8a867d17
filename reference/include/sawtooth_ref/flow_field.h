// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// The flow field (--field yes): per-bin sums over the measured steps, the bins being x folded
// onto one tooth, the height above the valley line and the phase of the base cycle; with
// --field_forces yes the levels' horizontal momentum balance per phase bin; what fix flow/field
// does in LAMMPS, in its file layout (field.json, field.npy, field.forces.npy).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "sawtooth_ref/cell_list.h"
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
  long every = 1;      // steps between samples, dividing stepsPerCycle
  bool forces = false; // the levels' momentum balance (height cycle only)
};

// The sums kept per bin, in this order (the names of the file).
inline constexpr int fieldQuantities = 8;
inline const char *const fieldQuantityNames[fieldQuantities] = {
    "count", "sum_vx", "sum_vy", "sum_m", "sum_mvx", "sum_mvy", "sum_mv2", "sum_mvxvy"};

// The balance's sums per level (the nz bins, then the grains above as level nz), in this order.
inline constexpr int forceQuantities = 3;
inline const char *const forceQuantityNames[forceQuantities] = {"impulse_x", "base_impulse_x",
                                                                "transfer_x"};

// The horizontal forces on the grains at the end of a step: all of them (the pair forces of
// grains and base; gravity is vertical), and the base's contacts', each (grain, fx).
struct StepForces {
  const std::vector<Eigen::Vector2d> *total = nullptr;
  const PairIndex *basePair = nullptr; // basePair[c].i: the grain of contact c
  const double *baseFx = nullptr;
  std::size_t baseContacts = 0;
};

class FieldRecorder {
public:
  explicit FieldRecorder(const FieldGrid &grid);

  // At a base minimum: each grain's height bin for the cycle (height cycle). With transfer (a
  // measured minimum, forces on), a grain that changes level carries m vx out of its old
  // level's transfer_x into its new one's, in phase bin 0.
  void assignHeights(const Grains &grains, bool transfer = false);
  // One sampled step, inCycle = steps since the cycle's base minimum modulo N.
  void accumulate(long inCycle, const Grains &grains);
  // One step of the balance (forces on): each grain's weight f_x and its base contacts'
  // weight f_x go to its level's impulse_x and base_impulse_x in the phase bin of inCycle;
  // weight is dt, or dt/2 at a minimum (velocity Verlet's trapezoid rule: the minimum's step
  // counts half to the cycle it ends and half to the one it opens).
  void accumulateForces(long inCycle, double weight, const StepForces &forces);
  void closeBlock();
  int blocksDone() const { return blocksDone_; }
  // The finished blocks' sums, shape (blocks, quantity, phase, z, x), as .npy.
  std::string npy() const;
  // The finished blocks' balance, shape (blocks, 3, phase, nz + 1), as .npy (forces on).
  std::string forcesNpy() const;
  // The grid, the steps of a cycle in each phase bin, the layout and the per-block tallies.
  Json describe() const;

private:
  int bins() const { return grid_.nx * grid_.nz * grid_.nphase; }
  int phaseOf(long inCycle) const
  {
    return static_cast<int>(inCycle % grid_.stepsPerCycle * grid_.nphase / grid_.stepsPerCycle);
  }
  // index of a balance sum in forceSums_: quantity, phase, level
  std::size_t forceIndex(int quantity, int phase, int level) const
  {
    return (static_cast<std::size_t>(quantity) * grid_.nphase + phase) * (grid_.nz + 1) + level;
  }
  FieldGrid grid_;
  std::vector<long> phaseSteps_;
  std::vector<int> zbin_;            // per grain, height cycle
  std::vector<double> sums_;         // the current block, fieldQuantities per bin
  double above_ = 0.0, total_ = 0.0; // grain-steps above the top bin, all grain-steps
  int blocksDone_ = 0;
  std::vector<double> fileValues_; // the finished blocks in the file's layout
  std::vector<double> blockAbove_, blockTotal_;
  std::vector<double> forceSums_;   // the current block's balance (forces on)
  std::vector<double> forceValues_; // the finished blocks' balance, in the file's layout
  // each grain's impulses in the pending phase bin (see accumulateForces), and that bin
  std::vector<double> grainImpulse_, grainBaseImpulse_;
  int pendingPhase_ = -1;
  void flushForces();
};

} // namespace sawtooth_ref
