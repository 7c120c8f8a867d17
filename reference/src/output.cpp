// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// The state files of a run, in layouts the LAMMPS side also writes, so one analysis reads both.
#include "sawtooth_ref/output.h"

#include <algorithm>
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

void writeForceDump(const std::string &path, const CellSimulation &sim)
{
  const Spheres &g = sim.grains();
  std::vector<Eigen::Vector3d> baseForce, baseTorque;
  sim.baseReactions(baseForce, baseTorque);
  std::vector<AtomRef> order;
  for (std::size_t i = 0; i < g.size(); ++i)
    order.push_back({g.id[i], false, i});
  for (std::size_t b = 0; b < sim.base().size(); ++b)
    order.push_back({sim.base().id[b], true, b});
  std::sort(order.begin(), order.end());
  std::string text = formatText(
      "# id fx fy fz tx ty tz x y z vx vy vz wx wy wz  (step %ld, time %.17g; 3D cell %s; "
      "spheres: pairs + rods + walls + gravity, rods: their reaction to the spheres)\n",
      sim.stepIndex(), sim.time(), sim.cell().name());
  const auto row = [&text](long id, const Eigen::Vector3d &f, const Eigen::Vector3d &t,
                           const Eigen::Vector3d &x, const Eigen::Vector3d &v,
                           const Eigen::Vector3d &w) {
    text += formatText("%ld", id);
    for (const Eigen::Vector3d *q : {&f, &t, &x, &v, &w})
      text += formatText(" %.17g %.17g %.17g", q->x(), q->y(), q->z());
    text += "\n";
  };
  for (const auto &[id, isBase, k] : order) {
    if (isBase) {
      const Eigen::Vector2d x = sim.basePosition(k);
      row(id, baseForce[k], baseTorque[k], Eigen::Vector3d(x.x(), x.y(), 0.0),
          Eigen::Vector3d(0.0, sim.baseVelocity(), 0.0), Eigen::Vector3d::Zero());
    } else {
      row(id, sim.grainForces()[k], sim.grainTorques()[k], g.x[k], g.v[k], g.omega[k]);
    }
  }
  writeFileAtomically(path, text);
}

TrajectoryFile::TrajectoryFile(const std::string &path, int dimension)
    : file_(path, dimension == 3 ? "# step id x y z vx vy vz wx wy wz  (x wrapped into the box, "
                                   "as LAMMPS' x; compare modulo L)\n"
                                 : "# step id x y vx vy omega  (x wrapped into the box, as "
                                   "LAMMPS' x; compare modulo L)\n")
{
}

void TrajectoryFile::write(const CellSimulation &sim)
{
  const Spheres &g = sim.grains();
  std::string text;
  for (std::size_t i = 0; i < g.size(); ++i)
    text += formatText("%ld %ld %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n",
                       sim.stepIndex(), g.id[i], g.x[i].x(), g.x[i].y(), g.x[i].z(), g.v[i].x(),
                       g.v[i].y(), g.v[i].z(), g.omega[i].x(), g.omega[i].y(), g.omega[i].z());
  file_.write(text);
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
