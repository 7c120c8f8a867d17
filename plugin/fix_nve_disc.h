// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* fix nve/disc: velocity-Verlet integration of 2D disks (x, y, omega_z; inertia m r^2 / 2) with
   optional uniform gravity along -y, in two passes over the atoms per step; in 3D, of a slab of
   such disks in the plane z = 0. */

#ifndef SAWTOOTH_FIX_NVE_DISC_H
#define SAWTOOTH_FIX_NVE_DISC_H

#include "fix.h"

#include <vector>

namespace LAMMPS_NS {

class FixNVEDisc : public Fix {
 public:
  FixNVEDisc(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void initial_integrate(int) override;
  void final_integrate() override;

 private:
  double g;           // gravitational acceleration along -y (0: none)
  double dtv, dtf;    // dt and dt/2 (force-to-velocity units)
  void add_gravity();
  void check_slab();

 private:
  // Each atom slot's half-step factors dt/(2m) and dt/(2I) (I = m r^2/2), in arrays side by side,
  // with the mass and radius they were computed from: a slot whose atom has that mass and radius
  // (any atom, after sorting or migration) keeps them, so a factor is divided out again only when
  // they differ.
  struct Factors {
    std::vector<double> mass, radius, translate, rotate;
  } factors;
  void update_factors(int n);
};

}    // namespace LAMMPS_NS

#endif
