// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* fix nve/disc: the arithmetic of 'fix nve/sphere disc' + 'fix gravity g vector 0 -1 0' +
   'fix enforce2d' for 2D disks, fused: the z components and x/y spins are never touched (they
   stay zero), and gravity is added to the force in final_integrate (and at setup) instead of in a
   pass of its own, so the trajectory is the stock one to the last bit. In 3D it integrates a
   slab: disks at z = 0 moving in the plane only (docs/model.md, "The cell in 3D"), checked at
   setup. */

#include "fix_nve_disc.h"

#include "group_end.h"
#include "style_args.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "update.h"

#include "fmt/format.h"

#include <cstdint>
#include <cstring>
#include <initializer_list>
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
  factors = Factors{};    // dt may have changed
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
  if (domain->dimension == 3) check_slab();
  add_gravity();
}

// In 3D the fix moves its disks in the plane z = 0 only: an atom off it, moving or spinning out
// of it, would be left there (the fix never touches z, v_z, omega_x, omega_y).
void FixNVEDisc::check_slab()
{
  static const char *const NAMES[] = {"z", "v_z", "omega_x", "omega_y"};
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit)) continue;
    const double got[] = {atom->x[i][2], atom->v[i][2], atom->omega[i][0], atom->omega[i][1]};
    for (int k = 0; k < 4; k++)
      if (got[k] != 0.0)
        Sawtooth::stop_one(error, FLERR,
                           fmt::format("{}: in 3D it integrates a slab of disks in the plane z = "
                                       "0, moving in it: atom {} has {} = {}, not 0",
                                       CMD, atom->tag[i], NAMES[k], got[k]));
  }
}

void FixNVEDisc::add_gravity()
{
  if (g == 0.0) return;
  double **f = atom->f;
  const double *rmass = atom->rmass;
  const int *mask = atom->mask;
  const double yacc = -g;
  const int nlocal = Sawtooth::group_end(atom, igroup);
  for (int i = 0; i < nlocal; i++)
    if (mask[i] & groupbit) f[i][1] += rmass[i] * yacc;
}

// A double's bits: compared as integers, a pass over many doubles vectorises.
static inline std::uint64_t bits_of(double value)
{
  std::uint64_t b;
  std::memcpy(&b, &value, sizeof b);
  return b;
}

// The factors of the first n slots brought up to date: the divisions dtf/m and dtf/(I r^2 m) of
// the stock fix, in the same order (so the same bits), done once per mass and radius instead of
// twice per step. First one pass that compares the bits of the masses and radii with those the
// factors came from (GCC vectorises it; equal bits give the same factors, a NaN's too); where
// any differ, the slots one by one as doubles. A slot never filled has mass 0: it is divided out
// when an atom fills it.
void FixNVEDisc::update_factors(int n)
{
  const size_t nmax = atom->nmax;
  if (factors.mass.size() < nmax)
    for (std::vector<double> *a :
         {&factors.mass, &factors.radius, &factors.translate, &factors.rotate})
      a->resize(nmax, 0.0);
  const double *rmass = atom->rmass, *radius = atom->radius;
  double *mass_of = factors.mass.data(), *radius_of = factors.radius.data();
  std::uint64_t stale = 0;
  for (int i = 0; i < n; i++)
    stale |=
        (bits_of(mass_of[i]) ^ bits_of(rmass[i])) | (bits_of(radius_of[i]) ^ bits_of(radius[i]));
  if (!stale) return;
  const double half = dtf;
  for (int i = 0; i < n; i++) {
    const double m = rmass[i], r = radius[i];
    if (mass_of[i] == m && radius_of[i] == r) continue;
    mass_of[i] = m;
    radius_of[i] = r;
    factors.translate[i] = half / m;
    factors.rotate[i] = half / INERTIA / (r * r * m);
  }
}

// Per-atom arrays as flat triples (they are contiguous), and each new velocity kept in a local:
// with double** rows the compiler must assume x and v alias and reloads v after storing it.
using Triple = double[3];

void FixNVEDisc::initial_integrate(int)
{
  Triple *x = (Triple *) atom->x[0], *v = (Triple *) atom->v[0];
  const Triple *f = (const Triple *) atom->f[0], *torque = (const Triple *) atom->torque[0];
  Triple *omega = (Triple *) atom->omega[0];
  const int *mask = atom->mask;
  const double dt = dtv;    // locals: members are reloaded after every store
  const int bit = groupbit, nlocal = Sawtooth::group_end(atom, igroup);
  update_factors(nlocal);
  const double *translate = factors.translate.data(), *rotate = factors.rotate.data();
  for (int i = 0; i < nlocal; i++)
    if (mask[i] & bit) {
      const double vx = v[i][0] + translate[i] * f[i][0];
      const double vy = v[i][1] + translate[i] * f[i][1];
      v[i][0] = vx;
      v[i][1] = vy;
      x[i][0] += dt * vx;
      x[i][1] += dt * vy;
      omega[i][2] += rotate[i] * torque[i][2];
    }
}

void FixNVEDisc::final_integrate()
{
  Triple *v = (Triple *) atom->v[0], *f = (Triple *) atom->f[0];
  const Triple *torque = (const Triple *) atom->torque[0];
  Triple *omega = (Triple *) atom->omega[0];
  const double *rmass = atom->rmass;
  const int *mask = atom->mask;
  const double yacc = -g;
  const bool gravity = g != 0.0;
  const int bit = groupbit, nlocal = Sawtooth::group_end(atom, igroup);
  update_factors(nlocal);
  const double *translate = factors.translate.data(), *rotate = factors.rotate.data();
  for (int i = 0; i < nlocal; i++)
    if (mask[i] & bit) {
      double fy = f[i][1];
      if (gravity) f[i][1] = fy = fy + rmass[i] * yacc;
      v[i][0] += translate[i] * f[i][0];
      v[i][1] += translate[i] * fy;
      omega[i][2] += rotate[i] * torque[i][2];
    }
}
