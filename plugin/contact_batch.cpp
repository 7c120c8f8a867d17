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

// The variants ListContacts::select picks; fix base/contact evaluates with the full law (zero
// coefficients give the same forces as the variants without their terms), with either arms.
template bool ContactBatch::evaluate<true, true, true>(int, const ContactCoeffs *,
                                                       const ContactLimits &);
template bool ContactBatch::evaluate<true, true, false>(int, const ContactCoeffs *,
                                                        const ContactLimits &);
template bool ContactBatch::evaluate<true, false, true>(int, const ContactCoeffs *,
                                                        const ContactLimits &);
template bool ContactBatch::evaluate<false, true, true>(int, const ContactCoeffs *,
                                                        const ContactLimits &);
template bool ContactBatch::evaluate<false, true, false>(int, const ContactCoeffs *,
                                                         const ContactLimits &);
template bool ContactBatch::evaluate<false, false, true>(int, const ContactCoeffs *,
                                                         const ContactLimits &);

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

// The 3D pass, pair by pair: each contact inside its cutoff through the law, its limits checked
// as it is met (a state that is not finite first), its forces and torques added at once.
template <int EVFLAG, int NEWTON, bool DAMPING, bool TANGENTIAL, bool CONTACT_ARMS>
void ListContacts::run_3d()
{
  using Triple = double[3];
  const Triple *x = (const Triple *) atom->x[0];
  const Triple *v = (const Triple *) atom->v[0];
  const Triple *omega = (const Triple *) atom->omega[0];
  Triple *f = (Triple *) atom->f[0];
  Triple *torque = (Triple *) atom->torque[0];
  const double *radius = atom->radius;
  const int *type = atom->type;
  const tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  const double overlap_sq = limits.overlap_sq, step_sq = limits.step_sq;
  for (int ii = 0; ii < list.inum; ii++) {
    const int i = list.ilist[ii];
    const int *jlist = list.firstneigh[i];
    const int jnum = list.numneigh[i];
    const ContactCoeffs *coeffs_i = laws.one ? nullptr : &laws.table[type[i] * laws.stride];
    const double xi = x[i][0], yi = x[i][1], zi = x[i][2], radi = radius[i];
    double fxi = 0.0, fyi = 0.0, fzi = 0.0, txi = 0.0, tyi = 0.0, tzi = 0.0;
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double dx = xi - x[j][0], dy = yi - x[j][1], dz = zi - x[j][2];
      const double rsq = dx * dx + dy * dy + dz * dz;
      const double sigma = radi + radius[j];
      if (rsq >= CUTOFF_SQ_FACTOR * sigma * sigma) continue;
      const ContactState3 state{dx,
                                dy,
                                dz,
                                rsq,
                                v[i][0] - v[j][0],
                                v[i][1] - v[j][1],
                                v[i][2] - v[j][2],
                                TANGENTIAL ? omega[i][0] : 0.0,
                                TANGENTIAL ? omega[i][1] : 0.0,
                                TANGENTIAL ? omega[i][2] : 0.0,
                                TANGENTIAL ? omega[j][0] : 0.0,
                                TANGENTIAL ? omega[j][1] : 0.0,
                                TANGENTIAL ? omega[j][2] : 0.0,
                                radi,
                                radius[j]};
      const double vdot = state.dvx * dx + state.dvy * dy + state.dvz * dz;
      if (!std::isfinite(rsq) || !std::isfinite(vdot))
        non_finite_stop(error, who, tag[i], tag[j], rsq,
                        fmt::format("{}, {}, {}", state.dvx, state.dvy, state.dvz),
                        update->ntimestep);
      if (overlaps(rsq, sigma, overlap_sq))
        overlap_stop(error, who, tag[i], tag[j], std::sqrt(rsq), sigma, limits, update->ntimestep);
      if (too_fast_vdot(vdot, rsq, sigma, step_sq))
        step_stop(error, who, tag[i], tag[j], vdot / std::sqrt(rsq), sigma, limits,
                  update->ntimestep);
      const ContactCoeffs &coeffs = laws.one ? *laws.one : coeffs_i[type[j]];
      const ContactForce3 c = contact_force_3d<DAMPING, TANGENTIAL, CONTACT_ARMS>(state, coeffs);
      fxi += c.fx;
      fyi += c.fy;
      fzi += c.fz;
      if (TANGENTIAL) {
        txi += c.tix;
        tyi += c.tiy;
        tzi += c.tiz;
      }
      if (NEWTON || j < nlocal) {
        f[j][0] -= c.fx;
        f[j][1] -= c.fy;
        f[j][2] -= c.fz;
        if (TANGENTIAL) {
          torque[j][0] += c.tjx;
          torque[j][1] += c.tjy;
          torque[j][2] += c.tjz;
        }
      }
      if (EVFLAG) {
        const double evdwl = tally->energy ? lj_energy(sigma * sigma, rsq, coeffs.eps) : 0.0;
        tally->add(tally->owner, i, j, nlocal, NEWTON, evdwl, c.fx, c.fy, c.fz, dx, dy, dz);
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
