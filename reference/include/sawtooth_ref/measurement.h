// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// The flow measurement of one run and its files, strata.dat, series.npy and summary.json: what
// fix flow/strata does in LAMMPS.
#pragma once

#include <chrono>
#include <optional>
#include <string>

#include "sawtooth_ref/cell3d.h"
#include "sawtooth_ref/files.h"
#include "sawtooth_ref/flow_field.h"
#include "sawtooth_ref/integrator.h"
#include "sawtooth_ref/params.h"
#include "sawtooth_ref/series.h"
#include "sawtooth_ref/stop.h"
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
  long cyclesDone = 0; // whole cycles run
  double wallTime = 0.0;
  std::string runId;              // no other run shares it
  std::string status = "running"; // running | finished | stopped
  std::string stopTag; // when stopped: step_limit, overlap_limit, non_finite, ... or error
  std::string stopMessage;
  std::string endedBy; // when finished: cycles, control, or steps (--steps cut it short)
  // the process, so that a reader tells a live run from a dead one
  std::string host;
  long pid = 0;
  std::string started;              // UTC, ISO 8601
  std::optional<CellGeometry> cell; // the 3D cell's, for its summary
};

// The protocol of docs/model.md: the first `equilibrate` cycles are discarded; then every
// grain's vx is summed at the end of each step, by the level the grain was given at the base
// minimum that opens the cycle; every block_cycles cycles a block closes, its record goes to
// strata.dat and the summary is replaced. Every cycle from step 0 on gives a row of the series
// (series.npy), written at the end of the equilibration, at every block end and when the run
// ends. With --field yes the flow field's sums go to their own blocks (field.npy, field.json,
// written at the start, at each of its block ends and when the run ends). Without measuring
// (--steps alone) it writes nothing and only reports progress. With --field_forces yes the
// field's levels also sum their horizontal momentum balance (field.forces.npy).
class Measurement {
public:
  using Seconds = std::chrono::duration<double>;
  // The summary is rewritten (and progress reported) at least this often, at a cycle's end.
  static constexpr Seconds defaultHeartbeat{60.0};

  explicit Measurement(const Params &params, Seconds heartbeat = defaultHeartbeat);

  // Before the set-up forces: the run's description, the first summary ("running"), the
  // levels of the first cycle; the wall clock starts.
  void start(const Simulation &sim);
  // The same for the 3D cell (no flow field).
  void start(const CellSimulation &sim);
  // After each step: the sums, a cycle or block that ends, the levels for the cycle that
  // begins; forces are the step's, for the field's balance (--field_forces yes). True when the
  // control file ends the run at this block's end.
  bool endOfStep(long step, const Grains &grains, const StepForces &forces = {});
  bool endOfStep(long step, const Spheres &grains);
  // The run stops at `step` (a tag of InstabilityError or RunStop, or "error"): the summary and
  // the series say so; a file that cannot be written then is reported, the stop kept.
  void stopped(long step, const std::string &tag, const std::string &message);
  // After the last step: the run finished, its steps and their wall time.
  void postRun(long step);
  // The final series and summary, and the results on standard output.
  void finish();

  double wallTime() const { return info_.wallTime; }

private:
  // start's first part, for either scene: the run's description and the clock.
  template <class Sim> void begin(const Sim &sim);
  // start's files: strata.dat's header, then (after the field's) the series and the summary.
  void startStrata();
  void startFiles();
  // endOfStep's last part: a cycle's end, the levels for the cycle that begins.
  template <class Point> bool closeStep(long step, long since, const std::vector<Point> &x);
  // Levels are assigned at the base minimum that opens each cycle, before its first step: at
  // the end of the step `since` steps after the start.
  bool opensCycle(long since) const;
  // The field's part of endOfStep (--field yes).
  void fieldEndOfStep(long step, long since, const Grains &grains, const StepForces &forces);
  // True when the control file ends the run here.
  bool endOfCycle(long step, long since);
  // True when the control file says stop.
  bool finishBlock(long step);
  bool controlSaysStop() const;
  void writeBlockRecord(const BlockRecord &block);
  void beat(long step);
  void writeSeries() const;
  void writeSummary() const;
  // field.npy and field.json (--field yes), replaced atomically.
  void writeField(long step) const;
  double secondsStepping() const;

  const Params &params_;
  const bool measuring_;
  const std::string summaryPath_;
  const long stepsPerCycle_;
  // the measured steps, counted from the start: firstMeasured_ + 1 .. lastMeasured_
  const long firstMeasured_;
  const long lastMeasured_;
  const long blockSteps_;
  const long fieldBlockSteps_;
  const long totalSteps_;
  const Seconds heartbeat_;
  RunInfo info_;
  std::optional<FlowRecorder> recorder_;
  std::optional<FieldRecorder> field_; // --field yes
  BlockSeries blocks_;
  CycleSeries cycles_;
  std::string strataText_; // strata.dat as it stands: replaced whole at each block end
  bool controlStop_ = false;
  std::chrono::steady_clock::time_point stepping_;
  std::chrono::steady_clock::time_point lastBeat_;
};

} // namespace sawtooth_ref
