// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* fix vibrate: rigid sinusoidal translation of a group along one axis, x = x_rest + A(1 - cos
   2 pi f t) with its exact velocity, computed directly each step (the vibrating base). */

#ifndef SAWTOOTH_FIX_VIBRATE_H
#define SAWTOOTH_FIX_VIBRATE_H

#include "fix.h"

namespace LAMMPS_NS {

class FixVibrate : public Fix {
 public:
  FixVibrate(class LAMMPS *, int, char **);
  ~FixVibrate() override;
  int setmask() override;
  void init() override;
  void initial_integrate(int) override;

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

  // The motion at the current step, for fix base/contact: the axis, the displacement from the
  // rest coordinate along it and the speed, and each local atom's rest coordinate.
  int vibration_axis() const { return axis; }
  void motion_now(double &displacement, double &speed) const;
  const double *rest_coordinates() const { return rest; }

 private:
  double amplitude, frequency;
  int axis;        // 0, 1, 2: x, y, z
  double *rest;    // per-atom coordinate along the axis at phase 0 (the lowest position)

  double time_now() const;
};

}    // namespace LAMMPS_NS

#endif
