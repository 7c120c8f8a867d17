// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// The state files of a run, in layouts the LAMMPS side also writes, so one analysis reads both.
#include "sawtooth_ref/output.h"

#include <tuple>
#include <vector>

namespace sawtooth_ref {

void writeSnapshot(const std::string &path, const Simulation &sim)
{
  const std::vector<AtomRef> order = atomsInIdOrder(sim.grains(), sim.base());
  const Box &box = sim.box();
  std::string text =
      formatText("ITEM: TIMESTEP\n%ld\nITEM: NUMBER OF ATOMS\n%zu\n"
                 "ITEM: BOX BOUNDS pp ff pp\n%.17g %.17g\n%.17g %.17g\n-0.5 0.5\n"
                 "ITEM: ATOMS id type x y radius vx vy omegaz\n",
                 sim.stepIndex(), order.size(), box.xlo, box.xlo + box.length, box.yLow, box.yHigh);
  const Grains &g = sim.grains();
  for (const auto &[id, isBase, k] : order) {
    if (isBase) {
      const Eigen::Vector2d x = sim.basePosition(k);
      text += formatText("%ld 2 %.17g %.17g %.17g 0 %.17g 0\n", id, x.x(), x.y(),
                         0.5 * sim.base().diameter[k], sim.baseVelocity());
    } else {
      text += formatText("%ld 1 %.17g %.17g %.17g %.17g %.17g %.17g\n", id, g.x[k].x(), g.x[k].y(),
                         0.5 * g.diameter[k], g.v[k].x(), g.v[k].y(), g.omega[k]);
    }
  }
  writeFileAtomically(path, text);
}

void writeForceDump(const std::string &path, const Simulation &sim)
{
  const Grains &grains = sim.grains();
  const std::vector<AtomRef> order = atomsInIdOrder(sim.grains(), sim.base());

  std::string text =
      formatText("# id fx fy tz x y vx vy omega  (step %ld, time %.17g; grains: pair + gravity, "
                 "base disks: pair reaction only)\n",
                 sim.stepIndex(), sim.time());
  for (const auto &[id, isBase, k] : order) {
    if (isBase) {
      const Eigen::Vector2d x = sim.basePosition(k);
      text += formatText("%ld %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", id,
                         sim.baseForces()[k].x(), sim.baseForces()[k].y(), sim.baseTorques()[k],
                         x.x(), x.y(), 0.0, sim.baseVelocity(), 0.0);
    } else {
      text += formatText("%ld %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", id,
                         sim.grainForces()[k].x(), sim.grainForces()[k].y(), sim.grainTorques()[k],
                         grains.x[k].x(), grains.x[k].y(), grains.v[k].x(), grains.v[k].y(),
                         grains.omega[k]);
    }
  }
  writeFileAtomically(path, text);
}

TrajectoryFile::TrajectoryFile(const std::string &path)
    : file_(path,
            "# step id x y vx vy omega  (x wrapped into the box, as LAMMPS' x; compare modulo L)\n")
{
}

void TrajectoryFile::write(const Simulation &sim)
{
  const Grains &grains = sim.grains();
  std::string text;
  for (std::size_t i = 0; i < grains.size(); ++i)
    text += formatText("%ld %ld %.17g %.17g %.17g %.17g %.17g\n", sim.stepIndex(), grains.id[i],
                       grains.x[i].x(), grains.x[i].y(), grains.v[i].x(), grains.v[i].y(),
                       grains.omega[i]);
  file_.write(text);
}

} // namespace sawtooth_ref
