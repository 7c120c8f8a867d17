// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// The flow measurement of one run and its files, strata.dat and summary.json: what fix
// flow/strata does in LAMMPS.
#pragma once

#include <chrono>
#include <optional>
#include <string>

#include "sawtooth_ref/files.h"
#include "sawtooth_ref/integrator.h"
#include "sawtooth_ref/params.h"
#include "sawtooth_ref/strata.h"

namespace sawtooth_ref {

// What summary.json says about the run besides its blocks.
struct RunInfo {
  std::string variant;
  long stepsPerCycle = 0;
  double dtUsed = 0.0;
  std::size_t grains = 0;
  std::size_t baseDisks = 0;
  Box box;              // effective box: y outside [ylo, yhi] is a lost grain
  double valleyY = 0.0; // z = 0 of the levels
  long firstStep = 0;   // the step the run starts from
  long step = 0;        // the step of the summary
  long stepsDone = 0;
  double wallTime = 0.0;
  std::string runId;              // no other run shares it
  std::string status = "running"; // running | finished | stopped
  std::string stopTag; // when stopped: step_limit, overlap_limit, non_finite, ... or error
  std::string stopMessage;
};

// The protocol of docs/model.md: the first `equilibrate` cycles are discarded; then every
// grain's vx is summed at the end of each step, by the level the grain was given at the base
// minimum that opens the cycle; every block_cycles cycles a block closes, its record goes to
// strata.dat and the summary is replaced. Without measuring (--steps alone) it writes nothing.
class Measurement {
public:
  // Removes a summary an earlier run left in params.out: it must not pass for this run's, even
  // if this one fails before it writes its own.
  explicit Measurement(const Params &params);

  // After the set-up forces: the run's description, strata.dat, the first summary ("running"),
  // the levels of a first cycle that is measured; the wall clock starts.
  void start(const Simulation &sim);
  // After each step: the sums, a block that ends, the levels for the cycle that begins.
  void endOfStep(long step, const Grains &grains);
  // The run stops at `step` (an InstabilityError's tag, or "error"): the summary says so.
  void stopped(long step, const std::string &tag, const std::string &message);
  // After the last step: the run finished, its steps and their wall time.
  void postRun(long step);
  // The final summary, and the results on standard output.
  void finish();

  double wallTime() const { return info_.wallTime; }

private:
  // Levels are assigned at the base minimum that opens each measured cycle, before its first
  // step: at the end of the step `since` steps after the start.
  bool opensMeasuredCycle(long since) const;
  void finishBlock(long step);
  void writeBlockRecord(const BlockRecord &block);
  void writeSummary() const;
  double secondsStepping() const;

  const Params &params_;
  const bool measuring_;
  const std::string summaryPath_;
  const long stepsPerCycle_;
  // the measured steps, counted from the start: firstMeasured_ + 1 .. lastMeasured_
  const long firstMeasured_;
  const long lastMeasured_;
  const long blockSteps_;
  RunInfo info_;
  std::optional<FlowRecorder> recorder_;
  BlockSeries series_;
  std::optional<RecordFile> strataFile_;
  std::chrono::steady_clock::time_point stepping_;
};

} // namespace sawtooth_ref
