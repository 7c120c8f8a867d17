// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* pair_style gran/lj: settings, coefficients, init checks, the list the contacts come from,
   single(), restart and data output. The law is contact_law.h; the batches that evaluate it over
   the list are contact_batch.h's, and this file tallies their energy and virial. */

#include "pair_gran_lj.h"

#include "citation.h"
#include "contact_law.h"
#include "style_args.h"

#include "atom.h"
#include "citeme.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "memory.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

using namespace LAMMPS_NS;
using Sawtooth::ContactCoeffs;
using Sawtooth::ContactForce;
using Sawtooth::ContactState;
using Sawtooth::CUTOFF_SQ_FACTOR;

static const char *const STYLE = "Pair gran/lj";
static const char *const COEFF = "pair_coeff gran/lj";
static const double DEFAULT_OVERLAP_LIMIT = 0.7;
// 0.15 sigma_ij per step: grain-base impacts up to v = 20 at dt = 0.005; beyond, the contact is
// crossed in a few steps and restitution comes out wrong (even above 1)
static const double DEFAULT_STEP_LIMIT = 0.15;

PairGranLJ::PairGranLJ(LAMMPS *lmp) : Pair(lmp), contacts(lmp, STYLE)
{
  if (lmp->citeme) lmp->citeme->add(Sawtooth::CITATION);
  single_enable = 1;
  single_extra = 4;    // f_normal, f_tangential, slip, torque on i
  svector = new double[single_extra];
  // compute pair's one value: the pairs in the list the contacts come from (own or LAMMPS's),
  // which LAMMPS's closing "Neighs" statistics cannot count for the own list
  nextra = 1;
  pvector = new double[nextra];
  pvector[0] = 0.0;
  restartinfo = 1;
  writedata = 1;
  finitecutflag = 1;
  contact_arms = 1;
  overlap_limit = DEFAULT_OVERLAP_LIMIT;
  step_limit = DEFAULT_STEP_LIMIT;
  list_mode = LIST_AUTO;
  eps = gamma_n = gamma_s = mu = cut_user = nullptr;
  maxrad_type = nullptr;
}

PairGranLJ::~PairGranLJ()
{
  delete[] svector;
  delete[] pvector;
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(eps);
    memory->destroy(gamma_n);
    memory->destroy(gamma_s);
    memory->destroy(mu);
    memory->destroy(cut_user);
    delete[] maxrad_type;
  }
}

void PairGranLJ::allocate()
{
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  memory->create(eps, n + 1, n + 1, "pair:eps");
  memory->create(gamma_n, n + 1, n + 1, "pair:gamma_n");
  memory->create(gamma_s, n + 1, n + 1, "pair:gamma_s");
  memory->create(mu, n + 1, n + 1, "pair:mu");
  memory->create(cut_user, n + 1, n + 1, "pair:cut_user");
  for (int i = 0; i <= n; i++)
    for (int j = 0; j <= n; j++) {
      setflag[i][j] = 0;
      cut_user[i][j] = -1.0;
    }
  maxrad_type = new double[n + 1];
  for (int i = 0; i <= n; i++) maxrad_type[i] = 0.0;
}

/* ---------------------------------------------------------------------- */

void PairGranLJ::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  // The list anew when LAMMPS has just reneighboured (its atoms may have been sorted,
  // exchanged, new), or at the first forces since LAMMPS was initialised without
  // reneighbouring (write_restart and write_data, between the chunks of a 'run every', move
  // atoms and refresh the ghosts). Atoms added or deleted since (a 'run ... pre no' after
  // delete_atoms) leave no valid ghosts to list from: a stop, where LAMMPS's own list would be
  // used stale.
  if (own_list) {
    const bool fresh = own_nlocal < 0;
    const bool changed = fresh
        ? atom->natoms != init_natoms
        : atom->nlocal != own_nlocal || atom->nlocal + atom->nghost != own_nall;
    if (changed && neighbor->ago != 0)
      Sawtooth::stop_one(error, FLERR,
                         fmt::format("{}: atoms were added or deleted without LAMMPS "
                                     "reneighbouring before step {} (a 'run ... pre no' after "
                                     "delete_atoms or create_atoms?): use 'pre yes'",
                                     STYLE, update->ntimestep));
    if (fresh || neighbor->ago == 0) build_own_list();
  }
  const Sawtooth::HalfList pairs = own_list
      ? Sawtooth::HalfList{own.inum(), own.ilist(), own.numneigh(), own.firstneigh()}
      : Sawtooth::HalfList{list->inum, list->ilist, list->numneigh, list->firstneigh};
  const Sawtooth::ContactLaws laws{table.data(), atom->ntypes + 1, one_law ? &common_law : nullptr};
  const Sawtooth::ContactTally tallies{&PairGranLJ::tally, this, eflag_either != 0};
  // one branch per step, outside the pair loops: the 2D pass is as it was
  contacts.compute(pairs, laws, limits(), evflag ? &tallies : nullptr, three_d);
  if (vflag_fdotr) virial_fdotr_compute();
  if (eflag_global) {
    bigint listed = 0;
    for (int k = 0; k < pairs.inum; k++) listed += pairs.numneigh[pairs.ilist[k]];
    pvector[0] = (double) listed;
  }
}

// A contact's energy and virial, through the Pair tallies (protected: the batches call this).
void PairGranLJ::tally(void *self, int i, int j, int nlocal, int newton, double evdwl, double fx,
                       double fy, double fz, double dx, double dy, double dz)
{
  static_cast<PairGranLJ *>(self)->ev_tally_xyz(i, j, nlocal, newton, evdwl, 0.0, fx, fy, fz, dx,
                                                dy, dz);
}

Sawtooth::ContactLimits PairGranLJ::limits() const
{
  return Sawtooth::contact_limits(overlap_limit, step_limit, update->dt);
}

static bool same_law(const ContactCoeffs &a, const ContactCoeffs &b)
{
  return a.eps == b.eps && a.gamma_n == b.gamma_n && a.gamma_s == b.gamma_s && a.mu == b.mu;
}

/* ---------------------------------------------------------------------- */

void PairGranLJ::settings(int narg, char **arg)
{
  contact_arms = 1;
  overlap_limit = DEFAULT_OVERLAP_LIMIT;
  step_limit = DEFAULT_STEP_LIMIT;
  list_mode = LIST_AUTO;
  int iarg = 0;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (iarg + 1 >= narg)
      error->all(FLERR,
                 "{}: keyword {} needs a value (pair_style gran/lj [arms contact|radius] "
                 "[overlap_limit x] [step_limit x] [neigh auto|own|lammps])",
                 STYLE, key);
    const std::string value = arg[iarg + 1];
    if (key == "arms") {
      if (value == "contact")
        contact_arms = 1;
      else if (value == "radius")
        contact_arms = 0;
      else
        error->all(FLERR, "{}: arms = {} is not allowed; it must be contact or radius", STYLE,
                   value);
    } else if (key == "overlap_limit") {
      overlap_limit =
          Sawtooth::real_arg(error, STYLE, "overlap_limit", arg[iarg + 1], {0.0, 1.0, false, true});
    } else if (key == "step_limit") {
      step_limit =
          Sawtooth::real_arg(error, STYLE, "step_limit", arg[iarg + 1], {0.0, 1.0, false, true});
    } else if (key == "neigh") {
      if (value == "auto")
        list_mode = LIST_AUTO;
      else if (value == "own")
        list_mode = LIST_OWN;
      else if (value == "lammps")
        list_mode = LIST_LAMMPS;
      else
        error->all(FLERR, "{}: neigh = {} is not allowed; it must be auto, own or lammps", STYLE,
                   value);
    } else {
      error->all(FLERR, "{}: unknown keyword {}; allowed: arms, overlap_limit, step_limit, neigh",
                 STYLE, key);
    }
    iarg += 2;
  }
}

void PairGranLJ::coeff(int narg, char **arg)
{
  if (narg != 6 && narg != 7)
    error->all(FLERR,
               "{}: expected 'pair_coeff I J eps gamma_n gamma_s mu [cutoff]' (6 or 7 "
               "arguments), got {}",
               COEFF, narg);
  if (!allocated) allocate();

  const int ntypes = atom->ntypes;
  int ilo, ihi, jlo, jhi;
  const char *names[2] = {"I", "J"};
  for (int k = 0; k < 2; k++)
    if (!strchr(arg[k], '*'))
      Sawtooth::integer_arg(error, COEFF, std::string("atom type ") + names[k], arg[k], 1, ntypes);
  utils::bounds(FLERR, arg[0], 1, ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, ntypes, jlo, jhi, error);

  const double eps_one = Sawtooth::real_arg(error, COEFF, "eps", arg[2], Sawtooth::positive());
  const double gn_one =
      Sawtooth::real_arg(error, COEFF, "gamma_n", arg[3], Sawtooth::non_negative());
  const double gs_one =
      Sawtooth::real_arg(error, COEFF, "gamma_s", arg[4], Sawtooth::non_negative());
  const double mu_one = Sawtooth::real_arg(error, COEFF, "mu", arg[5], Sawtooth::non_negative());
  const double cut_one = narg == 7
      ? Sawtooth::real_arg(error, COEFF, "cutoff", arg[6], Sawtooth::non_negative())
      : -1.0;

  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = (jlo > i ? jlo : i); j <= jhi; j++) {
      eps[i][j] = eps_one;
      gamma_n[i][j] = gn_one;
      gamma_s[i][j] = gs_one;
      mu[i][j] = mu_one;
      cut_user[i][j] = cut_one;
      setflag[i][j] = 1;
      count++;
    }
  if (count == 0) error->all(FLERR, "{}: types {} {} select no type pair", COEFF, arg[0], arg[1]);
}

/* ---------------------------------------------------------------------- */

void PairGranLJ::init_style()
{
  three_d = domain->dimension == 3;
  // per-atom attributes, not Atom::sphere_flag (gone after 2021): works on every LAMMPS version
  if (!(atom->radius_flag && atom->rmass_flag && atom->omega_flag && atom->torque_flag))
    error->all(FLERR,
               "{} needs per-atom radius, rmass, omega and torque (dimension {}: {}): use "
               "'atom_style sphere'",
               STYLE, domain->dimension,
               three_d ? "omega and torque as 3-vectors" : "omega and torque about z");
  if (comm->ghost_velocity == 0)
    error->all(FLERR,
               "{} needs ghost velocities for damping and friction: add 'comm_modify vel "
               "yes'",
               STYLE);

  // largest radius per type over all ranks: it sets the neighbor cutoff in init_one
  const int ntypes = atom->ntypes;
  const double *radius = atom->radius;
  const int *type = atom->type;
  double *local = new double[ntypes + 1];
  for (int t = 0; t <= ntypes; t++) local[t] = 0.0;
  int bad_local = 0;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(radius[i] > 0.0)) bad_local++;
    if (radius[i] > local[type[i]]) local[type[i]] = radius[i];
  }
  int bad = 0;
  MPI_Allreduce(&bad_local, &bad, 1, MPI_INT, MPI_SUM, world);
  if (bad)
    error->all(FLERR,
               "{}: {} atoms have a diameter <= 0 (or NaN); every grain and base disk "
               "needs a positive diameter",
               STYLE, bad);
  MPI_Allreduce(local, maxrad_type, ntypes + 1, MPI_DOUBLE, MPI_MAX, world);
  delete[] local;

  damping_stability_warnings();

  // the variant carries only the terms some type pair needs
  bool damping = false, tangential = false;
  common_law = pair_coeffs(1, 1);
  one_law = true;
  for (int i = 1; i <= ntypes; i++)
    for (int j = i; j <= ntypes; j++) {
      const ContactCoeffs k = pair_coeffs(i, j);
      if (k.gamma_n > 0.0) damping = true;
      if (k.gamma_s > 0.0 && k.mu > 0.0) tangential = true;
      one_law = one_law && same_law(k, common_law);
    }
  contacts.select({damping, tangential, contact_arms != 0});
  if (comm->me == 0)
    utils::logmesg(lmp, "{} variant: LJ repulsion{}{}{}{}\n", STYLE,
                   damping ? " + normal damping" : " (no normal damping)",
                   tangential ? " + tangential friction and torque"
                              : " (no tangential force, no torque)",
                   tangential ? (contact_arms ? ", contact-point arms" : ", radius arms") : "",
                   three_d ? "; spheres in 3D" : "");

  const char *obstacle = list_mode == LIST_LAMMPS ? "neigh lammps" : own_list_obstacle();
  if (list_mode == LIST_OWN && obstacle)
    error->all(FLERR, "{}: neigh own is not possible with {}; use neigh auto or lammps", STYLE,
               obstacle);
  own_list = obstacle == nullptr;
  own_nlocal = own_nall = -1;
  init_natoms = atom->natoms;
  if (comm->me == 0)
    utils::logmesg(lmp, "{} neighbour list: {}{}\n", STYLE,
                   own_list ? "its own, rebuilt whenever LAMMPS reneighbours" : "LAMMPS's",
                   own_list ? "" : fmt::format(" ({})", obstacle));
  if (!own_list) {
    multi_binning_warning();
    neighbor->request(this, instance_me);
  }
}

// Why the style's own list could not give the pairs LAMMPS's list would, or nullptr. It keeps
// LAMMPS's cutoffs, newton rule, type exclusions and include group; LAMMPS's list is needed for
// the rest: a hybrid's skip lists, newton off, special bonds, group and molecule exclusions,
// comm_modify mode multi (whose reduced ghosts LAMMPS's multi lists rely on, pairs of a small
// and a large atom listed from the small atom's side) and respa (atoms move between a rebuild
// and the outer level's forces).
const char *PairGranLJ::own_list_obstacle() const
{
  if (domain->dimension == 3) return "dimension 3 (its own list is of the xy plane)";
  if (force->pair != this) return "pair_style hybrid (gran/lj as one of its styles)";
  if (!force->newton_pair) return "newton off for pairs";
  if (atom->molecular) return "a molecular atom style (special bonds)";
  if (neighbor->nex_group || neighbor->nex_mol) return "neigh_modify exclude group or molecule";
  if (comm->mode != Comm::SINGLE) return "comm_modify mode multi";
  if (utils::strmatch(update->integrate_style, "^respa")) return "run_style respa";
  return nullptr;
}

// The own list from the atoms as they are: the pairs of the type pairs that interact within
// LAMMPS's neighbour cutoff (from the types' largest radii at the run's start, plus the skin),
// as LAMMPS's list has them, of the include group's atoms if there is one. An atom grown past
// the cutoff since (its contacts could be missed: the ghosts cover the cutoff) stops the run.
void PairGranLJ::build_own_list()
{
  const int ntypes = atom->ntypes, stride = ntypes + 1;
  if (own_nlocal < 0) {    // the first build since init: LAMMPS's cutoffs are set by now
    own_reach_sq.assign((size_t) stride * stride, 0.0);
    for (int i = 1; i <= ntypes; i++)
      for (int j = 1; j <= ntypes; j++)
        if (cutsq[i][j] > 0.0 && !type_pair_excluded(i, j))
          own_reach_sq[i * stride + j] = neighbor->cutneighsq[i][j];
  }
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  const int include = neighbor->includegroup;
  using Triple = double[3];
  const Sawtooth::ListAtoms atoms{(const Triple *) atom->x[0],
                                  atom->radius,
                                  atom->type,
                                  atom->mask,
                                  include ? atom->nfirst : nlocal,
                                  nlocal,
                                  nall,
                                  include ? group->bitmask[include] : 0};
  const int bad = own.build(atoms, Sawtooth::ListRule{own_reach_sq.data(), stride});
  if (bad >= 0)
    Sawtooth::stop_one(error, FLERR,
                       fmt::format("[non_finite] {}: atom {} is at ({}, {}) on step {}", STYLE,
                                   atom->tag[bad], atom->x[bad][0], atom->x[bad][1],
                                   update->ntimestep));
  const std::vector<double> &rmax = own.max_radius();
  for (int i = 1; i <= ntypes; i++)
    for (int j = i; j <= ntypes; j++) {
      if (own_reach_sq[i * stride + j] == 0.0 || rmax[i] == 0.0 || rmax[j] == 0.0) continue;
      const double reach = std::sqrt(CUTOFF_SQ_FACTOR) * (rmax[i] + rmax[j]) + neighbor->skin;
      if (reach * reach > neighbor->cutneighsq[i][j] * (1.0 + 1e-12))
        Sawtooth::stop_one(
            error, FLERR,
            fmt::format("{}: atoms of types {} {} reach {:.8g} (radii up to {:.8g}, {:.8g} plus "
                        "the skin), beyond the neighbour cutoff {:.8g} set at the run's start "
                        "(step {}): their contacts could be missed; start a new run after the "
                        "radii grow, or give the pair a larger cutoff in pair_coeff",
                        STYLE, i, j, reach, rmax[i], rmax[j], std::sqrt(neighbor->cutneighsq[i][j]),
                        update->ntimestep));
    }
  own_nlocal = nlocal;
  own_nall = nall;
}

double PairGranLJ::memory_usage()
{
  return Pair::memory_usage() + own.memory_usage();
}

// Explicit normal damping of a pair of free atoms is unstable for gamma_n dt / m_eff >= 2 (and
// dense contact networks at about half that). Only a warning: a base disk moved by fix move has
// infinite effective mass whatever its rmass.
void PairGranLJ::damping_stability_warnings()
{
  const int ntypes = atom->ntypes;
  std::vector<double> local(ntypes + 1, std::numeric_limits<double>::infinity());
  std::vector<double> mmin(ntypes + 1);
  for (int i = 0; i < atom->nlocal; i++)
    local[atom->type[i]] = std::min(local[atom->type[i]], atom->rmass[i]);
  MPI_Allreduce(local.data(), mmin.data(), ntypes + 1, MPI_DOUBLE, MPI_MIN, world);
  if (comm->me != 0) return;
  for (int i = 1; i <= ntypes; i++)
    for (int j = i; j <= ntypes; j++) {
      if (!std::isfinite(mmin[i]) || !std::isfinite(mmin[j])) continue;
      if (type_pair_excluded(i, j)) continue;
      const double m_eff = mmin[i] * mmin[j] / (mmin[i] + mmin[j]);
      const double gn = pair_coeffs(i, j).gamma_n;
      const double ratio = gn * update->dt / m_eff;
      if (ratio >= 1.0)
        error->warning(FLERR,
                       "{}: gamma_n dt / m_eff = {:.3g} for the lightest atoms of types "
                       "{} {}: explicit normal damping of two free atoms is unstable from 2 on, "
                       "dense contacts from about 1 (dt < {:.3g} is safe if both are "
                       "integrated)",
                       STYLE, ratio, i, j, 0.5 * m_eff / gn);
    }
}

// neighbor multi bins each collection at half its own cutoff. A type whose atoms do not interact
// with each other (cutoff 0, such as a rigid wall's) has none: LAMMPS then gives it one bin the
// size of the box, and every build visits all pairs of its atoms, unless neigh_modify binsize sets
// the bins of the collection with the smallest cutoff.
void PairGranLJ::multi_binning_warning()
{
  if (comm->me != 0 || neighbor->style != Neighbor::MULTI || neighbor->interval_collection_flag)
    return;
  int unbinned = 0;
  for (int i = 1; i <= atom->ntypes; i++)
    if (setflag[i][i] && cut_user[i][i] == 0.0) unbinned++;
  if (unbinned > 1 || (unbinned == 1 && !neighbor->binsizeflag))
    error->warning(FLERR,
                   "{}: neighbor multi with {} atom type(s) of cutoff 0 to their own type: "
                   "LAMMPS bins such a type in one bin, and each neighbor build then visits all "
                   "pairs of its atoms; give one such type at most, and set its bins with "
                   "neigh_modify binsize (e.g. half the largest cutoff plus the skin)",
                   STYLE, unbinned);
}

// Type pairs that never interact: excluded by neigh_modify exclude type I J, or given cutoff 0
bool PairGranLJ::type_pair_excluded(int i, int j) const
{
  if (setflag[i][j] && cut_user[i][j] == 0.0) return true;
  for (int k = 0; k < neighbor->nex_type; k++)
    if ((neighbor->ex1_type[k] == i && neighbor->ex2_type[k] == j) ||
        (neighbor->ex1_type[k] == j && neighbor->ex2_type[k] == i))
      return true;
  return false;
}

// Type pair I J as pair_coeff set it, or mixed: geometric means of the I I and J J coefficients
// (LAMMPS checks that every I I is set before init_style).
ContactCoeffs PairGranLJ::pair_coeffs(int i, int j) const
{
  if (setflag[i][j]) return ContactCoeffs{eps[i][j], gamma_n[i][j], gamma_s[i][j], mu[i][j]};
  return ContactCoeffs{std::sqrt(eps[i][i] * eps[j][j]), std::sqrt(gamma_n[i][i] * gamma_n[j][j]),
                       std::sqrt(gamma_s[i][i] * gamma_s[j][j]), std::sqrt(mu[i][i] * mu[j][j])};
}

double PairGranLJ::init_one(int i, int j)
{
  const ContactCoeffs k = pair_coeffs(i, j);
  eps[i][j] = k.eps;
  gamma_n[i][j] = k.gamma_n;
  gamma_s[i][j] = k.gamma_s;
  mu[i][j] = k.mu;
  if (setflag[i][j] == 0) cut_user[i][j] = -1.0;
  const double cut_auto = std::sqrt(CUTOFF_SQ_FACTOR) * (maxrad_type[i] + maxrad_type[j]);
  double cut = cut_auto;
  if (cut_user[i][j] == 0.0) {
    cut = 0.0;    // the pair does not interact: never in a list (neighbor multi: no stencil)
  } else if (cut_user[i][j] > 0.0) {
    if (cut_user[i][j] < cut_auto)
      error->all(FLERR,
                 "{}: cutoff {} for types {} {} is smaller than 2^(1/6)(r_max,{} + r_max,{}) "
                 "= {:.8g} for the atoms present; pairs would be missed",
                 COEFF, cut_user[i][j], i, j, i, j, cut_auto);
    cut = cut_user[i][j];
  }

  const int stride = atom->ntypes + 1;
  if (table.size() != (size_t) (stride * stride)) table.assign(stride * stride, ContactCoeffs{});
  table[i * stride + j] = table[j * stride + i] = k;

  eps[j][i] = eps[i][j];
  gamma_n[j][i] = gamma_n[i][j];
  gamma_s[j][i] = gamma_s[i][j];
  mu[j][i] = mu[i][j];
  cut_user[j][i] = cut_user[i][j];
  return cut;
}

/* ---------------------------------------------------------------------- */

double PairGranLJ::single(int i, int j, int itype, int jtype, double rsq, double /*factor_coul*/,
                          double /*factor_lj*/, double &fforce)
{
  const double *radius = atom->radius;
  const double sigma = radius[i] + radius[j];
  for (int k = 0; k < single_extra; k++) svector[k] = 0.0;
  fforce = 0.0;
  if (rsq >= CUTOFF_SQ_FACTOR * sigma * sigma) return 0.0;
  if (three_d) return single_3d(i, j, itype, jtype, rsq, fforce);

  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  const ContactState state{x[i][0] - x[j][0], x[i][1] - x[j][1], rsq,
                           v[i][0] - v[j][0], v[i][1] - v[j][1], omega[i][2],
                           omega[j][2],       radius[i],         radius[j]};
  const ContactCoeffs coeffs{eps[itype][jtype], gamma_n[itype][jtype], gamma_s[itype][jtype],
                             mu[itype][jtype]};
  // the general variant: single() is for analysis, not speed
  const ContactForce c = contact_arms ? Sawtooth::contact_force<true, true, true>(state, coeffs)
                                      : Sawtooth::contact_force<true, true, false>(state, coeffs);
  fforce = c.f_normal / std::sqrt(rsq);
  svector[0] = c.f_normal;
  svector[1] = c.f_tangential;
  svector[2] = c.slip;
  svector[3] = c.torque_i;
  return Sawtooth::lj_energy(sigma * sigma, rsq, coeffs.eps);
}

// single() in 3D: svector holds f_normal, |f_t|, |v_t| and |torque on i|.
double PairGranLJ::single_3d(int i, int j, int itype, int jtype, double rsq, double &fforce)
{
  const double *radius = atom->radius;
  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  const Sawtooth::ContactState3 state{
      x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2], rsq,         v[i][0] - v[j][0],
      v[i][1] - v[j][1], v[i][2] - v[j][2], omega[i][0],       omega[i][1], omega[i][2],
      omega[j][0],       omega[j][1],       omega[j][2],       radius[i],   radius[j]};
  const ContactCoeffs coeffs{eps[itype][jtype], gamma_n[itype][jtype], gamma_s[itype][jtype],
                             mu[itype][jtype]};
  const Sawtooth::ContactForce3 c = contact_arms
      ? Sawtooth::contact_force_3d<true, true, true>(state, coeffs)
      : Sawtooth::contact_force_3d<true, true, false>(state, coeffs);
  fforce = c.f_normal / std::sqrt(rsq);
  svector[0] = c.f_normal;
  svector[1] = c.f_tangential;
  svector[2] = c.slip;
  svector[3] = std::sqrt(c.tix * c.tix + c.tiy * c.tiy + c.tiz * c.tiz);
  const double sigma = radius[i] + radius[j];
  return Sawtooth::lj_energy(sigma * sigma, rsq, coeffs.eps);
}

// 'neighbor multi' sizes bins and stencils per atom (collection/interval) from these; an explicit
// pair_coeff cutoff still applies to the type-based lists.
double PairGranLJ::atom2cut(int i)
{
  return std::sqrt(CUTOFF_SQ_FACTOR) * 2.0 * atom->radius[i];
}

double PairGranLJ::radii2cut(double r1, double r2)
{
  return std::sqrt(CUTOFF_SQ_FACTOR) * (r1 + r2);
}

/* ---------------------------------------------------------------------- */

void PairGranLJ::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (setflag[i][j]) {
        const double c[5] = {eps[i][j], gamma_n[i][j], gamma_s[i][j], mu[i][j], cut_user[i][j]};
        fwrite(c, sizeof(double), 5, fp);
      }
    }
}

void PairGranLJ::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  allocate();
  const int me = comm->me;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      if (me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      if (setflag[i][j]) {
        double c[5];
        if (me == 0) utils::sfread(FLERR, c, sizeof(double), 5, fp, nullptr, error);
        MPI_Bcast(c, 5, MPI_DOUBLE, 0, world);
        eps[i][j] = c[0];
        gamma_n[i][j] = c[1];
        gamma_s[i][j] = c[2];
        mu[i][j] = c[3];
        cut_user[i][j] = c[4];
      }
    }
}

void PairGranLJ::write_restart_settings(FILE *fp)
{
  fwrite(&contact_arms, sizeof(int), 1, fp);
  fwrite(&overlap_limit, sizeof(double), 1, fp);
  fwrite(&step_limit, sizeof(double), 1, fp);
}

void PairGranLJ::read_restart_settings(FILE *fp)
{
  if (comm->me == 0) {
    utils::sfread(FLERR, &contact_arms, sizeof(int), 1, fp, nullptr, error);
    utils::sfread(FLERR, &overlap_limit, sizeof(double), 1, fp, nullptr, error);
    utils::sfread(FLERR, &step_limit, sizeof(double), 1, fp, nullptr, error);
  }
  MPI_Bcast(&contact_arms, 1, MPI_INT, 0, world);
  MPI_Bcast(&overlap_limit, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&step_limit, 1, MPI_DOUBLE, 0, world);
}

void PairGranLJ::write_data(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++)
    fprintf(fp, "%d %.17g %.17g %.17g %.17g\n", i, eps[i][i], gamma_n[i][i], gamma_s[i][i],
            mu[i][i]);
}

void PairGranLJ::write_data_all(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      fprintf(fp, "%d %d %.17g %.17g %.17g %.17g", i, j, eps[i][j], gamma_n[i][j], gamma_s[i][j],
              mu[i][j]);
      if (cut_user[i][j] >= 0.0) fprintf(fp, " %.17g", cut_user[i][j]);
      fputc('\n', fp);
    }
}
