// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* pair_style gran/lj: inner loop, coefficients, init checks, restart and data output.
   The contact itself lives in contact_law.h; this file only feeds it and tallies. */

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

// On x86-64 Linux with GCC the contact-law loop is compiled three times, for the baseline
// instruction set, for AVX2 and for AVX-512, and the loader picks the widest the processor runs:
// one binary, 4- or 8-wide vectors where there are any. All do the same IEEE operations (this
// file is compiled with -ffp-contract=off: no fused multiply-add), so they give the same forces
// bit for bit.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__gnu_linux__) && \
    !defined(SAWTOOTH_NO_DISPATCH)
#define SAWTOOTH_HOT __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define SAWTOOTH_HOT
#endif

PairGranLJ::PairGranLJ(LAMMPS *lmp) : Pair(lmp)
{
  if (lmp->citeme) lmp->citeme->add(Sawtooth::CITATION);
  single_enable = 1;
  single_extra = 4;    // f_normal, f_tangential, slip, torque on i
  svector = new double[single_extra];
  restartinfo = 1;
  writedata = 1;
  finitecutflag = 1;
  contact_arms = 1;
  overlap_limit = DEFAULT_OVERLAP_LIMIT;
  step_limit = DEFAULT_STEP_LIMIT;
  list_mode = LIST_AUTO;
  eps = gamma_n = gamma_s = mu = cut_user = nullptr;
  maxrad_type = nullptr;
  select_kernels<true, true, true>();
}

PairGranLJ::~PairGranLJ()
{
  delete[] svector;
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
  (this->*kernel[evflag ? 1 : 0][force->newton_pair ? 1 : 0])();
  if (vflag_fdotr) virial_fdotr_compute();
}

static bool same_law(const ContactCoeffs &a, const ContactCoeffs &b)
{
  return a.eps == b.eps && a.gamma_n == b.gamma_n && a.gamma_s == b.gamma_s && a.mu == b.mu;
}

// The contact law is evaluated in four passes over batches of contacts, as in the reference
// kernel's design (written again here: plugin/ shares no code with it): select the listed pairs
// inside their cutoff (branch-free), gather what the law needs into flat arrays, evaluate the law
// and the limit checks in one loop without branches, which the compiler vectorises, and scatter
// the forces. Every contact does the same IEEE operations as in a pair-by-pair loop, and the
// scatter adds them in the same order, so the forces are those of such a loop bit for bit.
template <int EVFLAG, int NEWTON, bool DAMPING, bool TANGENTIAL, bool CONTACT_ARMS>
void PairGranLJ::eval()
{
  // per-atom arrays are contiguous: index them as flat triples, saving a pointer load per use
  using Triple = double[3];
  const Triple *x = (const Triple *) atom->x[0];
  const double *radius = atom->radius;
  const int inum = own_list ? own.inum() : list->inum;
  const int *ilist = own_list ? own.ilist() : list->ilist;
  const int *numneigh = own_list ? own.numneigh() : list->numneigh;
  int *const *firstneigh = own_list ? own.firstneigh() : list->firstneigh;

  if (batch.capacity == 0) batch.reserve(BATCH_CONTACTS);
  int *cj = batch.j.data(), *run_atom = batch.run_atom.data(), *run_end = batch.run_end.data();
  double *cdx = batch.dx.data(), *cdy = batch.dy.data(), *crsq = batch.rsq.data();
  double *cradius = batch.radius_j.data();
  int m = 0, runs = 0;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    if (m + jnum > batch.capacity) {
      flush<EVFLAG, NEWTON, DAMPING, TANGENTIAL, CONTACT_ARMS>(m, runs);
      m = runs = 0;
      if (jnum > batch.capacity) {
        batch.reserve(jnum);
        cj = batch.j.data(), run_atom = batch.run_atom.data(), run_end = batch.run_end.data();
        cdx = batch.dx.data(), cdy = batch.dy.data(), crsq = batch.rsq.data();
        cradius = batch.radius_j.data();
      }
    }
    const double xi = x[i][0], yi = x[i][1], radi = radius[i];
    const int first = m;
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double dx = xi - x[j][0];
      const double dy = yi - x[j][1];
      const double rsq = dx * dx + dy * dy;
      const double radj = radius[j];
      const double sigma = radi + radj;
      const double sigma_sq = sigma * sigma;
      cj[m] = j;
      cradius[m] = radj;
      cdx[m] = dx;
      cdy[m] = dy;
      crsq[m] = rsq;
      // written as 'not outside' so that a NaN distance is kept, and the overlap check stops it
      m += !(rsq >= CUTOFF_SQ_FACTOR * sigma_sq);
    }
    if (m > first) {
      run_atom[runs] = i;
      run_end[runs] = m;
      runs++;
    }
  }
  flush<EVFLAG, NEWTON, DAMPING, TANGENTIAL, CONTACT_ARMS>(m, runs);
}

template <int EVFLAG, int NEWTON, bool DAMPING, bool TANGENTIAL, bool CONTACT_ARMS>
void PairGranLJ::flush(int contacts, int runs)
{
  if (contacts == 0) return;
  gather<TANGENTIAL>(runs);
  double overlap_sq, step_sq;
  limits(overlap_sq, step_sq);
  const ContactCoeffs *law = one_law ? &common_law : nullptr;
  if (evaluate<DAMPING, TANGENTIAL, CONTACT_ARMS>(batch, contacts, law, overlap_sq, step_sq))
    limit_stop(STYLE, batch, runs, overlap_sq, step_sq, atom->tag);
  scatter<EVFLAG, NEWTON, TANGENTIAL>(runs);
}

void PairGranLJ::limits(double &overlap_sq, double &step_sq) const
{
  overlap_sq = overlap_limit * overlap_limit;
  // |v_n| dt > step_limit sigma  <=>  (v_ij . r_ij)^2 > step_limit^2 sigma^2 r^2 / dt^2
  step_sq = step_limit > 0.0 ? step_limit * step_limit / (update->dt * update->dt)
                             : std::numeric_limits<double>::infinity();
}

void PairGranLJ::ContactBatch::reserve(int contacts)
{
  capacity = contacts;
  j.resize(contacts);
  run_atom.resize(contacts);
  run_end.resize(contacts);
  for (std::vector<double> *a :
       {&dx, &dy, &rsq, &dvx, &dvy, &omega_i, &omega_j, &radius_i, &radius_j, &eps, &gamma_n,
        &gamma_s, &mu, &fx, &fy, &torque_i, &torque_j})
    a->resize(contacts);
}

// Velocities, spins and atom i's radius for each selected contact (select wrote j's radius, which
// it had loaded), and its coefficients unless every type pair has the same.
template <bool TANGENTIAL> void PairGranLJ::gather(int runs)
{
  using Triple = double[3];
  const Triple *v = (const Triple *) atom->v[0];
  const Triple *omega = (const Triple *) atom->omega[0];
  const double *radius = atom->radius;
  const int *type = atom->type;
  const int stride = atom->ntypes + 1;
  const int *cj = batch.j.data(), *run_atom = batch.run_atom.data();
  const int *run_end = batch.run_end.data();
  double *dvx = batch.dvx.data(), *dvy = batch.dvy.data();
  double *omega_i = batch.omega_i.data(), *omega_j = batch.omega_j.data();
  double *radius_i = batch.radius_i.data();
  double *eps = batch.eps.data(), *gamma_n = batch.gamma_n.data();
  double *gamma_s = batch.gamma_s.data(), *mu = batch.mu.data();
  int c = 0;
  for (int k = 0; k < runs; k++) {
    const int i = run_atom[k];
    const ContactCoeffs *coeffs_i = &table[type[i] * stride];
    const double vxi = v[i][0], vyi = v[i][1], radi = radius[i];
    const double omegai = TANGENTIAL ? omega[i][2] : 0.0;
    for (const int end = run_end[k]; c < end; c++) {
      const int j = cj[c];
      dvx[c] = vxi - v[j][0];
      dvy[c] = vyi - v[j][1];
      omega_i[c] = omegai;
      omega_j[c] = TANGENTIAL ? omega[j][2] : 0.0;
      radius_i[c] = radi;
      if (!one_law) {
        const ContactCoeffs &coeffs = coeffs_i[type[j]];
        eps[c] = coeffs.eps;
        gamma_n[c] = coeffs.gamma_n;
        gamma_s[c] = coeffs.gamma_s;
        mu[c] = coeffs.mu;
      }
    }
  }
}

// The contact law over the batch, with its coefficients per contact or the one law of every
// pair; true if a contact breaks a limit. The loop the time goes into, compiled for AVX2 where
// it can.
template <bool DAMPING, bool TANGENTIAL, bool CONTACT_ARMS>
SAWTOOTH_HOT bool PairGranLJ::evaluate(ContactBatch &b, int contacts, const ContactCoeffs *law,
                                       double overlap_sq, double step_sq)
{
  const double *dx = b.dx.data(), *dy = b.dy.data(), *rsq = b.rsq.data();
  const double *dvx = b.dvx.data(), *dvy = b.dvy.data();
  const double *omega_i = b.omega_i.data(), *omega_j = b.omega_j.data();
  const double *radius_i = b.radius_i.data(), *radius_j = b.radius_j.data();
  const double *eps = b.eps.data(), *gamma_n = b.gamma_n.data(), *gamma_s = b.gamma_s.data();
  const double *mu = b.mu.data();
  double *fx = b.fx.data(), *fy = b.fy.data(), *torque_i = b.torque_i.data();
  double *torque_j = b.torque_j.data();
  int broken = 0;
  const auto contact = [&](int c, const ContactCoeffs &coeffs) {
    const ContactState state{dx[c],      dy[c],      rsq[c],      dvx[c],     dvy[c],
                             omega_i[c], omega_j[c], radius_i[c], radius_j[c]};
    const ContactForce f =
        Sawtooth::contact_force<DAMPING, TANGENTIAL, CONTACT_ARMS>(state, coeffs);
    fx[c] = f.fx;
    fy[c] = f.fy;
    torque_i[c] = f.torque_i;
    torque_j[c] = f.torque_j;
    const double sigma = radius_i[c] + radius_j[c];
    broken |= Sawtooth::overlaps(rsq[c], sigma, overlap_sq) |
        Sawtooth::too_fast(dx[c], dy[c], rsq[c], dvx[c], dvy[c], sigma, step_sq);
  };
  // The arrays are distinct; saying so lets GCC vectorise (too many to check at run time).
  if (law) {
    const ContactCoeffs coeffs = *law;
#pragma GCC ivdep
    for (int c = 0; c < contacts; c++) contact(c, coeffs);
  } else {
#pragma GCC ivdep
    for (int c = 0; c < contacts; c++)
      contact(c, ContactCoeffs{eps[c], gamma_n[c], gamma_s[c], mu[c]});
  }
  return broken != 0;
}

// fix base/contact evaluates its batches with the full law (zero coefficients give the same
// forces as the variants without their terms)
template bool PairGranLJ::evaluate<true, true, true>(ContactBatch &, int, const ContactCoeffs *,
                                                     double, double);
template bool PairGranLJ::evaluate<true, true, false>(ContactBatch &, int, const ContactCoeffs *,
                                                      double, double);

// The error of the first contact of the batch, in run order, that breaks a limit: atom i of its
// run and its partner, named by partner_tag[j] (atom tags here; fix base/contact passes the base
// disks' tags).
void PairGranLJ::limit_stop(const char *who, const ContactBatch &b, int runs, double overlap_sq,
                            double step_sq, const tagint *partner_tag) const
{
  int c = 0;
  for (int k = 0; k < runs; k++)
    for (const int i = b.run_atom[k]; c < b.run_end[k]; c++) {
      const double sigma = b.radius_i[c] + b.radius_j[c];
      if (Sawtooth::overlaps(b.rsq[c], sigma, overlap_sq))
        overlap_stop(who, atom->tag[i], partner_tag[b.j[c]], std::sqrt(b.rsq[c]), sigma);
      if (Sawtooth::too_fast(b.dx[c], b.dy[c], b.rsq[c], b.dvx[c], b.dvy[c], sigma, step_sq)) {
        const double vdot = b.dvx[c] * b.dx[c] + b.dvy[c] * b.dy[c];
        step_stop(who, atom->tag[i], partner_tag[b.j[c]], vdot / std::sqrt(b.rsq[c]), sigma);
      }
    }
}

// Each run's forces summed into its atom i after its partners, as a pair-by-pair loop adds them.
template <int EVFLAG, int NEWTON, bool TANGENTIAL> void PairGranLJ::scatter(int runs)
{
  using Triple = double[3];
  Triple *f = (Triple *) atom->f[0];
  Triple *torque = (Triple *) atom->torque[0];
  const int nlocal = atom->nlocal;
  const int *cj = batch.j.data(), *run_atom = batch.run_atom.data();
  const int *run_end = batch.run_end.data();
  const double *fx = batch.fx.data(), *fy = batch.fy.data();
  const double *torque_i = batch.torque_i.data(), *torque_j = batch.torque_j.data();
  int c = 0;
  for (int k = 0; k < runs; k++) {
    const int i = run_atom[k];
    double fxi = 0.0, fyi = 0.0, tzi = 0.0;
    for (const int end = run_end[k]; c < end; c++) {
      const int j = cj[c];
      fxi += fx[c];
      fyi += fy[c];
      if (TANGENTIAL) tzi += torque_i[c];
      if (NEWTON || j < nlocal) {
        f[j][0] -= fx[c];
        f[j][1] -= fy[c];
        if (TANGENTIAL) torque[j][2] += torque_j[c];
      }
      if (EVFLAG) {
        const double sigma = batch.radius_i[c] + batch.radius_j[c];
        const double eps = one_law ? common_law.eps : batch.eps[c];
        const double evdwl = eflag_either ? Sawtooth::lj_energy(sigma * sigma, batch.rsq[c], eps)
                                          : 0.0;
        ev_tally_xyz(i, j, nlocal, NEWTON, evdwl, 0.0, fx[c], fy[c], 0.0, batch.dx[c], batch.dy[c],
                     0.0);
      }
    }
    f[i][0] += fxi;
    f[i][1] += fyi;
    if (TANGENTIAL) torque[i][2] += tzi;
  }
}

template <bool DAMPING, bool TANGENTIAL, bool CONTACT_ARMS> void PairGranLJ::select_kernels()
{
  kernel[0][0] = &PairGranLJ::eval<0, 0, DAMPING, TANGENTIAL, CONTACT_ARMS>;
  kernel[0][1] = &PairGranLJ::eval<0, 1, DAMPING, TANGENTIAL, CONTACT_ARMS>;
  kernel[1][0] = &PairGranLJ::eval<1, 0, DAMPING, TANGENTIAL, CONTACT_ARMS>;
  kernel[1][1] = &PairGranLJ::eval<1, 1, DAMPING, TANGENTIAL, CONTACT_ARMS>;
}

void PairGranLJ::overlap_stop(const char *who, tagint a, tagint b, double r, double sigma) const
{
  Sawtooth::stop_one(
      error, FLERR,
      fmt::format(
          "[overlap_limit] {}: atoms {} and {} at distance {:.6g} = {:.4g} sigma_ij (sigma_ij = "
          "{:.6g}) on step {}: "
          "closer than overlap_limit {} sigma_ij; the time step is too large for this impact, or "
          "the state is corrupt (NaN)",
          who, a, b, r, r / sigma, sigma, update->ntimestep, overlap_limit));
}

void PairGranLJ::step_stop(const char *who, tagint a, tagint b, double vn, double sigma) const
{
  Sawtooth::stop_one(
      error, FLERR,
      fmt::format(
          "[step_limit] {}: atoms {} and {} approach or separate at normal speed {:.6g} on step "
          "{}: one step "
          "(dt = {}) moves them by {:.3g} sigma_ij, more than step_limit {}; the contact is not "
          "resolved and its restitution would be wrong: reduce dt",
          who, a, b, std::fabs(vn), update->ntimestep, update->dt,
          std::fabs(vn) * update->dt / sigma, step_limit));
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
  if (domain->dimension != 2)
    error->all(FLERR, "{} is for 2D granular layers: use 'dimension 2' (and fix enforce2d)", STYLE);
  // per-atom attributes, not Atom::sphere_flag (gone after 2021): works on every LAMMPS version
  if (!(atom->radius_flag && atom->rmass_flag && atom->omega_flag && atom->torque_flag))
    error->all(FLERR, "{} needs per-atom radius, rmass, omega and torque: use 'atom_style sphere'",
               STYLE);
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

  // the kernel carries only the terms some type pair needs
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
  if (damping && tangential && contact_arms)
    select_kernels<true, true, true>();
  else if (damping && tangential)
    select_kernels<true, true, false>();
  else if (damping)
    select_kernels<true, false, true>();
  else if (tangential && contact_arms)
    select_kernels<false, true, true>();
  else if (tangential)
    select_kernels<false, true, false>();
  else
    select_kernels<false, false, true>();

  if (comm->me == 0)
    utils::logmesg(lmp, "{} kernel: LJ repulsion{}{}{}\n", STYLE,
                   damping ? " + normal damping" : " (no normal damping)",
                   tangential ? " + tangential friction and torque"
                              : " (no tangential force, no torque)",
                   tangential ? (contact_arms ? ", contact-point arms" : ", radius arms") : "");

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

  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  const ContactState state{x[i][0] - x[j][0], x[i][1] - x[j][1], rsq,
                           v[i][0] - v[j][0], v[i][1] - v[j][1], omega[i][2],
                           omega[j][2],       radius[i],         radius[j]};
  const ContactCoeffs coeffs{eps[itype][jtype], gamma_n[itype][jtype], gamma_s[itype][jtype],
                             mu[itype][jtype]};
  // the general kernel: single() is for analysis, not speed
  const ContactForce c = contact_arms ? Sawtooth::contact_force<true, true, true>(state, coeffs)
                                      : Sawtooth::contact_force<true, true, false>(state, coeffs);
  fforce = c.f_normal / std::sqrt(rsq);
  svector[0] = c.f_normal;
  svector[1] = c.f_tangential;
  svector[2] = c.slip;
  svector[3] = c.torque_i;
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
