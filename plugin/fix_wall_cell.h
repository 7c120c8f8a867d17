// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* fix wall/cell: the front and back walls of the 3D cell (planes z = zlo and z = zhi moving with
   a fix vibrate base), each met by a grain as pair gran/lj's law meets a grain of diameter 0 at
   the foot of its perpendicular on the wall. */

#ifndef SAWTOOTH_FIX_WALL_CELL_H
#define SAWTOOTH_FIX_WALL_CELL_H

#include "fix.h"

#include "contact_batch.h"
#include "contact_law.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class FixWallCell : public Fix {
 public:
  FixWallCell(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  double compute_scalar() override;
  double compute_vector(int) override;
  // what the run's summary reports of the cell (fix flow/strata)
  double plane(int side) const { return wall[side]; }
  double wall_mu() const { return mu_w; }
  double wall_gamma_s() const { return gamma_s_w; }

 private:
  double wall[2];            // zlo, zhi
  double mu_w, gamma_s_w;    // the walls' Coulomb cap and tangential damping
  std::string vibrate_id;
  class FixVibrate *vibrate = nullptr;
  std::vector<Sawtooth::ContactCoeffs> law;    // per grain type: its eps and gamma_n, the walls'
  bool contact_arms = true;
  Sawtooth::ContactLimits limits;
  bigint forces_step = -1;
  double on_wall[2] = {0.0, 0.0}, on_wall_all[2] = {0.0, 0.0};    // z force of the grains on each
  bigint on_wall_step = -1;
  Sawtooth::ContactBatch3 batch;
  void check_walls() const;
  template <bool CONTACT_ARMS> void compute(int vflag);
  template <bool CONTACT_ARMS> void flush(int contacts);
};

}    // namespace LAMMPS_NS

#endif
