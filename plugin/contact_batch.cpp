// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* The contact engine (contact_batch.h): batches, the law's vectorised loop with its limit checks,
   the limit stops, and the pair style's passes over a half neighbour list (2D batched, 3D pair
   by pair). */

#include "contact_batch.h"

#include "style_args.h"

#include "atom.h"
#include "error.h"
#include "force.h"
#include "update.h"

#include "fmt/format.h"

#include <cmath>
#include <limits>
#include <string>

using namespace LAMMPS_NS;

namespace Sawtooth {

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

ContactLimits contact_limits(double overlap_limit, double step_limit, double dt)
{
  ContactLimits limits;
  limits.overlap_limit = overlap_limit;
  limits.step_limit = step_limit;
  limits.dt = dt;
  limits.overlap_sq = overlap_limit * overlap_limit;
  // |v_n| dt > step_limit sigma  <=>  (v_ij . r_ij)^2 > step_limit^2 sigma^2 r^2 / dt^2
  limits.step_sq = step_limit > 0.0 ? step_limit * step_limit / (dt * dt)
                                    : std::numeric_limits<double>::infinity();
  return limits;
}

// contact(c, coeffs) for each of the first `contacts` of a batch: with *law for all, or with the
// contact's own coefficients (law nullptr). The batch's arrays are distinct; saying so lets GCC
// vectorise (too many to check at run time). Inlined into each instruction-set version.
template <class Contact>
static inline __attribute__((always_inline)) void
each_contact(int contacts, const ContactCoeffs *law, const double *eps, const double *gamma_n,
             const double *gamma_s, const double *mu, const Contact &contact)
{
  if (law) {
    const ContactCoeffs coeffs = *law;
#pragma GCC ivdep
    for (int c = 0; c < contacts; c++) contact(c, coeffs);
  } else {
#pragma GCC ivdep
    for (int c = 0; c < contacts; c++)
      contact(c, ContactCoeffs{eps[c], gamma_n[c], gamma_s[c], mu[c]});
  }
}

// The law's variants ListContacts::select picks, for a batch type: fix base/contact and fix
// wall/cell evaluate with the full law (zero coefficients give the same forces as the variants
// without their terms), with either arms.
#define SAWTOOTH_LAW_VARIANTS(BATCH)                                            \
  template bool BATCH::evaluate<true, true, true>(int, const ContactCoeffs *,   \
                                                  const ContactLimits &);       \
  template bool BATCH::evaluate<true, true, false>(int, const ContactCoeffs *,  \
                                                   const ContactLimits &);      \
  template bool BATCH::evaluate<true, false, true>(int, const ContactCoeffs *,  \
                                                   const ContactLimits &);      \
  template bool BATCH::evaluate<false, true, true>(int, const ContactCoeffs *,  \
                                                   const ContactLimits &);      \
  template bool BATCH::evaluate<false, true, false>(int, const ContactCoeffs *, \
                                                    const ContactLimits &);     \
  template bool BATCH::evaluate<false, false, true>(int, const ContactCoeffs *, \
                                                    const ContactLimits &);

void ContactBatch::reserve(int contacts)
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

// The loop the time goes into.
template <bool DAMPING, bool TANGENTIAL, bool CONTACT_ARMS>
SAWTOOTH_HOT bool ContactBatch::evaluate(int contacts, const ContactCoeffs *law,
                                         const ContactLimits &limits)
{
  const double overlap_sq = limits.overlap_sq, step_sq = limits.step_sq;
  const double *dx = this->dx.data(), *dy = this->dy.data(), *rsq = this->rsq.data();
  const double *dvx = this->dvx.data(), *dvy = this->dvy.data();
  const double *omega_i = this->omega_i.data(), *omega_j = this->omega_j.data();
  const double *radius_i = this->radius_i.data(), *radius_j = this->radius_j.data();
  const double *eps = this->eps.data(), *gamma_n = this->gamma_n.data();
  const double *gamma_s = this->gamma_s.data(), *mu = this->mu.data();
  double *fx = this->fx.data(), *fy = this->fy.data(), *torque_i = this->torque_i.data();
  double *torque_j = this->torque_j.data();
  int broken = 0;
  const auto contact = [&](int c, const ContactCoeffs &coeffs) {
    const ContactState state{dx[c],      dy[c],      rsq[c],      dvx[c],     dvy[c],
                             omega_i[c], omega_j[c], radius_i[c], radius_j[c]};
    const ContactForce f = contact_force<DAMPING, TANGENTIAL, CONTACT_ARMS>(state, coeffs);
    fx[c] = f.fx;
    fy[c] = f.fy;
    torque_i[c] = f.torque_i;
    torque_j[c] = f.torque_j;
    const double sigma = radius_i[c] + radius_j[c];
    broken |= overlaps(rsq[c], sigma, overlap_sq) |
        too_fast(dx[c], dy[c], rsq[c], dvx[c], dvy[c], sigma, step_sq);
  };
  each_contact(contacts, law, eps, gamma_n, gamma_s, mu, contact);
  return broken != 0;
}

SAWTOOTH_LAW_VARIANTS(ContactBatch)

void ContactBatch3::reserve(int contacts)
{
  capacity = contacts;
  i.resize(contacts);
  j.resize(contacts);
  run_atom.resize(contacts);
  run_end.resize(contacts);
  for (std::vector<double> *a :
       {&dx,  &dy,  &dz,  &rsq,      &dvx,      &dvy, &dvz,     &wix,     &wiy, &wiz,
        &wjx, &wjy, &wjz, &radius_i, &radius_j, &eps, &gamma_n, &gamma_s, &mu,  &fx,
        &fy,  &fz,  &tix, &tiy,      &tiz,      &tjx, &tjy,     &tjz})
    a->resize(contacts);
}

// The loop of the walls' and the rods' contacts.
template <bool DAMPING, bool TANGENTIAL, bool CONTACT_ARMS>
SAWTOOTH_HOT __attribute__((flatten)) bool
ContactBatch3::evaluate(int contacts, const ContactCoeffs *law, const ContactLimits &limits)
{
  const double overlap_sq = limits.overlap_sq, step_sq = limits.step_sq;
  const double *dx = this->dx.data(), *dy = this->dy.data(), *dz = this->dz.data();
  const double *rsq = this->rsq.data(), *dvx = this->dvx.data(), *dvy = this->dvy.data();
  const double *dvz = this->dvz.data(), *wix = this->wix.data(), *wiy = this->wiy.data();
  const double *wiz = this->wiz.data(), *wjx = this->wjx.data(), *wjy = this->wjy.data();
  const double *wjz = this->wjz.data();
  const double *radius_i = this->radius_i.data(), *radius_j = this->radius_j.data();
  const double *eps = this->eps.data(), *gamma_n = this->gamma_n.data();
  const double *gamma_s = this->gamma_s.data(), *mu = this->mu.data();
  double *fx = this->fx.data(), *fy = this->fy.data(), *fz = this->fz.data();
  double *tix = this->tix.data(), *tiy = this->tiy.data(), *tiz = this->tiz.data();
  double *tjx = this->tjx.data(), *tjy = this->tjy.data(), *tjz = this->tjz.data();
  int broken = 0;
  const auto contact = [&](int c, const ContactCoeffs &coeffs) {
    const ContactState3 state{dx[c],  dy[c],  dz[c],  rsq[c],      dvx[c],
                              dvy[c], dvz[c], wix[c], wiy[c],      wiz[c],
                              wjx[c], wjy[c], wjz[c], radius_i[c], radius_j[c]};
    const ContactForce3 f = contact_force_3d<DAMPING, TANGENTIAL, CONTACT_ARMS>(state, coeffs);
    fx[c] = f.fx;
    fy[c] = f.fy;
    fz[c] = f.fz;
    tix[c] = f.tix;
    tiy[c] = f.tiy;
    tiz[c] = f.tiz;
    tjx[c] = f.tjx;
    tjy[c] = f.tjy;
    tjz[c] = f.tjz;
    const double sigma = radius_i[c] + radius_j[c];
    const double vdot = dvx[c] * dx[c] + dvy[c] * dy[c] + dvz[c] * dz[c];
    broken |= overlaps(rsq[c], sigma, overlap_sq) | too_fast_vdot(vdot, rsq[c], sigma, step_sq) |
        !(vdot - vdot == 0.0);
  };
  each_contact(contacts, law, eps, gamma_n, gamma_s, mu, contact);
  return broken != 0;
}

SAWTOOTH_LAW_VARIANTS(ContactBatch3)
#undef SAWTOOTH_LAW_VARIANTS

int ContactBatch3::first_broken(int contacts, const ContactLimits &limits) const
{
  for (int c = 0; c < contacts; c++) {
    const double vdot = dvx[c] * dx[c] + dvy[c] * dy[c] + dvz[c] * dz[c];
    if (contact_breaks_3d(rsq[c], vdot, radius_i[c] + radius_j[c], limits)) return c;
  }
  return -1;
}

[[noreturn]] static void overlap_stop(Error *error, const char *who, tagint a, tagint b, double r,
                                      double sigma, const ContactLimits &limits, bigint step)
{
  stop_one(error, FLERR,
           fmt::format("[overlap_limit] {}: atoms {} and {} at distance {:.6g} = {:.4g} sigma_ij "
                       "(sigma_ij = {:.6g}) on step {}: closer than overlap_limit {} sigma_ij; the "
                       "time step is too large for this impact",
                       who, a, b, r, r / sigma, sigma, step, limits.overlap_limit));
}

[[noreturn]] static void step_stop(Error *error, const char *who, tagint a, tagint b, double vn,
                                   double sigma, const ContactLimits &limits, bigint step)
{
  stop_one(error, FLERR,
           fmt::format("[step_limit] {}: atoms {} and {} approach or separate at normal speed "
                       "{:.6g} on step {}: one step (dt = {}) moves them by {:.3g} sigma_ij, more "
                       "than step_limit {}; the contact is not resolved and its restitution would "
                       "be wrong: reduce dt",
                       who, a, b, std::fabs(vn), step, limits.dt, std::fabs(vn) * limits.dt / sigma,
                       limits.step_limit));
}

// A state that is not finite breaks the limits too (a NaN distance is no distance): it is named
// for what it is, before any limit.
[[noreturn]] static void non_finite_stop(Error *error, const char *who, tagint a, tagint b,
                                         double rsq, const std::string &dv, bigint step)
{
  stop_one(error, FLERR,
           fmt::format("[non_finite] {}: atoms {} and {} on step {}: squared distance {}, "
                       "relative velocity ({}): the state is not finite (the run is unstable)",
                       who, a, b, step, rsq, dv));
}

void contact_stop_3d(Error *error, const char *who, tagint a, tagint b, double rsq, double vdot,
                     double dvx, double dvy, double dvz, double sigma, const ContactLimits &limits,
                     bigint step)
{
  if (!std::isfinite(rsq) || !std::isfinite(vdot))
    non_finite_stop(error, who, a, b, rsq, fmt::format("{}, {}, {}", dvx, dvy, dvz), step);
  if (overlaps(rsq, sigma, limits.overlap_sq))
    overlap_stop(error, who, a, b, std::sqrt(rsq), sigma, limits, step);
  step_stop(error, who, a, b, vdot / std::sqrt(rsq), sigma, limits, step);
}

void ContactBatch::limit_stop(Error *error, const char *who, int runs, const ContactLimits &limits,
                              const tagint *tag, const tagint *partner_tag, bigint step) const
{
  int c = 0;
  for (int k = 0; k < runs; k++)
    for (const int i = run_atom[k]; c < run_end[k]; c++)
      if (!std::isfinite(rsq[c]) || !std::isfinite(dvx[c]) || !std::isfinite(dvy[c]))
        non_finite_stop(error, who, tag[i], partner_tag[j[c]], rsq[c],
                        fmt::format("{}, {}", dvx[c], dvy[c]), step);
  c = 0;
  for (int k = 0; k < runs; k++)
    for (const int i = run_atom[k]; c < run_end[k]; c++) {
      const double sigma = radius_i[c] + radius_j[c];
      if (overlaps(rsq[c], sigma, limits.overlap_sq))
        overlap_stop(error, who, tag[i], partner_tag[j[c]], std::sqrt(rsq[c]), sigma, limits, step);
      if (too_fast(dx[c], dy[c], rsq[c], dvx[c], dvy[c], sigma, limits.step_sq)) {
        const double vdot = dvx[c] * dx[c] + dvy[c] * dy[c];
        step_stop(error, who, tag[i], partner_tag[j[c]], vdot / std::sqrt(rsq[c]), sigma, limits,
                  step);
      }
    }
}

/* ---------------------------------------------------------------------- */

ListContacts::ListContacts(LAMMPS *lmp, const char *who) : Pointers(lmp), who(who)
{
  select<true, true, true>();
}

void ListContacts::select(const LawVariant &v)
{
  if (v.damping && v.tangential && v.contact_arms)
    select<true, true, true>();
  else if (v.damping && v.tangential)
    select<true, true, false>();
  else if (v.damping)
    select<true, false, true>();
  else if (v.tangential && v.contact_arms)
    select<false, true, true>();
  else if (v.tangential)
    select<false, true, false>();
  else
    select<false, false, true>();
}

template <bool DAMPING, bool TANGENTIAL, bool CONTACT_ARMS> void ListContacts::select()
{
  pass[0][0] = &ListContacts::run<0, 0, DAMPING, TANGENTIAL, CONTACT_ARMS>;
  pass[0][1] = &ListContacts::run<0, 1, DAMPING, TANGENTIAL, CONTACT_ARMS>;
  pass[1][0] = &ListContacts::run<1, 0, DAMPING, TANGENTIAL, CONTACT_ARMS>;
  pass[1][1] = &ListContacts::run<1, 1, DAMPING, TANGENTIAL, CONTACT_ARMS>;
  pass_3d[0][0] = &ListContacts::run_3d<0, 0, DAMPING, TANGENTIAL, CONTACT_ARMS>;
  pass_3d[0][1] = &ListContacts::run_3d<0, 1, DAMPING, TANGENTIAL, CONTACT_ARMS>;
  pass_3d[1][0] = &ListContacts::run_3d<1, 0, DAMPING, TANGENTIAL, CONTACT_ARMS>;
  pass_3d[1][1] = &ListContacts::run_3d<1, 1, DAMPING, TANGENTIAL, CONTACT_ARMS>;
}

void ListContacts::compute(const HalfList &pairs, const ContactLaws &coefficients,
                           const ContactLimits &checks, const ContactTally *tallies, bool spheres)
{
  list = pairs;
  laws = coefficients;
  limits = checks;
  tally = tallies;
  const Pass(&passes)[2][2] = spheres ? pass_3d : pass;
  (this->*passes[tally ? 1 : 0][force->newton_pair ? 1 : 0])();
}

// The 3D pass: each atom's partners inside their cutoff into a batch (branch-free, as in 2D);
// each batch's velocities, spins and coefficients gathered, the law and its limits evaluated in
// one vectorised loop (the first contact to break a limit, in list order, stops the run), and
// the forces and torques added as a pair-by-pair loop adds them.
template <int EVFLAG, int NEWTON, bool DAMPING, bool TANGENTIAL, bool CONTACT_ARMS>
void ListContacts::run_3d()
{
  using Triple = double[3];
  const Triple *x = (const Triple *) atom->x[0];
  const double *radius = atom->radius;
  ContactBatch3 &b = batch3;
  if (b.capacity == 0) b.reserve(BATCH_CONTACTS);
  int m = 0, runs = 0;
  for (int ii = 0; ii < list.inum; ii++) {
    const int i = list.ilist[ii];
    const int *jlist = list.firstneigh[i];
    const int jnum = list.numneigh[i];
    if (m + jnum > b.capacity) {
      flush_3d<EVFLAG, NEWTON, DAMPING, TANGENTIAL, CONTACT_ARMS>(m, runs);
      m = runs = 0;
      if (jnum > b.capacity) b.reserve(jnum);
    }
    const double xi = x[i][0], yi = x[i][1], zi = x[i][2], radi = radius[i];
    int *cj = b.j.data();
    double *cdx = b.dx.data(), *cdy = b.dy.data(), *cdz = b.dz.data(), *crsq = b.rsq.data();
    double *cradius = b.radius_j.data();
    const int first = m;
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double dx = xi - x[j][0], dy = yi - x[j][1], dz = zi - x[j][2];
      const double rsq = dx * dx + dy * dy + dz * dz;
      const double radj = radius[j];
      const double sigma = radi + radj;
      cj[m] = j;
      cradius[m] = radj;
      cdx[m] = dx;
      cdy[m] = dy;
      cdz[m] = dz;
      crsq[m] = rsq;
      // written as 'not outside' so that a NaN distance is kept, and the limits stop it
      m += !(rsq >= CUTOFF_SQ_FACTOR * (sigma * sigma));
    }
    if (m > first) {
      b.run_atom[runs] = i;
      b.run_end[runs] = m;
      runs++;
    }
  }
  flush_3d<EVFLAG, NEWTON, DAMPING, TANGENTIAL, CONTACT_ARMS>(m, runs);
}

template <int EVFLAG, int NEWTON, bool DAMPING, bool TANGENTIAL, bool CONTACT_ARMS>
__attribute__((noinline)) void ListContacts::flush_3d(int contacts, int runs)
{
  if (contacts == 0) return;
  using Triple = double[3];
  const Triple *v = (const Triple *) atom->v[0];
  const Triple *omega = (const Triple *) atom->omega[0];
  Triple *f = (Triple *) atom->f[0];
  Triple *torque = (Triple *) atom->torque[0];
  const double *radius = atom->radius;
  const int *type = atom->type;
  const int nlocal = atom->nlocal;
  ContactBatch3 &b = batch3;
  int c = 0;
  for (int k = 0; k < runs; k++) {
    const int i = b.run_atom[k];
    const ContactCoeffs *coeffs_i = laws.one ? nullptr : &laws.table[type[i] * laws.stride];
    for (const int end = b.run_end[k]; c < end; c++) {
      const int j = b.j[c];
      b.i[c] = i;
      b.dvx[c] = v[i][0] - v[j][0];
      b.dvy[c] = v[i][1] - v[j][1];
      b.dvz[c] = v[i][2] - v[j][2];
      b.wix[c] = TANGENTIAL ? omega[i][0] : 0.0;
      b.wiy[c] = TANGENTIAL ? omega[i][1] : 0.0;
      b.wiz[c] = TANGENTIAL ? omega[i][2] : 0.0;
      b.wjx[c] = TANGENTIAL ? omega[j][0] : 0.0;
      b.wjy[c] = TANGENTIAL ? omega[j][1] : 0.0;
      b.wjz[c] = TANGENTIAL ? omega[j][2] : 0.0;
      b.radius_i[c] = radius[i];
      if (!laws.one) {
        const ContactCoeffs &coeffs = coeffs_i[type[j]];
        b.eps[c] = coeffs.eps;
        b.gamma_n[c] = coeffs.gamma_n;
        b.gamma_s[c] = coeffs.gamma_s;
        b.mu[c] = coeffs.mu;
      }
    }
  }
  if (b.evaluate<DAMPING, TANGENTIAL, CONTACT_ARMS>(contacts, laws.one, limits)) {
    const int k = b.first_broken(contacts, limits);
    const int at = k < 0 ? 0 : k;
    const double vdot = b.dvx[at] * b.dx[at] + b.dvy[at] * b.dy[at] + b.dvz[at] * b.dz[at];
    contact_stop_3d(error, who, atom->tag[b.i[at]], atom->tag[b.j[at]], b.rsq[at], vdot, b.dvx[at],
                    b.dvy[at], b.dvz[at], b.radius_i[at] + b.radius_j[at], limits,
                    update->ntimestep);
  }
  c = 0;
  for (int k = 0; k < runs; k++) {
    const int i = b.run_atom[k];
    double fxi = 0.0, fyi = 0.0, fzi = 0.0, txi = 0.0, tyi = 0.0, tzi = 0.0;
    for (const int end = b.run_end[k]; c < end; c++) {
      const int j = b.j[c];
      fxi += b.fx[c];
      fyi += b.fy[c];
      fzi += b.fz[c];
      if (TANGENTIAL) {
        txi += b.tix[c];
        tyi += b.tiy[c];
        tzi += b.tiz[c];
      }
      if (NEWTON || j < nlocal) {
        f[j][0] -= b.fx[c];
        f[j][1] -= b.fy[c];
        f[j][2] -= b.fz[c];
        if (TANGENTIAL) {
          torque[j][0] += b.tjx[c];
          torque[j][1] += b.tjy[c];
          torque[j][2] += b.tjz[c];
        }
      }
      if (EVFLAG) {
        const double sigma = b.radius_i[c] + b.radius_j[c];
        const double eps = laws.one ? laws.one->eps : b.eps[c];
        const double evdwl = tally->energy ? lj_energy(sigma * sigma, b.rsq[c], eps) : 0.0;
        tally->add(tally->owner, i, j, nlocal, NEWTON, evdwl, b.fx[c], b.fy[c], b.fz[c], b.dx[c],
                   b.dy[c], b.dz[c]);
      }
    }
    f[i][0] += fxi;
    f[i][1] += fyi;
    f[i][2] += fzi;
    if (TANGENTIAL) {
      torque[i][0] += txi;
      torque[i][1] += tyi;
      torque[i][2] += tzi;
    }
  }
}

// The first pass, over the list: each atom's partners inside their cutoff, into the batch as
// indices only (the gather computes their distances again: one store per listed pair instead of
// five made this pass, about half the listed pairs being no contact, the slowest of the four).
template <int EVFLAG, int NEWTON, bool DAMPING, bool TANGENTIAL, bool CONTACT_ARMS>
void ListContacts::run()
{
  // per-atom arrays are contiguous: index them as flat triples, saving a pointer load per use
  using Triple = double[3];
  const Triple *x = (const Triple *) atom->x[0];
  const double *radius = atom->radius;
  const int inum = list.inum;
  const int *ilist = list.ilist;
  const int *numneigh = list.numneigh;
  int *const *firstneigh = list.firstneigh;

  if (batch.capacity == 0) batch.reserve(BATCH_CONTACTS);
  int *cj = batch.j.data(), *run_atom = batch.run_atom.data(), *run_end = batch.run_end.data();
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

// Not inlined into the first pass: there it takes registers the list loop needs (callgrind:
// 1.5 % more instructions in the pair style's forces).
template <int EVFLAG, int NEWTON, bool DAMPING, bool TANGENTIAL, bool CONTACT_ARMS>
__attribute__((noinline)) void ListContacts::flush(int contacts, int runs)
{
  if (contacts == 0) return;
  gather<TANGENTIAL>(runs);
  if (batch.evaluate<DAMPING, TANGENTIAL, CONTACT_ARMS>(contacts, laws.one, limits))
    batch.limit_stop(error, who, runs, limits, atom->tag, atom->tag, update->ntimestep);
  scatter<EVFLAG, NEWTON, TANGENTIAL>(runs);
}

// Distances, velocities, spins and radii for each selected contact (the distances by the first
// pass's IEEE operations), and its coefficients unless every type pair has the same.
template <bool TANGENTIAL> void ListContacts::gather(int runs)
{
  using Triple = double[3];
  const Triple *v = (const Triple *) atom->v[0];
  const Triple *omega = (const Triple *) atom->omega[0];
  const double *radius = atom->radius;
  const int *type = atom->type;
  const int stride = laws.stride;
  const bool one_law = laws.one != nullptr;
  const int *cj = batch.j.data(), *run_atom = batch.run_atom.data();
  const int *run_end = batch.run_end.data();
  double *dvx = batch.dvx.data(), *dvy = batch.dvy.data();
  double *omega_i = batch.omega_i.data(), *omega_j = batch.omega_j.data();
  double *radius_i = batch.radius_i.data();
  double *eps = batch.eps.data(), *gamma_n = batch.gamma_n.data();
  double *gamma_s = batch.gamma_s.data(), *mu = batch.mu.data();
  const Triple *x = (const Triple *) atom->x[0];
  double *cdx = batch.dx.data(), *cdy = batch.dy.data(), *crsq = batch.rsq.data();
  double *radius_j = batch.radius_j.data();
  int c = 0;
  for (int k = 0; k < runs; k++) {
    const int i = run_atom[k];
    const ContactCoeffs *coeffs_i = &laws.table[type[i] * stride];
    const double vxi = v[i][0], vyi = v[i][1], radi = radius[i];
    const double xi = x[i][0], yi = x[i][1];
    const double omegai = TANGENTIAL ? omega[i][2] : 0.0;
    for (const int end = run_end[k]; c < end; c++) {
      const int j = cj[c];
      const double dx = xi - x[j][0];
      const double dy = yi - x[j][1];
      cdx[c] = dx;
      cdy[c] = dy;
      crsq[c] = dx * dx + dy * dy;
      radius_j[c] = radius[j];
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

// Each run's forces summed into its atom i after its partners, as a pair-by-pair loop adds them.
template <int EVFLAG, int NEWTON, bool TANGENTIAL> void ListContacts::scatter(int runs)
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
        const double eps = laws.one ? laws.one->eps : batch.eps[c];
        const double evdwl = tally->energy ? lj_energy(sigma * sigma, batch.rsq[c], eps) : 0.0;
        tally->add(tally->owner, i, j, nlocal, NEWTON, evdwl, fx[c], fy[c], 0.0, batch.dx[c],
                   batch.dy[c], 0.0);
      }
    }
    f[i][0] += fxi;
    f[i][1] += fyi;
    if (TANGENTIAL) torque[i][2] += tzi;
  }
}

}    // namespace Sawtooth
