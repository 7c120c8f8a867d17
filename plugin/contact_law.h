// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* The grain contact law of Levanon & Rapaport (2001) as a pure function: LJ repulsion cut at
   2^(1/6) sigma_ij, normal viscous damping, Coulomb-capped viscous tangential force with rotation,
   for disks in the xy plane and for spheres in 3D. Shared by the pair style's inner loops and its
   single(); see docs/model.md for every sign. */

#ifndef SAWTOOTH_CONTACT_LAW_H
#define SAWTOOTH_CONTACT_LAW_H

#include <cmath>

namespace Sawtooth {

// 2^(1/3): the squared cutoff is 2^(1/3) sigma_ij^2.
constexpr double CUTOFF_SQ_FACTOR = 1.2599210498948732;

struct ContactCoeffs {
  double eps;        // LJ energy
  double gamma_n;    // normal damping, absolute (force per unit normal speed)
  double gamma_s;    // tangential damping, absolute
  double mu;         // Coulomb cap on |f_s| / |f_normal|
};

// Relative geometry and kinematics of one pair, i minus j, in the xy plane.
struct ContactState {
  double dx, dy, rsq;           // r_ij = r_i - r_j and its square
  double dvx, dvy;              // v_ij = v_i - v_j
  double omega_i, omega_j;      // angular velocities about z, counter-clockwise positive
  double radius_i, radius_j;    // sigma_i/2, sigma_j/2
};

struct ContactForce {
  double fx, fy;          // force on i (on j: the opposite)
  double torque_i;        // z torque on i
  double torque_j;        // z torque on j
  double f_normal;        // f_r + f_n along n, positive = repulsive
  double f_tangential;    // F along s = z x n
  double slip;            // v_s
};

// LJ repulsion magnitude along n: (48 eps / r) [(sigma/r)^12 - (sigma/r)^6 / 2].
inline double lj_force(double sigma_sq, double rinv, double eps)
{
  const double sr2 = sigma_sq * rinv * rinv;
  const double sr6 = sr2 * sr2 * sr2;
  return 24.0 * eps * sr6 * (2.0 * sr6 - 1.0) * rinv;
}

// LJ energy shifted to zero at the cutoff: 4 eps [(sigma/r)^12 - (sigma/r)^6] + eps.
inline double lj_energy(double sigma_sq, double rsq, double eps)
{
  const double sr6 = sigma_sq * sigma_sq * sigma_sq / (rsq * rsq * rsq);
  return 4.0 * eps * sr6 * (sr6 - 1.0) + eps;
}

// The lever arms of a contact from the two centres: the radii, or (CONTACT_ARMS) the distance r
// split in proportion to them.
template <bool CONTACT_ARMS>
inline void lever_arms(double r, double radius_i, double radius_j, double sigma, double &arm_i,
                       double &arm_j)
{
  if (CONTACT_ARMS) {
    arm_i = r * radius_i / sigma;
    arm_j = r - arm_i;
  } else {
    arm_i = radius_i;
    arm_j = radius_j;
  }
}

// Tangential force F along s for slip v_s: -sign(v_s) min(mu |f_normal|, gamma_s |v_s|).
inline double capped_tangential(double slip, double f_normal, double gamma_s, double mu)
{
  const double viscous = gamma_s * std::fabs(slip);
  const double coulomb = mu * std::fabs(f_normal);
  const double magnitude = viscous < coulomb ? viscous : coulomb;
  // selects, not branches: the pair style's loop over a batch of contacts vectorises
  return slip > 0.0 ? -magnitude : (slip < 0.0 ? magnitude : 0.0);
}

// The full contact. Caller guarantees rsq < CUTOFF_SQ_FACTOR sigma_ij^2.
// DAMPING: gamma_n term present. TANGENTIAL: friction and torques present.
// CONTACT_ARMS: arms a_i = r sigma_i/(sigma_i+sigma_j) (exact angular momentum); otherwise the
// radii, as in Rapaport's program.
template <bool DAMPING, bool TANGENTIAL, bool CONTACT_ARMS>
inline ContactForce contact_force(const ContactState &s, const ContactCoeffs &c)
{
  ContactForce out{0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  const double sigma = s.radius_i + s.radius_j;
  const double r = std::sqrt(s.rsq);
  const double rinv = 1.0 / r;
  const double nx = s.dx * rinv, ny = s.dy * rinv;

  double f_normal = lj_force(sigma * sigma, rinv, c.eps);
  if (DAMPING) f_normal -= c.gamma_n * (s.dvx * nx + s.dvy * ny);
  out.f_normal = f_normal;
  out.fx = f_normal * nx;
  out.fy = f_normal * ny;

  if (TANGENTIAL) {
    double arm_i, arm_j;
    lever_arms<CONTACT_ARMS>(r, s.radius_i, s.radius_j, sigma, arm_i, arm_j);
    // s = z x n = (-ny, nx); the physical slip has a minus before the rotation (docs/model.md).
    const double slip = -s.dvx * ny + s.dvy * nx - (arm_i * s.omega_i + arm_j * s.omega_j);
    const double ft = capped_tangential(slip, f_normal, c.gamma_s, c.mu);
    out.slip = slip;
    out.f_tangential = ft;
    out.fx -= ft * ny;
    out.fy += ft * nx;
    out.torque_i = -arm_i * ft;
    out.torque_j = -arm_j * ft;
  }
  return out;
}

// The same law for spheres in 3D (dimension 3): the relative geometry and kinematics of one
// pair, i minus j, with the angular velocities as 3-vectors.
struct ContactState3 {
  double dx, dy, dz, rsq;                 // r_ij = r_i - r_j and its square
  double dvx, dvy, dvz;                   // v_ij = v_i - v_j
  double wix, wiy, wiz, wjx, wjy, wjz;    // omega_i, omega_j
  double radius_i, radius_j;              // sigma_i/2, sigma_j/2
};

struct ContactForce3 {
  double fx, fy, fz;                      // force on i (on j: the opposite)
  double tix, tiy, tiz, tjx, tjy, tjz;    // torques on i and on j
  double f_normal;                        // f_r + f_n along n, positive = repulsive
  double f_tangential;                    // |f_t|
  double slip;                            // |v_t|
};

// The full contact in 3D. Caller guarantees rsq < CUTOFF_SQ_FACTOR sigma_ij^2. The slip is the
// relative velocity of the contact points, v_t = v_ij - (v_ij . n) n - (a_i omega_i + a_j omega_j)
// x n; f_t = -min(mu |f_normal|, gamma_s |v_t|) v_t / |v_t| (0 at v_t = 0); the torques are
// -a_i n x f_t on i and -a_j n x f_t on j. With omega along z and everything in the xy plane it
// is the 2D law (docs/model.md).
template <bool DAMPING, bool TANGENTIAL, bool CONTACT_ARMS>
inline ContactForce3 contact_force_3d(const ContactState3 &s, const ContactCoeffs &c)
{
  ContactForce3 out{0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  const double sigma = s.radius_i + s.radius_j;
  const double r = std::sqrt(s.rsq);
  const double rinv = 1.0 / r;
  const double nx = s.dx * rinv, ny = s.dy * rinv, nz = s.dz * rinv;
  const double vn = s.dvx * nx + s.dvy * ny + s.dvz * nz;

  double f_normal = lj_force(sigma * sigma, rinv, c.eps);
  if (DAMPING) f_normal -= c.gamma_n * vn;
  out.f_normal = f_normal;
  out.fx = f_normal * nx;
  out.fy = f_normal * ny;
  out.fz = f_normal * nz;

  if (TANGENTIAL) {
    double arm_i, arm_j;
    lever_arms<CONTACT_ARMS>(r, s.radius_i, s.radius_j, sigma, arm_i, arm_j);
    // w = a_i omega_i + a_j omega_j; v_t = v_ij - vn n - w x n
    const double wx = arm_i * s.wix + arm_j * s.wjx;
    const double wy = arm_i * s.wiy + arm_j * s.wjy;
    const double wz = arm_i * s.wiz + arm_j * s.wjz;
    const double vtx = s.dvx - vn * nx - (wy * nz - wz * ny);
    const double vty = s.dvy - vn * ny - (wz * nx - wx * nz);
    const double vtz = s.dvz - vn * nz - (wx * ny - wy * nx);
    const double slip = std::sqrt(vtx * vtx + vty * vty + vtz * vtz);
    // -min(mu |f_normal|, gamma_s |v_t|) along v_t / |v_t|
    const double ft = capped_tangential(slip, f_normal, c.gamma_s, c.mu);
    // f_t = scale v_t; ft is 0 where the slip is (a division by 1 then, so that a batch of
    // contacts divides in one vector operation)
    const double scale = ft / (slip > 0.0 ? slip : 1.0);
    const double ftx = scale * vtx, fty = scale * vty, ftz = scale * vtz;
    out.slip = slip;
    out.f_tangential = -ft;
    out.fx += ftx;
    out.fy += fty;
    out.fz += ftz;
    // n x f_t, then the arms
    const double cx = ny * ftz - nz * fty, cy = nz * ftx - nx * ftz, cz = nx * fty - ny * ftx;
    out.tix = -arm_i * cx;
    out.tiy = -arm_i * cy;
    out.tiz = -arm_i * cz;
    out.tjx = -arm_j * cx;
    out.tjy = -arm_j * cy;
    out.tjz = -arm_j * cz;
  }
  return out;
}

// The two limits of a contact: closer than overlap_limit sigma_ij (written as 'not at least' so
// that a NaN distance breaks it), and moved by more than step_limit sigma_ij in one step.
inline bool overlaps(double rsq, double sigma, double overlap_sq)
{
  return !(rsq >= overlap_sq * (sigma * sigma));
}

// the step limit from vdot = v_ij . r_ij, in 2D or 3D
inline bool too_fast_vdot(double vdot, double rsq, double sigma, double step_sq)
{
  return vdot * vdot > step_sq * (sigma * sigma) * rsq;
}

inline bool too_fast(double dx, double dy, double rsq, double dvx, double dvy, double sigma,
                     double step_sq)
{
  return too_fast_vdot(dvx * dx + dvy * dy, rsq, sigma, step_sq);
}

}    // namespace Sawtooth

#endif
