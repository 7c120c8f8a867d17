// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* fix flow/strata: the stratified horizontal flow of a vibrated granular layer. Grains are
   assigned to levels of thickness dz at each base minimum and keep them for the cycle; vx and
   counts are accumulated per level over every step, after the equilibration cycles, in blocks. */

#ifndef SAWTOOTH_FIX_FLOW_STRATA_H
#define SAWTOOTH_FIX_FLOW_STRATA_H

#include "fix.h"

#include <string>
#include <utility>
#include <vector>

namespace LAMMPS_NS {

class FixFlowStrata : public Fix {
 public:
  FixFlowStrata(class LAMMPS *, int, char **);
  ~FixFlowStrata() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void end_of_step() override;
  void post_run() override;

  double compute_vector(int) override;
  double compute_array(int, int) override;

  void write_restart(FILE *) override;
  void restart(char *) override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override { return 2; }
  int maxsize_restart() override { return 2; }
  double memory_usage() override;

 private:
  // parameters
  bigint steps_per_cycle, origin;
  double y0, dz;
  int nlevels, equilibrate, cycles, blocks, block_cycles;
  bool strata;
  std::string block_file, summary_file;
  std::vector<std::pair<std::string, std::string>> meta;

  // per-atom level of the current cycle (as double so it travels in exchange buffers)
  double *level;

  // local accumulators of the current block: per level sum vx, count; then above and total
  std::vector<double> acc;
  // finished blocks (identical on all ranks)
  std::vector<std::vector<double>> block_v, block_ncount;
  std::vector<double> block_overall;
  double finished_sum, finished_count, finished_above;    // totals of the finished blocks
  double running_flow;    // mean vx over the measured steps up to the last cycle end
  bigint ngrains;

  // the run's identity and how it ends (written into the summary)
  std::string run_id, resumed_from;    // resumed_from: run_id of the run that wrote the restart
  bigint first_step;                   // step at which this process's run started
  double wall_done;                    // wall time of this process's finished run commands
  double run_start;                    // MPI_Wtime() at the start of the current run command
  bool in_run;
  enum class Status { RUNNING, FINISHED, STOPPED } status;
  std::string stop_tag, stop_message;
  bool summary_started;    // setup() has written the first summary

  void assign_levels();
  template <bool STRATA> void accumulate();
  void finish_block();
  void write_block_file() const;
  void write_summary() const;
  void stopped(const std::string &message);
  static void on_stop(void *self, const std::string &message);
  void check_restart_meta(const std::string &blob);
  std::vector<std::pair<const char *, double>> protocol() const;
  double level_centre(int l) const;
  double density(double count) const;
  // the per-step accumulators: per level sum vx and count, the above-top count, then the
  // overall sum and count (the last two)
  static int acc_size(bool strata, int nlevels) { return strata ? 2 * nlevels + 3 : 2; }
  int acc_size() const { return acc_size(strata, nlevels); }
};

}    // namespace LAMMPS_NS

#endif
