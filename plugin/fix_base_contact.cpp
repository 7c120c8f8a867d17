// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* fix base/contact: grain-base contacts from the base's rest positions (docs/performance.md, "The
   LAMMPS path").

   The base of fix vibrate is rigid: every disk sits at its rest position plus one displacement
   along y. In the base's frame the disks stand still, so a grain's base partners, listed within
   contact range + skin, stay valid until the grain itself has moved by the skin in that frame;
   each grain is listed again on its own when it has. Its partners are kept by tag, so they
   survive LAMMPS's sorting and migration. A grain farther from the base's band than its
   contact range plus the skin has no partners until it has moved by that distance. The pair style must leave
   the grain-base type pairs out of its lists (cutoff 0 in pair_coeff), or they would count
   twice; the law, its coefficients and its limits are the pair style's.

   In 3D (the cell of docs/model.md) each disk stands for a rod along z through it, spanning the
   depth: a grain meets it at the closest point of its axis, so the separation, the partners and
   the cells are those of the xy plane, as in 2D, and only the law is the 3D one, with the rod
   moving at (0, v_base, 0) and not spinning. */

#include "fix_base_contact.h"

#include "fix_vibrate.h"
#include "pair_gran_lj.h"
#include "rank_gather.h"
#include "style_args.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "modify.h"
#include "neighbor.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <cmath>
#include <limits>

using namespace LAMMPS_NS;
using namespace FixConst;
using Sawtooth::ContactCoeffs;
using Sawtooth::ContactForce;
using Sawtooth::ContactState;
using Sawtooth::CUTOFF_SQ_FACTOR;

static const char *const CMD = "fix base/contact";
static const double CUTOFF_FACTOR = 1.122462048309373;    // 2^(1/6)
static const double DEFAULT_SKIN = 0.3;
// The inner shell as a fraction of the skin, and what its test leaves of it against round-off in
// the distances it compares.
static const double INNER_FRACTION = 1.0 / 3.0;
static const double INNER_ROUND_OFF = 1e-6;

FixBaseContact::FixBaseContact(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg)
{
  if (narg != 4 && narg != 6)
    error->all(FLERR,
               "{}: expected 'fix ID group base/contact VIBRATE_ID [skin s]', got {} arguments",
               CMD, narg);
  vibrate_id = arg[3];
  skin = DEFAULT_SKIN;
  if (narg == 6) {
    if (std::string(arg[4]) != "skin")
      error->all(FLERR, "{}: unknown keyword {}; allowed: skin", CMD, arg[4]);
    skin = Sawtooth::real_arg(error, CMD, "skin", arg[5], Sawtooth::positive());
  }
  inner_shell = INNER_FRACTION * skin;
  const double inner_slack = std::max(0.0, inner_shell - INNER_ROUND_OFF);
  inner_slack_sq = inner_slack * inner_slack;
  reselect_sq = (skin - inner_shell) * (skin - inner_shell);
  three_d = domain->dimension == 3;
  scalar_flag = 1;
  vector_flag = 1;
  size_vector = 2;
  global_freq = 1;
  extscalar = 1;
  extvector = 1;
  energy_global_flag = 1;
  virial_global_flag = 1;
  // the contacts' energy and virial are part of the potential energy and pressure, as they are
  // when the pair style computes them ('fix_modify ID energy no virial no' leaves them out)
  thermo_energy = 1;
  thermo_virial = 1;
}

int FixBaseContact::setmask()
{
  return POST_FORCE;
}

void FixBaseContact::init()
{
  if (update->whichflag == 2)
    error->all(FLERR, "{}: not for energy minimization (it computes forces in post_force only)",
               CMD);
  if (!atom->tag_enable)
    error->all(FLERR, "{}: needs atom IDs (the grains' partners are kept by ID)", CMD);
  if (domain->box_change_size || domain->box_change_shape)
    error->all(FLERR,
               "{}: the box changes size or shape during the run; the base's cells and periodic "
               "images are set at its start",
               CMD);
  Fix *f = nullptr;
  for (int k = 0; k < modify->nfix; k++)
    if (vibrate_id == modify->fix[k]->id) f = modify->fix[k];
  vibrate = dynamic_cast<FixVibrate *>(f);
  if (!vibrate)
    error->all(FLERR, "{}: {} is not the ID of a fix vibrate (the base whose contacts it computes)",
               CMD, vibrate_id);
  if (vibrate->vibration_axis() != 1)
    error->all(FLERR, "{}: fix {} vibrates along {}; the base must vibrate along y", CMD,
               vibrate_id, "xyz"[vibrate->vibration_axis()]);
  if (domain->yperiodic) error->all(FLERR, "{}: y is periodic; the base vibrates along y", CMD);
  pair = dynamic_cast<PairGranLJ *>(force->pair_match("gran/lj", 0));
  if (!pair)
    error->all(FLERR, "{}: needs pair_style gran/lj (alone or in a hybrid): it uses its law", CMD);

  // no atom on both sides, and every grain-base type pair left out of the pair style's lists
  const int ntypes = atom->ntypes;
  const int basebit = group->bitmask[vibrate->igroup];
  std::vector<int> local(2 * (ntypes + 1) + 1, 0), seen(2 * (ntypes + 1) + 1, 0);
  for (int i = 0; i < atom->nlocal; i++) {
    if ((atom->mask[i] & groupbit) && (atom->mask[i] & basebit)) local[0]++;
    if (atom->mask[i] & groupbit) local[1 + atom->type[i]] = 1;
    if (atom->mask[i] & basebit) local[1 + ntypes + 1 + atom->type[i]] = 1;
  }
  MPI_Allreduce(local.data(), seen.data(), (int) local.size(), MPI_INT, MPI_MAX, world);
  if (seen[0])
    error->all(FLERR, "{}: some atoms are in group {} and in the base (group {} of fix {})", CMD,
               group->names[igroup], group->names[vibrate->igroup], vibrate_id);
  law.assign((ntypes + 1) * (ntypes + 1), ContactCoeffs{0.0, 0.0, 0.0, 0.0});
  checked.assign(ntypes + 1, 0);    // the grain types whose pairs with the base were checked
  const ContactCoeffs *first_law = nullptr;
  bool same = true;
  for (int ti = 1; ti <= ntypes; ti++)
    for (int tb = 1; tb <= ntypes; tb++) {
      if (!seen[1 + ti] || !seen[1 + ntypes + 1 + tb]) continue;
      checked[ti] = 1;
      const int lo = std::min(ti, tb), hi = std::max(ti, tb);    // the pair style's order
      if (!pair->type_pair_excluded(lo, hi))
        error->all(FLERR,
                   "{}: pair gran/lj also lists type pair {} {} (grains and base): give it cutoff "
                   "0 ('pair_coeff {} {} eps gamma_n gamma_s mu 0'), or its contacts count twice",
                   CMD, lo, hi, lo, hi);
      law[ti * (ntypes + 1) + tb] = pair->pair_coeffs(lo, hi);
      const ContactCoeffs &k = law[ti * (ntypes + 1) + tb];
      if (!first_law) first_law = &k;
      same = same && k.eps == first_law->eps && k.gamma_n == first_law->gamma_n &&
          k.gamma_s == first_law->gamma_s && k.mu == first_law->mu;
    }
  one_law = same ? first_law : nullptr;
  contact_arms = pair->contact_point_arms();
  limits = pair->limits();
}

void FixBaseContact::setup(int vflag)
{
  gather_base();
  bin_base();
  forget_all();
  post_force(vflag);
}

// Every base disk's rest position, radius, tag and type, on every rank, in tag order (so that
// the contacts of a grain are summed in the same order on any number of ranks).
void FixBaseContact::gather_base()
{
  const int basebit = group->bitmask[vibrate->igroup];
  const double *rest = vibrate->rest_coordinates();
  double d, speed;
  vibrate->motion_now(d, speed);
  std::vector<double> mine;
  double misplaced = 0.0;
  for (int i = 0; i < atom->nlocal; i++)
    if (atom->mask[i] & basebit) {
      mine.insert(
          mine.end(),
          {atom->x[i][0], rest[i], atom->radius[i], (double) atom->tag[i], (double) atom->type[i]});
      misplaced = std::max(misplaced, std::fabs(atom->x[i][1] - (rest[i] + d)));
    }
  std::vector<double> all = Sawtooth::gather_on_all(mine, world);
  double misplaced_all = 0.0;
  MPI_Allreduce(&misplaced, &misplaced_all, 1, MPI_DOUBLE, MPI_MAX, world);
  if (misplaced_all > 1e-12 && comm->me == 0)
    error->warning(FLERR,
                   "{}: base disks are up to {:.3g} from where fix {} puts them at step {}; the "
                   "contacts use fix {}'s positions",
                   CMD, misplaced_all, vibrate_id, update->ntimestep, vibrate_id);
  base.clear();
  for (size_t k = 0; k < all.size(); k += 5)
    base.push_back(Disk{all[k], all[k + 1], all[k + 2], (tagint) all[k + 3], (int) all[k + 4]});
  std::sort(base.begin(), base.end(), [](const Disk &a, const Disk &b) {
    return a.tag < b.tag;
  });
  base_tags.resize(base.size());
  for (size_t k = 0; k < base.size(); k++) base_tags[k] = base[k].tag;
  if (base.empty())
    error->all(FLERR, "{}: the base (group {} of fix {}) has no atoms", CMD,
               group->names[vibrate->igroup], vibrate_id);
}

// Cells of the rest positions, each at least as wide as the largest partner range, so that a
// grain's partners are in the 3 x 3 cells around its own.
void FixBaseContact::bin_base()
{
  base_ylo = base_yhi = base.front().y;
  double xlo = base.front().x, xhi = xlo;
  base_rmax = 0.0;
  for (const Disk &b : base) {
    base_ylo = std::min(base_ylo, b.y);
    base_yhi = std::max(base_yhi, b.y);
    xlo = std::min(xlo, b.x);
    xhi = std::max(xhi, b.x);
    base_rmax = std::max(base_rmax, b.radius);
  }
  double rmax_local = 0.0, rmax = 0.0;
  for (int i = 0; i < atom->nlocal; i++)
    if (atom->mask[i] & groupbit) rmax_local = std::max(rmax_local, atom->radius[i]);
  MPI_Allreduce(&rmax_local, &rmax, 1, MPI_DOUBLE, MPI_MAX, world);
  grain_rmax = rmax;
  const double range = CUTOFF_FACTOR * (rmax + base_rmax) + skin;
  periodic_x = domain->xperiodic;
  if (periodic_x && domain->xprd < 2.0 * range)
    error->all(FLERR,
               "{}: the periodic box is {} wide, less than twice a grain's reach to the base "
               "({}): a grain could touch two images of one disk",
               CMD, domain->xprd, range);
  if (periodic_x) {
    cell_xlo = domain->boxlo[0];
    ncx = std::max(1, (int) (domain->xprd / range));
    cell_wx = domain->xprd / ncx;
  } else {
    cell_xlo = xlo;
    cell_wx = range;
    ncx = (int) ((xhi - xlo) / range) + 1;
  }
  cell_ylo = base_ylo;
  cell_wy = range;
  ncy = (int) ((base_yhi - base_ylo) / range) + 1;
  cell_first.assign(ncx * ncy + 1, 0);
  std::vector<int> cell(base.size());
  for (size_t k = 0; k < base.size(); k++) {
    const int ix =
        std::min(ncx - 1, std::max(0, (int) std::floor((base[k].x - cell_xlo) / cell_wx)));
    const int iy =
        std::min(ncy - 1, std::max(0, (int) std::floor((base[k].y - cell_ylo) / cell_wy)));
    cell[k] = iy * ncx + ix;
    cell_first[cell[k] + 1]++;
  }
  for (int c = 0; c < ncx * ncy; c++) cell_first[c + 1] += cell_first[c];
  cell_disks.assign(base.size(), 0);
  std::vector<int> fill(cell_first.begin(), cell_first.end() - 1);
  for (size_t k = 0; k < base.size(); k++) cell_disks[fill[cell[k]]++] = (int) k;
}

// Every grain's partners unknown (listed again at its first step).
void FixBaseContact::forget_all()
{
  tagint tmax_local = 0, tmax = 0;
  for (int i = 0; i < atom->nlocal; i++) tmax_local = std::max(tmax_local, atom->tag[i]);
  MPI_Allreduce(&tmax_local, &tmax, 1, MPI_LMP_TAGINT, MPI_MAX, world);
  by_tag.assign((size_t) tmax + 1, Grain{});
  local_tags.clear();
  local_state.clear();
  seen_build = -1;
  partners.clear();
  inner.clear();
  free_slots.clear();
  nslots = 0;
}

// Room for twice as many partners per slot.
void FixBaseContact::widen()
{
  const int wider = 2 * capacity;
  for (std::vector<Partner> *slots : {&partners, &inner}) {
    std::vector<Partner> laid(slots->size() / capacity * wider);
    for (int s = 0; s < nslots; s++)
      std::copy(slots->begin() + (size_t) s * capacity,
                slots->begin() + (size_t) (s + 1) * capacity, laid.begin() + (size_t) s * wider);
    slots->swap(laid);
  }
  capacity = wider;
}

// A grain without partners gives its slot back.
void FixBaseContact::release(Grain &g)
{
  if (g.slot >= 0) free_slots.push_back(g.slot);
  g.slot = -1;
}

// Grain i's partners: the disks within contact range + skin of its position in the base's
// frame, and how far it may move before they are listed again.
void FixBaseContact::list(int i, Grain &g, double d)
{
  const double px = atom->x[i][0], py = atom->x[i][1] - d, ri = atom->radius[i];
  const tagint t = atom->tag[i];
  if (!std::isfinite(px) || !std::isfinite(py))
    Sawtooth::stop_one(error, FLERR,
                       fmt::format("[non_finite] {}: atom {} is at ({}, {}) on step {}", CMD, t,
                                   atom->x[i][0], atom->x[i][1], update->ntimestep));
  if (ri > grain_rmax || !checked[atom->type[i]])
    Sawtooth::stop_one(error, FLERR,
                       fmt::format("{}: atom {} (type {}, radius {}) joined the grains after the "
                                   "run started with a new type or a radius above {}; start a "
                                   "new run",
                                   CMD, t, atom->type[i], ri, grain_rmax));
  g.ref_x = px;
  g.ref_y = py;
  g.radius = ri;
  g.type = atom->type[i];
  g.npartners = g.ninner = 0;
  const double range = CUTOFF_FACTOR * (ri + base_rmax);
  const double gap = std::max(py - base_yhi, base_ylo - py) - range;
  g.test_x = px;
  g.test_y = py;
  if (gap > skin) {    // farther from the base's band than its range + skin: none for a while
    g.test_sq = gap * gap;
    release(g);
    return;
  }
  g.test_sq = skin * skin;
  found.clear();
  const int iy0 = (int) std::floor((py - cell_ylo) / cell_wy);
  const int ix0 = (int) std::floor((px - cell_xlo) / cell_wx);
  int columns[3], ncol = 0;
  if (periodic_x && ncx < 3) {
    for (int c = 0; c < ncx; c++) columns[ncol++] = c;
  } else {
    for (int c = ix0 - 1; c <= ix0 + 1; c++) {
      if (periodic_x)
        columns[ncol++] = ((c % ncx) + ncx) % ncx;
      else if (c >= 0 && c < ncx)
        columns[ncol++] = c;
    }
  }
  const double period = domain->xprd, half_period = 0.5 * period;
  for (int iy = std::max(0, iy0 - 1); iy <= std::min(ncy - 1, iy0 + 1); iy++)
    for (int c = 0; c < ncol; c++) {
      const int cell = iy * ncx + columns[c];
      for (int m = cell_first[cell]; m < cell_first[cell + 1]; m++) {
        const int k = cell_disks[m];
        const Disk &b = base[k];
        // the nearest image: grains and disks are within the box but for a skin, so the
        // separation is within one period (comparisons: nearbyint is a libm call on x86-64)
        const double sep = px - b.x;
        const double shift = !periodic_x ? 0.0
            : sep > half_period          ? period
            : sep < -half_period         ? -period
                                         : 0.0;
        const double dx = px - (b.x + shift), dy = py - b.y;
        const double reach = CUTOFF_FACTOR * (ri + b.radius) + skin;
        if (dx * dx + dy * dy < reach * reach)
          found.push_back(Partner{b.x + shift, b.y, b.radius, k});
      }
    }
  if (found.empty()) {
    release(g);
    return;
  }
  while ((int) found.size() > capacity) widen();
  if (g.slot < 0) {
    if (free_slots.empty()) {
      free_slots.push_back(nslots++);
      partners.resize((size_t) nslots * capacity);
      inner.resize((size_t) nslots * capacity);
    }
    g.slot = free_slots.back();
    free_slots.pop_back();
  }
  std::copy(found.begin(), found.end(), partners.begin() + (size_t) g.slot * capacity);
  g.npartners = (int) found.size();
  select_inner(g, px, py);
}

// The grain's inner partners at its position (px, py) in the base's frame.
void FixBaseContact::select_inner(Grain &g, double px, double py)
{
  g.test_x = px;
  g.test_y = py;
  g.test_sq = inner_slack_sq;
  const Partner *mine = &partners[(size_t) g.slot * capacity];
  Partner *in = &inner[(size_t) g.slot * capacity];
  int n = 0;
  for (int p = 0; p < g.npartners; p++) {
    const Partner &b = mine[p];
    const double dx = px - b.x, dy = py - b.y;
    const double reach = CUTOFF_FACTOR * (g.radius + b.radius) + inner_shell;
    in[n] = b;
    n += dx * dx + dy * dy < reach * reach;
  }
  g.ninner = n;
}

// Grain i has left the range of its test, or changed its radius or type: its inner partners
// selected again if it may be, else its partners listed again.
void FixBaseContact::moved(int i, Grain &g, double d)
{
  const double px = atom->x[i][0], py = atom->x[i][1] - d;
  if (g.npartners > 0 && atom->radius[i] == g.radius && atom->type[i] == g.type) {
    const double rx = px - g.ref_x, ry = py - g.ref_y;
    if (rx * rx + ry * ry <= reselect_sq) {
      select_inner(g, px, py);
      return;
    }
  }
  list(i, g, d);
}

void FixBaseContact::post_force(int vflag)
{
  if (three_d) {
    if (contact_arms)
      compute<true, true>(vflag);
    else
      compute<false, true>(vflag);
  } else if (contact_arms)
    compute<true, false>(vflag);
  else
    compute<false, false>(vflag);
}

// Each grain's partners inside their contact range are selected into a batch (branch-free, as
// in the pair style), the batch is evaluated by the contact engine's vectorised law, and each
// grain's contacts are summed into its force and torque in partner order.
template <bool CONTACT_ARMS, bool THREE_D> void FixBaseContact::compute(int vflag)
{
  v_init(vflag);
  on_base[0] = on_base[1] = 0.0;
  on_base_step = -1;
  on_grain_x.clear();
  double d, vb;
  vibrate->motion_now(d, vb);
  if (neighbor->lastcall != seen_build) {    // atoms were sorted, exchanged, maybe new
    seen_build = neighbor->lastcall;
    for (size_t k = 0; k < local_tags.size(); k++) by_tag[local_tags[k]] = local_state[k];
    local_grains.clear();
    local_tags.clear();
    local_state.clear();
    for (int i = 0; i < atom->nlocal; i++)
      if (atom->mask[i] & groupbit) {
        const tagint t = atom->tag[i];
        if ((size_t) t >= by_tag.size()) by_tag.resize((size_t) t + 1, Grain{});
        local_grains.push_back(i);
        local_tags.push_back(t);
        local_state.push_back(by_tag[t]);
      }
  }
  if (batch.capacity == 0) batch.reserve(Sawtooth::BATCH_CONTACTS);

  using Triple = double[3];
  const Triple *x = (const Triple *) atom->x[0], *v = (const Triple *) atom->v[0];
  const Triple *omega = (const Triple *) atom->omega[0];
  const double *radius = atom->radius;
  const int *type = atom->type;
  const int stride = atom->ntypes + 1;
  // First every grain: its partners brought up to date if it has moved out of its test's range,
  // and noted if it has inner partners (branch-free: most grains are far from the base, in no
  // order). Then those grains only.
  const int ngrains = (int) local_grains.size();
  near.resize(ngrains);
  int *near_k = near.data(), nnear = 0;
  for (int k = 0; k < ngrains; k++) {
    const int i = local_grains[k];
    Grain &g = local_state[k];
    const double mx = x[i][0] - g.test_x, my = (x[i][1] - d) - g.test_y;
    // NaN: never listed; a new radius or type (a fix, or a command between runs without setup)
    // needs new partners and a new law
    if (!(mx * mx + my * my < g.test_sq) | (radius[i] != g.radius) | (type[i] != g.type))
      moved(i, g, d);
    near_k[nnear] = k;
    nnear += g.ninner > 0;
  }
  int m = 0, runs = 0;
  for (int q = 0; q < nnear; q++) {
    const int k = near_k[q];
    const int i = local_grains[k];
    const Grain &g = local_state[k];
    const int n = g.ninner;
    if (m + n > batch.capacity) {
      if (THREE_D)
        flush_3d<CONTACT_ARMS>(m, runs, vb);
      else
        flush<CONTACT_ARMS>(m, runs);
      m = runs = 0;
      if (n > batch.capacity) batch.reserve(n);
    }
    const Partner *mine = &inner[(size_t) g.slot * capacity];
    const double xi = x[i][0], yi = x[i][1], ri = radius[i];
    const ContactCoeffs *law_i = &law[type[i] * stride];
    int *cj = batch.j.data();
    double *cdx = batch.dx.data(), *cdy = batch.dy.data(), *crsq = batch.rsq.data();
    double *cradius = batch.radius_j.data();
    const int first = m;
    const bool law_per_contact = !one_law;
    for (int p = 0; p < n; p++) {
      const Partner &b = mine[p];
      const double dx = xi - b.x, dy = yi - (b.y + d);
      const double rsq = dx * dx + dy * dy;
      const double sigma = ri + b.radius;
      cj[m] = b.disk;
      cdx[m] = dx;
      cdy[m] = dy;
      crsq[m] = rsq;
      cradius[m] = b.radius;
      if (law_per_contact) {
        const ContactCoeffs &k = law_i[base[b.disk].type];
        batch.eps[m] = k.eps;
        batch.gamma_n[m] = k.gamma_n;
        batch.gamma_s[m] = k.gamma_s;
        batch.mu[m] = k.mu;
      }
      m += !(rsq >= CUTOFF_SQ_FACTOR * (sigma * sigma));    // a NaN distance is kept
    }
    if (m == first) continue;
    const double dvx = v[i][0], dvy = v[i][1] - vb, omegai = omega[i][2];
    for (int c = first; c < m; c++) {
      batch.dvx[c] = dvx;
      batch.dvy[c] = dvy;
      batch.omega_i[c] = omegai;
      batch.radius_i[c] = ri;
    }
    batch.run_atom[runs] = i;
    batch.run_end[runs] = m;
    runs++;
  }
  if (THREE_D)
    flush_3d<CONTACT_ARMS>(m, runs, vb);
  else
    flush<CONTACT_ARMS>(m, runs);
  forces_step = update->ntimestep;
  energy_step = -1;    // new forces: the energy is summed again when read
}

template <bool CONTACT_ARMS> void FixBaseContact::flush(int contacts, int runs)
{
  if (contacts == 0) return;
  const Sawtooth::ContactBatch &b = batch;
  if (batch.evaluate<true, true, CONTACT_ARMS>(contacts, one_law, limits))
    batch.limit_stop(error, CMD, runs, limits, atom->tag, base_tags.data(), update->ntimestep);
  double **f = atom->f, **torque = atom->torque;
  int c = 0;
  for (int k = 0; k < runs; k++) {
    const int i = b.run_atom[k];
    double fxi = 0.0, fyi = 0.0, tzi = 0.0;
    for (const int end = b.run_end[k]; c < end; c++) {
      fxi += b.fx[c];
      fyi += b.fy[c];
      tzi += b.torque_i[c];
      if (vflag_global) {
        double w[6] = {b.dx[c] * b.fx[c], b.dy[c] * b.fy[c], 0.0, b.dx[c] * b.fy[c], 0.0, 0.0};
        v_tally(i, w);
      }
    }
    f[i][0] += fxi;
    f[i][1] += fyi;
    torque[i][2] += tzi;
    on_base[0] -= fxi;
    on_base[1] -= fyi;
    on_grain_x.emplace_back(i, fxi);
  }
}

// The batch's grain-rod contacts in 3D: the separation in the xy plane (n_z = 0), the grain's
// full velocity and spin against the rod's (0, v_base, 0) without spin, through the 3D law's
// vectorised loop; the first contact to break a limit stops the run, and each grain's sums are
// added after its contacts.
template <bool CONTACT_ARMS>
void FixBaseContact::flush_3d(int contacts, int runs, double base_speed)
{
  if (contacts == 0) return;
  const Sawtooth::ContactBatch &b = batch;
  Sawtooth::ContactBatch3 &r = batch3;
  if (r.capacity < b.capacity) r.reserve(b.capacity);
  using Triple = double[3];
  const Triple *v = (const Triple *) atom->v[0], *omega = (const Triple *) atom->omega[0];
  Triple *f = (Triple *) atom->f[0], *torque = (Triple *) atom->torque[0];
  int c = 0;
  for (int k = 0; k < runs; k++) {
    const int i = b.run_atom[k];
    const double dvx = v[i][0], dvy = v[i][1] - base_speed, dvz = v[i][2];
    for (const int end = b.run_end[k]; c < end; c++) {
      r.i[c] = i;
      r.j[c] = b.j[c];
      r.dx[c] = b.dx[c];
      r.dy[c] = b.dy[c];
      r.dz[c] = 0.0;
      r.rsq[c] = b.rsq[c];
      r.dvx[c] = dvx;
      r.dvy[c] = dvy;
      r.dvz[c] = dvz;
      r.wix[c] = omega[i][0];
      r.wiy[c] = omega[i][1];
      r.wiz[c] = omega[i][2];
      r.wjx[c] = r.wjy[c] = r.wjz[c] = 0.0;
      r.radius_i[c] = b.radius_i[c];
      r.radius_j[c] = b.radius_j[c];
      if (!one_law) {
        r.eps[c] = b.eps[c];
        r.gamma_n[c] = b.gamma_n[c];
        r.gamma_s[c] = b.gamma_s[c];
        r.mu[c] = b.mu[c];
      }
    }
  }
  if (r.evaluate<true, true, CONTACT_ARMS>(contacts, one_law, limits)) {
    const int k = r.first_broken(contacts, limits);
    const int at = k < 0 ? 0 : k;
    Sawtooth::contact_stop_3d(error, CMD, atom->tag[r.i[at]], base_tags[r.j[at]], r.rsq[at],
                              r.dvx[at] * r.dx[at] + r.dvy[at] * r.dy[at], r.dvx[at], r.dvy[at],
                              r.dvz[at], r.radius_i[at] + r.radius_j[at], limits,
                              update->ntimestep);
  }
  c = 0;
  for (int k = 0; k < runs; k++) {
    const int i = b.run_atom[k];
    double fxi = 0.0, fyi = 0.0, fzi = 0.0, txi = 0.0, tyi = 0.0, tzi = 0.0;
    for (const int end = b.run_end[k]; c < end; c++) {
      fxi += r.fx[c];
      fyi += r.fy[c];
      fzi += r.fz[c];
      txi += r.tix[c];
      tyi += r.tiy[c];
      tzi += r.tiz[c];
      if (vflag_global) {
        double w[6] = {r.dx[c] * r.fx[c], r.dy[c] * r.fy[c], 0.0,
                       r.dx[c] * r.fy[c], r.dx[c] * r.fz[c], r.dy[c] * r.fz[c]};
        v_tally(i, w);
      }
    }
    f[i][0] += fxi;
    f[i][1] += fyi;
    f[i][2] += fzi;
    torque[i][0] += txi;
    torque[i][1] += tyi;
    torque[i][2] += tzi;
    on_base[0] -= fxi;
    on_base[1] -= fyi;
    on_grain_x.emplace_back(i, fxi);
  }
}

// The contacts' LJ energy at the positions of this step's forces, summed when it is read (the
// positions do not change between the forces and the end of the step).
double FixBaseContact::compute_scalar()
{
  if (energy_step != update->ntimestep) {
    if (forces_step != update->ntimestep)
      error->all(FLERR,
                 "{}: its energy is known only on a step whose forces it computed (step {}, not "
                 "{}); read it during a run",
                 CMD, forces_step, update->ntimestep);
    energy = contact_energy();
    energy_step = update->ntimestep;
  }
  double all = 0.0;
  MPI_Allreduce(&energy, &all, 1, MPI_DOUBLE, MPI_SUM, world);
  return all;
}

double FixBaseContact::contact_energy() const
{
  double d, vb;
  vibrate->motion_now(d, vb);
  double **x = atom->x;
  const double *radius = atom->radius;
  const int *type = atom->type;
  const int stride = atom->ntypes + 1;
  double sum = 0.0;
  for (size_t k = 0; k < local_grains.size(); k++) {
    const Grain &g = local_state[k];
    const int i = local_grains[k];
    for (int p = 0; p < g.npartners; p++) {
      const Partner &b = partners[(size_t) g.slot * capacity + p];
      const double dx = x[i][0] - b.x, dy = x[i][1] - (b.y + d);
      const double rsq = dx * dx + dy * dy, sigma = radius[i] + b.radius;
      if (rsq < CUTOFF_SQ_FACTOR * (sigma * sigma))
        sum +=
            Sawtooth::lj_energy(sigma * sigma, rsq, law[type[i] * stride + base[b.disk].type].eps);
    }
  }
  return sum;
}

// The force of the group's grains on the base: x, then y.
double FixBaseContact::compute_vector(int n)
{
  if (on_base_step != update->ntimestep) {
    MPI_Allreduce(on_base, on_base_all, 2, MPI_DOUBLE, MPI_SUM, world);
    on_base_step = update->ntimestep;
  }
  return on_base_all[n];
}

double FixBaseContact::memory_usage()
{
  return (double) base.size() * sizeof(Disk) +
      (double) (partners.size() + inner.size()) * sizeof(Partner) +
      (double) by_tag.size() * sizeof(Grain) + (double) near.size() * sizeof(int);
}
