// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* fix nve/disc: the arithmetic of 'fix nve/sphere disc' + 'fix gravity g vector 0 -1 0' +
   'fix enforce2d' for 2D disks, fused: the z components and x/y spins are never touched (they
   stay zero), and gravity is added to the force in final_integrate (and at setup) instead of in a
   pass of its own, so the trajectory is the stock one to the last bit. */

#include "fix_nve_disc.h"

#include "style_args.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "update.h"

#include <string>

using namespace LAMMPS_NS;
using namespace FixConst;

static const char *const CMD = "fix nve/disc";
// moment of inertia of a uniform disk: I = INERTIA m r^2
static const double INERTIA = 0.5;

FixNVEDisc::FixNVEDisc(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg), g(0.0)
{
  if (narg != 3 && narg != 5)
    error->all(FLERR, "{}: expected 'fix ID group nve/disc [gravity g]', got {} arguments", CMD,
               narg);
  if (narg == 5) {
    if (std::string(arg[3]) != "gravity")
      error->all(FLERR, "{}: unknown keyword {}; allowed: gravity", CMD, arg[3]);
    g = Sawtooth::real_arg(error, CMD, "gravity", arg[4], Sawtooth::non_negative());
  }
  if (domain->dimension != 2) error->all(FLERR, "{} is for 2D systems ('dimension 2')", CMD);
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "{} needs per-atom radius, rmass, omega and torque: use 'atom_style sphere'",
               CMD);
  time_integrate = 1;
}

int FixNVEDisc::setmask()
{
  return INITIAL_INTEGRATE | FINAL_INTEGRATE;
}

void FixNVEDisc::init()
{
  dtv = update->dt;
  dtf = 0.5 * update->dt * force->ftm2v;
  int bad_local = 0, bad = 0;
  for (int i = 0; i < atom->nlocal; i++)
    if ((atom->mask[i] & groupbit) && !(atom->radius[i] > 0.0 && atom->rmass[i] > 0.0)) bad_local++;
  MPI_Allreduce(&bad_local, &bad, 1, MPI_INT, MPI_SUM, world);
  if (bad)
    error->all(FLERR,
               "{}: {} atoms of group {} have a radius or mass <= 0; disks need both "
               "positive",
               CMD, bad, group->names[igroup]);
}

// the first half kick of a run uses the setup force: it needs gravity as well
void FixNVEDisc::setup(int)
{
  add_gravity();
}

void FixNVEDisc::add_gravity()
{
  if (g == 0.0) return;
  double **f = atom->f;
  const double *rmass = atom->rmass;
  const int *mask = atom->mask;
  const double yacc = -g;
  for (int i = 0; i < atom->nlocal; i++)
    if (mask[i] & groupbit) f[i][1] += rmass[i] * yacc;
}

void FixNVEDisc::initial_integrate(int)
{
  double **x = atom->x, **v = atom->v, **f = atom->f;
  double **omega = atom->omega, **torque = atom->torque;
  const double *radius = atom->radius, *rmass = atom->rmass;
  const int *mask = atom->mask;
  const double dtfrotate = dtf / INERTIA;
  for (int i = 0; i < atom->nlocal; i++)
    if (mask[i] & groupbit) {
      const double dtfm = dtf / rmass[i];
      v[i][0] += dtfm * f[i][0];
      v[i][1] += dtfm * f[i][1];
      x[i][0] += dtv * v[i][0];
      x[i][1] += dtv * v[i][1];
      omega[i][2] += dtfrotate / (radius[i] * radius[i] * rmass[i]) * torque[i][2];
    }
}

void FixNVEDisc::final_integrate()
{
  double **v = atom->v, **f = atom->f;
  double **omega = atom->omega, **torque = atom->torque;
  const double *radius = atom->radius, *rmass = atom->rmass;
  const int *mask = atom->mask;
  const double dtfrotate = dtf / INERTIA;
  const double yacc = -g;
  for (int i = 0; i < atom->nlocal; i++)
    if (mask[i] & groupbit) {
      if (g != 0.0) f[i][1] += rmass[i] * yacc;
      const double dtfm = dtf / rmass[i];
      v[i][0] += dtfm * f[i][0];
      v[i][1] += dtfm * f[i][1];
      omega[i][2] += dtfrotate / (radius[i] * radius[i] * rmass[i]) * torque[i][2];
    }
}
