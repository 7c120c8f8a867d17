// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* The contact engine of pair gran/lj and fix base/contact: contacts gathered into flat arrays,
   the contact law (contact_law.h) and its two limits evaluated over them in one vectorised loop,
   and the stop that names the first contact to break a limit; plus the pair style's pass over a
   half neighbour list through the law variant chosen for the run. */

#ifndef SAWTOOTH_CONTACT_BATCH_H
#define SAWTOOTH_CONTACT_BATCH_H

#include "pointers.h"

#include "contact_law.h"

#include <vector>

namespace Sawtooth {

// Contacts per batch: its arrays (about 40 kB) stay in the near caches; 64 to 1024 run alike.
constexpr int BATCH_CONTACTS = 256;

// pair_style gran/lj's limits (in sigma_ij; 0: no check) at the time step dt, with the squares
// the contact checks take.
struct ContactLimits {
  double overlap_limit = 0.0, step_limit = 0.0, dt = 0.0;
  double overlap_sq = 0.0, step_sq = 0.0;
};
ContactLimits contact_limits(double overlap_limit, double step_limit, double dt);

// The contacts of one batch, one array per quantity, so that the contact law runs as a vectorised
// loop over them. A run is the contacts of one atom i, in the order its partners were listed.
struct ContactBatch {
  std::vector<int> j;
  std::vector<double> dx, dy, rsq, dvx, dvy, omega_i, omega_j, radius_i, radius_j;
  std::vector<double> eps, gamma_n, gamma_s, mu;
  std::vector<double> fx, fy, torque_i, torque_j;
  std::vector<int> run_atom, run_end;    // atom i of each run, and one past its last contact
  int capacity = 0;
  void reserve(int contacts);

  // The law over the first `contacts` (their coefficients per contact, or law for all); true if
  // a contact breaks a limit. Compiled for the variants of LawVariant.
  template <bool DAMPING, bool TANGENTIAL, bool CONTACT_ARMS>
  bool evaluate(int contacts, const ContactCoeffs *law, const ContactLimits &limits);

  // The stop for the first contact, in run order, that is not finite or else breaks a limit
  // (after evaluate said one does), naming who found it, atom i's tag[i] and its partner's
  // partner_tag[j].
  void limit_stop(LAMMPS_NS::Error *error, const char *who, int runs, const ContactLimits &limits,
                  const LAMMPS_NS::tagint *tag, const LAMMPS_NS::tagint *partner_tag,
                  LAMMPS_NS::bigint step) const;
};

// The contacts of one batch of spheres in 3D, as ContactBatch's of disks: the atom i of each
// contact, its partner's index j (the caller's), the relative state and the coefficients in, the
// forces and torques out.
struct ContactBatch3 {
  std::vector<int> i, j;
  std::vector<double> dx, dy, dz, rsq, dvx, dvy, dvz, wix, wiy, wiz, wjx, wjy, wjz;
  std::vector<double> radius_i, radius_j, eps, gamma_n, gamma_s, mu;
  std::vector<double> fx, fy, fz, tix, tiy, tiz, tjx, tjy, tjz;
  std::vector<int> run_atom, run_end;    // as ContactBatch's, where the caller sums per atom
  int capacity = 0;
  void reserve(int contacts);

  // The 3D law over the first `contacts` (their coefficients per contact, or law for all) in one
  // vectorised loop; true if a contact breaks a limit (first_broken finds it).
  template <bool DAMPING, bool TANGENTIAL, bool CONTACT_ARMS>
  bool evaluate(int contacts, const ContactCoeffs *law, const ContactLimits &limits);
  // The first contact, in order, that is not finite or breaks a limit (-1: none).
  int first_broken(int contacts, const ContactLimits &limits) const;
};

// Whether a 3D contact (r^2, v_ij . r_ij) is not finite or breaks a limit, and the stop that
// names it (the first broken, a state that is not finite first) and who found it: the pair
// style's 3D pass and fix base/contact's rods stop with it.
inline bool contact_breaks_3d(double rsq, double vdot, double sigma, const ContactLimits &limits)
{
  // written so that a NaN breaks it
  return !(rsq - rsq == 0.0 && vdot - vdot == 0.0) || overlaps(rsq, sigma, limits.overlap_sq) ||
      too_fast_vdot(vdot, rsq, sigma, limits.step_sq);
}
[[noreturn]] void contact_stop_3d(LAMMPS_NS::Error *error, const char *who, LAMMPS_NS::tagint a,
                                  LAMMPS_NS::tagint b, double rsq, double vdot, double dvx,
                                  double dvy, double dvz, double sigma, const ContactLimits &limits,
                                  LAMMPS_NS::bigint step);

// Which terms of the law run: chosen once per run from the coefficients of every type pair.
struct LawVariant {
  bool damping, tangential, contact_arms;
};

// The coefficients of type pair I J, table[I * stride + J], or nullptr for one: every pair's.
struct ContactLaws {
  const ContactCoeffs *table = nullptr;
  int stride = 0;
  const ContactCoeffs *one = nullptr;
};

// A half neighbour list, as LAMMPS's NeighList and Sawtooth::PairList give it.
struct HalfList {
  int inum;
  const int *ilist;
  const int *numneigh;
  int *const *firstneigh;
};

// Where each contact's energy and virial go: the pair style's tallies (owner is the style).
struct ContactTally {
  void (*add)(void *owner, int i, int j, int nlocal, int newton, double evdwl, double fx, double fy,
              double fz, double dx, double dy, double dz);
  void *owner;
  bool energy;    // evdwl computed (else 0)
};

// The contacts of a half neighbour list in four passes over batches, as in sawtooth-ref's design
// (written again here: plugin/ shares no code with it): select the listed pairs inside their
// cutoff (branch-free), gather what the law needs, evaluate the law and the limits in one loop,
// and scatter the forces into atom->f and atom->torque. Every contact does the IEEE operations
// of a pair-by-pair loop, and the scatter adds them in its order, so the forces are that loop's
// bit for bit.
// For spheres in 3D the same passes run over a batch of 3D contacts (ContactBatch3), with the
// 3D law of contact_law.h: the 2D passes are left as they are.
class ListContacts : protected LAMMPS_NS::Pointers {
 public:
  ListContacts(LAMMPS_NS::LAMMPS *lmp, const char *who);
  void select(const LawVariant &variant);
  // tally: nullptr on a step without energy or virial per contact; spheres: 3D (omega and
  // torque 3-vectors)
  void compute(const HalfList &list, const ContactLaws &laws, const ContactLimits &limits,
               const ContactTally *tally, bool spheres);

 private:
  const char *who;    // the style, named in its stops
  ContactBatch batch;
  HalfList list{0, nullptr, nullptr, nullptr};
  ContactLaws laws;
  ContactLimits limits;
  const ContactTally *tally = nullptr;

  using Pass = void (ListContacts::*)();
  Pass pass[2][2];       // [tally][newton]
  Pass pass_3d[2][2];    // the same in 3D
  template <bool DAMPING, bool TANGENTIAL, bool CONTACT_ARMS> void select();
  template <int EVFLAG, int NEWTON, bool DAMPING, bool TANGENTIAL, bool CONTACT_ARMS> void run();
  template <int EVFLAG, int NEWTON, bool DAMPING, bool TANGENTIAL, bool CONTACT_ARMS>
  void flush(int contacts, int runs);
  template <int EVFLAG, int NEWTON, bool DAMPING, bool TANGENTIAL, bool CONTACT_ARMS> void run_3d();
  template <int EVFLAG, int NEWTON, bool DAMPING, bool TANGENTIAL, bool CONTACT_ARMS>
  void flush_3d(int contacts, int runs);
  ContactBatch3 batch3;
  template <bool TANGENTIAL> void gather(int runs);
  template <int EVFLAG, int NEWTON, bool TANGENTIAL> void scatter(int runs);
};

}    // namespace Sawtooth

#endif
