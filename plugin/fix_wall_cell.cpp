// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* fix wall/cell (docs/model.md, "The cell in 3D"; docs/cell.md).

   Each wall is a grain of diameter 0 at the foot of a grain's perpendicular on it: the
   separation is (0, 0, z_i - z_wall), sigma_iw = sigma_i / 2, the arms are the pair style's rule
   (contact: a_i = r, a_w = 0; radius: a_i = sigma_i / 2), the wall moves with the base, (0,
   v_base, 0), without spinning. eps and gamma_n are those of the grain's own type pair in pair
   gran/lj, mu_w and gamma_s_w the walls'; the law is contact_law.h's 3D one and the limits are
   the pair style's. A grain on the far side of a wall has gone through it: the run stops. */

#include "fix_wall_cell.h"

#include "fix_vibrate.h"
#include "pair_gran_lj.h"
#include "style_args.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "modify.h"
#include "update.h"

#include "fmt/format.h"

#include <cmath>
#include <string>

using namespace LAMMPS_NS;
using namespace FixConst;
using Sawtooth::ContactCoeffs;

static const char *const CMD = "fix wall/cell";
static const char *const USAGE =
    "'fix ID group wall/cell zlo Z zhi Z mu_w M gamma_s_w G vibrate VIBRATE_ID'";

FixWallCell::FixWallCell(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg)
{
  if (domain->dimension != 3)
    error->all(FLERR,
               "{}: the walls bound a 3D cell in z; this simulation has dimension {}: use "
               "'dimension 3'",
               CMD, domain->dimension);
  if (narg != 13)
    error->all(FLERR, "{}: expected {}, got {} arguments", CMD, USAGE, narg);
  bool seen[5] = {false, false, false, false, false};
  static const char *const KEYS[] = {"zlo", "zhi", "mu_w", "gamma_s_w", "vibrate"};
  for (int a = 3; a < narg; a += 2) {
    const std::string key = arg[a];
    int k = 0;
    while (k < 5 && key != KEYS[k]) k++;
    if (k == 5)
      error->all(FLERR, "{}: unknown keyword {}; expected {}", CMD, key, USAGE);
    if (seen[k]) error->all(FLERR, "{}: keyword {} given twice", CMD, key);
    seen[k] = true;
    if (k < 2)
      wall[k] = Sawtooth::real_arg(error, CMD, key, arg[a + 1],
                                   {-Sawtooth::INF, Sawtooth::INF, true, true});
    else if (k == 2)
      mu_w = Sawtooth::real_arg(error, CMD, key, arg[a + 1], Sawtooth::non_negative());
    else if (k == 3)
      gamma_s_w = Sawtooth::real_arg(error, CMD, key, arg[a + 1], Sawtooth::non_negative());
    else
      vibrate_id = arg[a + 1];
  }
  if (!(wall[0] < wall[1]))
    error->all(FLERR, "{}: zlo = {} is not below zhi = {}: the cell needs zlo < zhi", CMD, wall[0],
               wall[1]);
  check_walls();
  scalar_flag = 1;
  vector_flag = 1;
  size_vector = 2;
  global_freq = 1;
  extscalar = 1;
  extvector = 1;
  energy_global_flag = 1;
  virial_global_flag = 1;
  // the walls' energy and virial are part of the potential energy and pressure, as the base's
  thermo_energy = 1;
  thermo_virial = 1;
}

int FixWallCell::setmask()
{
  return POST_FORCE;
}

// Both walls inside the box, which is not periodic in z (the walls bound it).
void FixWallCell::check_walls() const
{
  if (domain->zperiodic)
    error->all(FLERR, "{}: the box is periodic in z; the walls bound the cell: use boundary f in z",
               CMD);
  const double lo = domain->boxlo[2], hi = domain->boxhi[2];
  for (int k = 0; k < 2; k++)
    if (!(wall[k] >= lo && wall[k] <= hi))
      error->all(FLERR, "{}: {} = {} is outside the box, whose z range is [{}, {}]", CMD,
                 k ? "zhi" : "zlo", wall[k], lo, hi);
}

void FixWallCell::init()
{
  if (update->whichflag == 2)
    error->all(FLERR, "{}: not for energy minimization (it computes forces in post_force only)",
               CMD);
  if (domain->box_change_size || domain->box_change_shape)
    error->all(FLERR, "{}: the box changes size or shape during the run; the walls are fixed", CMD);
  check_walls();
  Fix *f = nullptr;
  for (int k = 0; k < modify->nfix; k++)
    if (vibrate_id == modify->fix[k]->id) f = modify->fix[k];
  vibrate = dynamic_cast<FixVibrate *>(f);
  if (!vibrate)
    error->all(FLERR, "{}: {} is not the ID of a fix vibrate (the base the walls move with)", CMD,
               vibrate_id);
  if (vibrate->vibration_axis() != 1)
    error->all(FLERR, "{}: fix {} vibrates along {}; the walls move with a base vibrating along y",
               CMD, vibrate_id, "xyz"[vibrate->vibration_axis()]);
  auto *pair = dynamic_cast<PairGranLJ *>(force->pair_match("gran/lj", 0));
  if (!pair)
    error->all(FLERR, "{}: needs pair_style gran/lj (alone or in a hybrid): it uses its law", CMD);
  const int ntypes = atom->ntypes;
  law.assign(ntypes + 1, ContactCoeffs{0.0, 0.0, 0.0, 0.0});
  for (int t = 1; t <= ntypes; t++) {
    const ContactCoeffs grains = pair->pair_coeffs(t, t);
    law[t] = ContactCoeffs{grains.eps, grains.gamma_n, gamma_s_w, mu_w};
  }
  contact_arms = pair->contact_point_arms();
  limits = pair->limits();
}

void FixWallCell::setup(int vflag)
{
  post_force(vflag);
}

void FixWallCell::post_force(int vflag)
{
  if (contact_arms)
    compute<true>(vflag);
  else
    compute<false>(vflag);
}

// The stops of a wall contact, tagged as the pair style's, naming the atom and the wall.
[[noreturn]] static void wall_stop(Error *error, const char *tag, tagint atom, double z,
                                   double z_wall, const std::string &what)
{
  Sawtooth::stop_one(error, FLERR,
                     fmt::format("[{}] {}: atom {} at z = {:.6g} and the wall at z = {}: {}", tag,
                                 CMD, atom, z, z_wall, what));
}

static void check_wall_contact(Error *error, tagint atom, double z, double z_wall, double dz,
                               double dvz, double sigma, const Sawtooth::ContactLimits &limits,
                               bigint step)
{
  if (!std::isfinite(dz) || !std::isfinite(dvz))
    wall_stop(error, "non_finite", atom, z, z_wall,
              fmt::format("velocity across the wall {} on step {}: the state is not finite (the "
                          "run is unstable)",
                          dvz, step));
  if (Sawtooth::overlaps(dz * dz, sigma, limits.overlap_sq))
    wall_stop(error, "overlap_limit", atom, z, z_wall,
              fmt::format("distance {:.4g} sigma_iw (sigma_iw = {:.6g}) on step {}: closer than "
                          "overlap_limit {} sigma_iw; the time step is too large for this impact",
                          std::fabs(dz) / sigma, sigma, step, limits.overlap_limit));
  if (Sawtooth::too_fast_vdot(dvz * dz, dz * dz, sigma, limits.step_sq))
    wall_stop(error, "step_limit", atom, z, z_wall,
              fmt::format("normal speed {:.6g} on step {}: one step (dt = {}) moves it by {:.3g} "
                          "sigma_iw, more than step_limit {}; the contact is not resolved: reduce "
                          "dt",
                          std::fabs(dvz), step, limits.dt, std::fabs(dvz) * limits.dt / sigma,
                          limits.step_limit));
}

// Each grain within a wall's cutoff, 2^(1/6) sigma_i / 2, meets it through the 3D law.
template <bool CONTACT_ARMS> void FixWallCell::compute(int vflag)
{
  v_init(vflag);
  on_wall[0] = on_wall[1] = 0.0;
  on_wall_step = -1;
  double d, vb;
  vibrate->motion_now(d, vb);
  using Triple = double[3];
  const Triple *x = (const Triple *) atom->x[0], *v = (const Triple *) atom->v[0];
  const Triple *omega = (const Triple *) atom->omega[0];
  Triple *f = (Triple *) atom->f[0], *torque = (Triple *) atom->torque[0];
  const double *radius = atom->radius;
  const int *type = atom->type, *mask = atom->mask;
  const tagint *tag = atom->tag;
  const bigint step = update->ntimestep;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double z = x[i][2], ri = radius[i], reach_sq = Sawtooth::CUTOFF_SQ_FACTOR * (ri * ri);
    for (int k = 0; k < 2; k++) {
      const double dz = z - wall[k];    // n = +z from the lower wall, -z from the upper
      if (k == 0 ? !(dz > 0.0) : !(dz < 0.0)) {
        if (!std::isfinite(z))
          wall_stop(error, "non_finite", tag[i], z, wall[k],
                    fmt::format("the state is not finite on step {} (the run is unstable)", step));
        wall_stop(error, "lost_grains", tag[i], z, wall[k],
                  fmt::format("it is on the wall or beyond it on step {}: it went through", step));
      }
      if (dz * dz >= reach_sq) continue;
      const double dvx = v[i][0], dvy = v[i][1] - vb, dvz = v[i][2];
      check_wall_contact(error, tag[i], z, wall[k], dz, dvz, ri, limits, step);
      const Sawtooth::ContactState3 state{0.0,         0.0,         dz,  dz * dz, dvx,
                                          dvy,         dvz,         omega[i][0], omega[i][1],
                                          omega[i][2], 0.0,         0.0, 0.0,     ri,
                                          0.0};
      const Sawtooth::ContactForce3 c =
          Sawtooth::contact_force_3d<true, true, CONTACT_ARMS>(state, law[type[i]]);
      f[i][0] += c.fx;
      f[i][1] += c.fy;
      f[i][2] += c.fz;
      torque[i][0] += c.tix;
      torque[i][1] += c.tiy;
      torque[i][2] += c.tiz;
      on_wall[k] -= c.fz;
      if (vflag_global) {
        double w[6] = {0.0, 0.0, dz * c.fz, 0.0, 0.0, 0.0};
        v_tally(i, w);
      }
    }
  }
  forces_step = step;
}

// The walls' LJ energy at the positions of this step's forces (they do not change between the
// forces and the end of the step).
double FixWallCell::compute_scalar()
{
  if (forces_step != update->ntimestep)
    error->all(FLERR,
               "{}: its energy is known only on a step whose forces it computed (step {}, not {}); "
               "read it during a run",
               CMD, forces_step, update->ntimestep);
  double sum = 0.0;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit)) continue;
    const double ri = atom->radius[i];
    for (double z_wall : wall) {
      const double dz = atom->x[i][2] - z_wall;
      if (dz * dz < Sawtooth::CUTOFF_SQ_FACTOR * (ri * ri))
        sum += Sawtooth::lj_energy(ri * ri, dz * dz, law[atom->type[i]].eps);
    }
  }
  double all = 0.0;
  MPI_Allreduce(&sum, &all, 1, MPI_DOUBLE, MPI_SUM, world);
  return all;
}

// The z force of the group's grains on the wall at zlo, then on the wall at zhi.
double FixWallCell::compute_vector(int n)
{
  if (on_wall_step != update->ntimestep) {
    MPI_Allreduce(on_wall, on_wall_all, 2, MPI_DOUBLE, MPI_SUM, world);
    on_wall_step = update->ntimestep;
  }
  return on_wall_all[n];
}
