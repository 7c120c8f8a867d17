// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// Files of the state a run writes besides its measurement: snapshots, force dumps, trajectories.
#pragma once

#include <string>

#include "sawtooth_ref/cell3d.h"
#include "sawtooth_ref/files.h"
#include "sawtooth_ref/integrator.h"

namespace sawtooth_ref {

// Every atom at the current step in LAMMPS's dump layout (id type x y radius vx vy omegaz), as
// the scene deck's snapshot.dump.
void writeSnapshot(const std::string &path, const Simulation &sim);

// "id fx fy tz x y vx vy omega" for every atom, sorted by id, %.17g.
void writeForceDump(const std::string &path, const Simulation &sim);
// In the 3D cell: "id fx fy fz tx ty tz x y z vx vy vz wx wy wz" for every atom (a rod at z = 0:
// its reaction to the spheres, its axis, its velocity).
void writeForceDump(const std::string &path, const CellSimulation &sim);

// "step id x y vx vy omega" for grains, x wrapped into the box like LAMMPS' x; in the 3D cell
// (dimension 3) "step id x y z vx vy vz wx wy wz". Each frame is written whole or not at all
// (RecordFile).
class TrajectoryFile {
public:
  explicit TrajectoryFile(const std::string &path, int dimension = 2);
  void write(const Simulation &sim);
  void write(const CellSimulation &sim);
  void close() { file_.close(); }

private:
  RecordFile file_;
};

} // namespace sawtooth_ref
