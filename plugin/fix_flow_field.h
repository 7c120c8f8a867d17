// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* fix flow/field: the phase- and space-resolved flow field of a vibrated granular layer. Every
   step of the measured cycles each grain adds its count, velocity, mass and kinetic energy to
   the bin of (x folded onto one tooth, height above the valley line, phase of the base cycle);
   the sums are kept per block, so that errors come from block values. With a fix base/contact
   named, every step also adds each level's horizontal impulse (all forces, and the base's part)
   and each base minimum the horizontal momentum its grains carry between levels. */

#ifndef SAWTOOTH_FIX_FLOW_FIELD_H
#define SAWTOOTH_FIX_FLOW_FIELD_H

#include "fix_atom_levels.h"

#include <string>
#include <utility>
#include <vector>

namespace LAMMPS_NS {

class FixFlowField : public FixAtomLevels {
 public:
  FixFlowField(class LAMMPS *, int, char **);
  ~FixFlowField() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void end_of_step() override;
  void post_run() override;

  void write_restart(FILE *) override;
  void restart(char *) override;
  double memory_usage() override;

  // the sums kept per bin, in this order (also the names in the file)
  static constexpr int QUANTITIES = 8;
  // the per-level sums of the horizontal momentum balance ('forces'), in this order
  static constexpr int FORCE_QUANTITIES = 3;

 private:
  // parameters
  bigint steps_per_cycle, origin;
  double y0, tooth_width, dz, x0, amplitude;
  int nx, nz, nphase, equilibrate, cycles, blocks, block_cycles;
  bigint every;    // steps between samples
  bool moving;     // height above the moving base at each step, else at the cycle's start
  std::string file;
  std::string base_id;    // the fix base/contact whose forces are split off ('forces'), or ""
  class FixBaseContact *base_fix;

  // FixAtomLevels::level: each atom's height bin of the current cycle ('height cycle')
  // this rank's sums of the current block: QUANTITIES per bin, then the grain-steps above the
  // top bin and all grain-steps
  std::vector<double> acc;
  // finished blocks, reduced (rank 0 only): the bins' sums, the above and total grain-steps
  std::vector<std::vector<double>> block_sums;
  int blocks_done;
  // the same for the balance sums: FORCE_QUANTITIES x phase x (levels + 'above'), or empty
  std::vector<double> force_acc;
  std::vector<std::vector<double>> force_blocks;
  std::vector<bigint> phase_steps;    // steps of one cycle in each phase bin
  bool restored;                      // the sums come from a restart file
  bigint first_step;                  // the step at which the fix was defined
  bigint ngrains;

  enum class Status { RUNNING, FINISHED, STOPPED } status;
  std::string stop_tag, stop_message;
  bool file_started;

  int bins() const { return nx * nz * nphase; }
  int acc_size() const { return QUANTITIES * bins() + 2; }
  int force_size() const { return base_id.empty() ? 0 : FORCE_QUANTITIES * nphase * (nz + 1); }
  void assign_heights(bool transfer);
  void accumulate(bigint step_in_cycle);
  void accumulate_forces(bigint step_in_cycle, double weight);
  void finish_block();
  void write_files() const;
  void write_file(const std::string &path, const std::string &content) const;
  void stopped(const std::string &message);
  static void on_stop(void *self, const std::string &message, bool collective);
  std::vector<std::pair<const char *, double>> protocol() const;
};

}    // namespace LAMMPS_NS

#endif
