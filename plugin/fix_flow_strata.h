// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* fix flow/strata: the stratified horizontal flow of a vibrated granular layer. Grains are
   assigned to levels of thickness dz at each base minimum and keep them for the cycle; vx and
   counts are accumulated per level over every step, recorded per cycle (the series) and, after
   the equilibration cycles, in blocks. The fix also keeps the run's contract: its files, its
   output directory, how it ends. */

#ifndef SAWTOOTH_FIX_FLOW_STRATA_H
#define SAWTOOTH_FIX_FLOW_STRATA_H

#include "fix_atom_levels.h"

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace Sawtooth {
class DirectoryLock;
class StopSignals;
}    // namespace Sawtooth

namespace LAMMPS_NS {

class FixFlowStrata : public FixAtomLevels {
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
  double memory_usage() override;

 private:
  // parameters
  bigint steps_per_cycle, origin;
  double y0, dz;
  double heartbeat;    // seconds between summaries at cycle ends, besides those of block ends
  int nlevels, equilibrate, cycles, blocks, block_cycles;
  bool strata;
  std::string directory, block_file, summary_file, series_file, control_file, resume_file;
  std::vector<std::string> clean_patterns;
  std::vector<std::pair<std::string, std::string>> meta;

  // Sums in the series' column order: sum vx and count over all grains, then per level sum vx
  // and count, then the count above the top level. acc: this rank's, of the current cycle;
  // block_acc: the current block's finished cycles, over all ranks (identical on every rank).
  std::vector<double> acc, block_acc;
  // The order of a step's sums (accumulate): the group's local atoms in index order (members),
  // and those in a level below nlevels by level, in index order within a level (by_level, each
  // level's positions ending at its run's end), with the count above the top. Made again when
  // levels are assigned, after LAMMPS reneighbours (the only time local atoms move or come and
  // go) if the IDs of the scanned atoms (order_tags) changed, and at every step for a dynamic
  // group.
  struct LevelRun {
    int level, end;
  };
  std::vector<int> members, by_level, level_fill;
  std::vector<tagint> order_tags;
  std::vector<LevelRun> level_runs;
  int nabove = 0;
  bigint order_build = -1;
  bool order_valid = false;
  std::vector<double> series;    // a row per finished cycle from step origin on (every rank)
  // finished blocks (identical on all ranks)
  std::vector<std::vector<double>> block_v, block_ncount;
  std::vector<double> block_overall;
  double finished_sum, finished_count, finished_above;    // totals of the finished blocks
  double running_flow;    // mean vx over the measured steps up to the last cycle end
  bigint ngrains;
  // in 3D: the grains' distinct depths (z) when the fix was made, the layers of the grid a new
  // scene builds; a continued run keeps the value its restart file records
  int depths = 1;

  // the run's identity, its process, and how it ends (written into the summary)
  std::string run_id, resumed_from;    // resumed_from: run_id of the run that wrote the restart
  bool resumed;                        // restart() took this fix's record
  bigint first_step;                   // step at which this process's run started
  double wall_done;                    // wall time of this process's finished run commands
  double run_start;                    // when the current run command started (seconds)
  mutable double last_summary;         // when the summary was last written (seconds)
  bool in_run;
  enum class Status { RUNNING, FINISHED, STOPPED } status;
  std::string stop_tag, stop_message, ended_by;
  bool summary_started;    // init() has written the first summary
  bool timeout_forced;     // a control stop ends the run command through LAMMPS's timer
  std::string host, started;
  std::unique_ptr<Sawtooth::DirectoryLock> lock;
  std::unique_ptr<Sawtooth::StopSignals> signals;
  // rank 0: the last restart file written, checked whole at the next step boundary; the first
  // file of the run that could not be written (an io_error at the next step boundary)
  struct RestartRecord {
    bool pending = false;
    std::string path, bytes;
    long offset = 0;
  } restart_written;
  std::string io_failure;

  std::string argument(const char *text) const;
  void read_arguments(int narg, char **arg);
  void claim_directory();
  void start_clean();
  void assign_levels();
  int count_depths() const;
  bool order_holds();
  void order_sums(bool with_levels);
  template <bool STRATA> void accumulate();
  void end_of_cycle(bigint cycle);
  void finish_block();
  bool control_says_stop();
  void stop_on_signal(int signal);
  void check_restart_written();
  void stop_on_io_failure(bool agreed);
  std::string write_block_file() const;
  std::string write_series() const;
  std::string write_summary() const;
  void write_files(bool with_blocks);
  void stopped(const std::string &message, bool collective);
  void process_ended();
  static void on_stop(void *self, const std::string &message, bool collective);
  static void at_exit();
  void check_restart_meta(const std::string &blob);
  void check_restart_protocol(const std::vector<double> &then, bigint step_then);
  std::vector<std::pair<const char *, double>> protocol() const;
  std::vector<std::string> series_columns() const;
  double level_centre(int l) const;
  double density(double count) const;
  static int acc_size(bool strata, int nlevels) { return strata ? 2 * nlevels + 3 : 2; }
  int acc_size() const { return acc_size(strata, nlevels); }
};

}    // namespace LAMMPS_NS

#endif
