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
  if (narg != 13) error->all(FLERR, "{}: expected {}, got {} arguments", CMD, USAGE, narg);
  bool seen[5] = {false, false, false, false, false};
  static const char *const KEYS[] = {"zlo", "zhi", "mu_w", "gamma_s_w", "vibrate"};
  for (int a = 3; a < narg; a += 2) {
    const std::string key = arg[a];
    int k = 0;
    while (k < 5 && key != KEYS[k]) k++;
    if (k == 5) error->all(FLERR, "{}: unknown keyword {}; expected {}", CMD, key, USAGE);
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

// The stop of a wall contact that broke a limit (ContactBatch3::first_broken found it), tagged
// as the pair style's, naming the atom and the wall.
[[noreturn]] static void wall_stop(Error *error, const char *tag, tagint atom, double z,
                                   double z_wall, const std::string &what)
{
  Sawtooth::stop_one(error, FLERR,
                     fmt::format("[{}] {}: atom {} at z = {:.6g} and the wall at z = {}: {}", tag,
                                 CMD, atom, z, z_wall, what));
}

[[noreturn]] static void wall_limit_stop(Error *error, tagint atom, double z, double z_wall,
                                         const Sawtooth::ContactBatch3 &b, int c,
                                         const Sawtooth::ContactLimits &limits, bigint step)
{
  const double dz = b.dz[c], sigma = b.radius_i[c];
  const double vn = b.dvz[c] * (dz > 0.0 ? 1.0 : -1.0);    // along n, the wall's normal
  if (Sawtooth::overlaps(b.rsq[c], sigma, limits.overlap_sq) && std::isfinite(b.rsq[c]))
    wall_stop(error, "overlap_limit", atom, z, z_wall,
              fmt::format("distance {:.4g} sigma_iw (sigma_iw = {:.6g}) on step {}: closer than "
                          "overlap_limit {} sigma_iw; the time step is too large for this impact",
                          std::fabs(dz) / sigma, sigma, step, limits.overlap_limit));
  if (std::isfinite(vn) && std::isfinite(b.dvx[c]) && std::isfinite(b.dvy[c]))
    wall_stop(error, "step_limit", atom, z, z_wall,
              fmt::format("normal speed {:.6g} on step {}: one step (dt = {}) moves it by {:.3g} "
                          "sigma_iw, more than step_limit {}; the contact is not resolved: reduce "
                          "dt",
                          std::fabs(vn), step, limits.dt, std::fabs(vn) * limits.dt / sigma,
                          limits.step_limit));
  wall_stop(error, "non_finite", atom, z, z_wall,
            fmt::format("velocity against the wall ({}, {}, {}) on step {}: the state is not "
                        "finite (the run is unstable)",
                        b.dvx[c], b.dvy[c], b.dvz[c], step));
}

// Each grain within a wall's cutoff, 2^(1/6) sigma_i / 2, meets it through the 3D law: the
// contacts gathered into a batch, evaluated in one vectorised loop, and added to their grains in
// order (a grain's lower wall first).
template <bool CONTACT_ARMS> void FixWallCell::compute(int vflag)
{
  v_init(vflag);
  on_wall[0] = on_wall[1] = 0.0;
  on_wall_step = -1;
  double d, vb;
  vibrate->motion_now(d, vb);
  if (batch.capacity == 0) batch.reserve(Sawtooth::BATCH_CONTACTS);
  using Triple = double[3];
  const Triple *x = (const Triple *) atom->x[0], *v = (const Triple *) atom->v[0];
  const Triple *omega = (const Triple *) atom->omega[0];
  const double *radius = atom->radius;
  const int *type = atom->type, *mask = atom->mask;
  const tagint *tag = atom->tag;
  const bigint step = update->ntimestep;
  int m = 0;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double z = x[i][2], ri = radius[i];
    const double reach_sq = Sawtooth::CUTOFF_SQ_FACTOR * (ri * ri);
    const double below = z - wall[0], above = z - wall[1];    // n = +z, -z
    if (!(below > 0.0 && above < 0.0)) {
      const int k = below > 0.0 ? 1 : 0;
      if (!std::isfinite(z))
        wall_stop(error, "non_finite", tag[i], z, wall[k],
                  fmt::format("the state is not finite on step {} (the run is unstable)", step));
      wall_stop(error, "lost_grains", tag[i], z, wall[k],
                fmt::format("it is on the wall or beyond it on step {}: it went through", step));
    }
    for (int k = 0; k < 2; k++) {
      const double dz = k ? above : below;
      if (dz * dz >= reach_sq) continue;
      if (m == batch.capacity) {
        flush<CONTACT_ARMS>(m);
        m = 0;
      }
      batch.i[m] = i;
      batch.j[m] = k;
      batch.dx[m] = 0.0;
      batch.dy[m] = 0.0;
      batch.dz[m] = dz;
      batch.rsq[m] = dz * dz;
      batch.dvx[m] = v[i][0];
      batch.dvy[m] = v[i][1] - vb;
      batch.dvz[m] = v[i][2];
      batch.wix[m] = omega[i][0];
      batch.wiy[m] = omega[i][1];
      batch.wiz[m] = omega[i][2];
      batch.wjx[m] = batch.wjy[m] = batch.wjz[m] = 0.0;
      batch.radius_i[m] = ri;
      batch.radius_j[m] = 0.0;
      const ContactCoeffs &k_law = law[type[i]];
      batch.eps[m] = k_law.eps;
      batch.gamma_n[m] = k_law.gamma_n;
      batch.gamma_s[m] = k_law.gamma_s;
      batch.mu[m] = k_law.mu;
      m++;
    }
  }
  flush<CONTACT_ARMS>(m);
  forces_step = step;
}

template <bool CONTACT_ARMS> void FixWallCell::flush(int contacts)
{
  if (contacts == 0) return;
  const Sawtooth::ContactBatch3 &b = batch;
  if (batch.evaluate<true, true, CONTACT_ARMS>(contacts, nullptr, limits)) {
    const int c = b.first_broken(contacts, limits);
    const int i = b.i[c < 0 ? 0 : c];
    wall_limit_stop(error, atom->tag[i], atom->x[i][2], wall[b.j[c < 0 ? 0 : c]], b, c < 0 ? 0 : c,
                    limits, update->ntimestep);
  }
  double **f = atom->f, **torque = atom->torque;
  for (int c = 0; c < contacts; c++) {
    const int i = b.i[c];
    f[i][0] += b.fx[c];
    f[i][1] += b.fy[c];
    f[i][2] += b.fz[c];
    torque[i][0] += b.tix[c];
    torque[i][1] += b.tiy[c];
    torque[i][2] += b.tiz[c];
    on_wall[b.j[c]] -= b.fz[c];
    if (vflag_global) {
      double w[6] = {0.0, 0.0, b.dz[c] * b.fz[c], 0.0, 0.0, 0.0};
      v_tally(i, w);
    }
  }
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
