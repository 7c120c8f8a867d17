// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* fix vibrate: prescribed rigid vibration x = x_rest + A(1 - cos 2 pi f t), v = 2 pi f A
   sin 2 pi f t along one non-periodic axis, the other velocity components zero, t = step dt.
   The formula is evaluated directly: no equal-style variables to parse every step. */

#include "fix_vibrate.h"

#include "style_args.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "math_const.h"
#include "memory.h"
#include "update.h"

#include <cmath>
#include <string>

using namespace LAMMPS_NS;
using namespace FixConst;

static const char *const CMD = "fix vibrate";

// Offset of the vibration from its lowest position at phase w t.
static inline double displacement(double amplitude, double phase)
{
  return amplitude * (1.0 - std::cos(phase));
}

static inline double speed(double amplitude, double omega, double phase)
{
  return amplitude * omega * std::sin(phase);
}

FixVibrate::FixVibrate(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg), rest(nullptr)
{
  if (narg != 5 && narg != 7)
    error->all(FLERR, "{}: expected 'fix ID group vibrate A f [axis x|y|z]', got {} arguments", CMD,
               narg);
  amplitude = Sawtooth::real_arg(error, CMD, "A", arg[3], Sawtooth::non_negative());
  frequency = Sawtooth::real_arg(error, CMD, "f", arg[4], Sawtooth::non_negative());
  axis = 1;
  if (narg == 7) {
    const std::string key = arg[5], value = arg[6];
    if (key != "axis") error->all(FLERR, "{}: unknown keyword {}; allowed: axis", CMD, key);
    if (value == "x")
      axis = 0;
    else if (value == "y")
      axis = 1;
    else if (value == "z")
      axis = 2;
    else
      error->all(FLERR, "{}: axis = {} is not allowed; it must be x, y or z", CMD, value);
  }
  if (axis == 2 && domain->dimension == 2) error->all(FLERR, "{}: axis z in a 2D system", CMD);
  if (domain->periodicity[axis])
    error->all(FLERR,
               "{}: the {} axis is periodic; the vibration must be along a non-periodic "
               "axis",
               CMD, "xyz"[axis]);

  time_integrate = 1;
  restart_peratom = 1;
  create_attribute = 1;
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);

  for (int i = 0; i < atom->nlocal; i++) set_arrays(i);
}

FixVibrate::~FixVibrate()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(rest);
}

int FixVibrate::setmask()
{
  return INITIAL_INTEGRATE;
}

void FixVibrate::init()
{
  if (domain->periodicity[axis])
    error->all(FLERR,
               "{}: the {} axis became periodic; the vibration must be along a "
               "non-periodic axis",
               CMD, "xyz"[axis]);
}

// t = step dt, as the deck's clock (lowest at whole cycles from step 0). Not LAMMPS's elapsed
// time: read_restart resets that to 0, and a resumed run must keep the phase.
double FixVibrate::time_now() const
{
  return update->ntimestep * update->dt;
}

// Called after the step counter advanced: x and v of the new step, as fix move does.
void FixVibrate::motion_now(double &dx, double &vx) const
{
  const double omega = 2.0 * MathConst::MY_PI * frequency;
  const double phase = omega * time_now();
  dx = displacement(amplitude, phase);
  vx = speed(amplitude, omega, phase);
}

void FixVibrate::initial_integrate(int)
{
  double dx, vx;
  motion_now(dx, vx);
  using Triple = double[3];    // contiguous per-atom arrays, indexed flat; everything in locals
  Triple *x = (Triple *) atom->x[0], *v = (Triple *) atom->v[0];
  const double *rest_of = rest;
  const int *mask = atom->mask;
  const int bit = groupbit, along = axis, nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++)
    if (mask[i] & bit) {
      x[i][along] = rest_of[i] + dx;
      v[i][0] = v[i][1] = v[i][2] = 0.0;
      v[i][along] = vx;
    }
}

/* ----------------------------------------------------------------------
   per-atom rest coordinate: follows its atom through exchange, sorting and restart
------------------------------------------------------------------------- */

void FixVibrate::grow_arrays(int nmax)
{
  memory->grow(rest, nmax, "vibrate:rest");
}

void FixVibrate::copy_arrays(int i, int j, int)
{
  rest[j] = rest[i];
}

// An atom is taken to be on its trajectory when the fix starts (or the atom is created): no jump
// mid-run. A restart file replaces this with the stored rest coordinate, so a resumed run is exact.
void FixVibrate::set_arrays(int i)
{
  const double phase = 2.0 * MathConst::MY_PI * frequency * time_now();
  rest[i] = atom->x[i][axis] - displacement(amplitude, phase);
}

int FixVibrate::pack_exchange(int i, double *buf)
{
  buf[0] = rest[i];
  return 1;
}

int FixVibrate::unpack_exchange(int nlocal, double *buf)
{
  rest[nlocal] = buf[0];
  return 1;
}

int FixVibrate::pack_restart(int i, double *buf)
{
  buf[0] = 2;
  buf[1] = rest[i];
  return 2;
}

void FixVibrate::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int k = 0; k < nth; k++) m += (int) extra[nlocal][m];
  rest[nlocal] = extra[nlocal][m + 1];
}

double FixVibrate::memory_usage()
{
  return (double) atom->nmax * sizeof(double);
}
