// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// Files a run writes: strata.dat (fix ave/chunk layout), summary.json, force dumps, trajectories.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "sawtooth_ref/integrator.h"
#include "sawtooth_ref/params.h"
#include "sawtooth_ref/strata.h"

namespace sawtooth_ref {

// Writes content to path + ".tmp" and renames it over path, so readers never see half a file.
void writeFileAtomically(const std::string &path, const std::string &content);

// Every atom as (id, is a base disk, index in its array), sorted by id: the order of the
// LAMMPS-style outputs.
struct AtomRef {
  long id;
  bool isBase;
  std::size_t index;
  bool operator<(const AtomRef &o) const { return id < o.id; }
};
std::vector<AtomRef> atomsInIdOrder(const Simulation &sim);

// One "fix ave/chunk" record per finished block, flushed at once.
class StrataFile {
public:
  explicit StrataFile(const std::string &path);
  ~StrataFile();
  StrataFile(const StrataFile &) = delete;
  StrataFile &operator=(const StrataFile &) = delete;
  void write(const BlockRecord &block);

private:
  std::FILE *file_ = nullptr;
  std::string path_;
};

struct RunInfo {
  const Params *params = nullptr;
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

// summary.json, replaced atomically (temporary file + rename).
void writeSummary(const std::string &path, const RunInfo &info, const BlockSeries &series);

// Every atom at the current step in LAMMPS's dump layout (id type x y radius vx vy omegaz), as
// the scene deck's snapshot.dump.
void writeSnapshot(const std::string &path, const Simulation &sim);

// "id fx fy tz x y vx vy omega" for every atom, sorted by id, %.17g.
void writeForceDump(const std::string &path, const Simulation &sim);

// "step id x y vx vy omega" for grains, x wrapped into the box like LAMMPS' x.
class TrajectoryFile {
public:
  explicit TrajectoryFile(const std::string &path);
  ~TrajectoryFile();
  TrajectoryFile(const TrajectoryFile &) = delete;
  TrajectoryFile &operator=(const TrajectoryFile &) = delete;
  void write(const Simulation &sim);

private:
  std::FILE *file_ = nullptr;
  std::string path_;
};

} // namespace sawtooth_ref
