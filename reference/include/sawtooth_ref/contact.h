// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// The pair law of docs/model.md (LJ repulsion, normal damping, Coulomb-capped viscous tangential
// force) as pure functions, arguments in the order of docs/glossary.md.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "sawtooth_ref/params.h"

namespace sawtooth_ref {

struct ContactCoeffs {
  double eps = defaults::eps;
  double gammaN = defaults::gammaN;
  double gammaS = defaults::gammaS;
  double mu = defaults::mu;
};

// (2^(1/6))^2: pairs interact for r^2 < cutoffFactorSq * sigma_ij^2.
inline constexpr double cutoffFactorSq = 1.2599210498948731648; // cbrt(2)
inline double cutoffFactor()
{
  return std::sqrt(cutoffFactorSq);
}

// Which terms a run needs, fixed once per run so that absent terms cost nothing.
template <bool Damping, bool Tangential, ArmRule Arms> struct Variant {
  static constexpr bool damping = Damping;
  static constexpr bool tangential = Tangential;
  static constexpr ArmRule arms = Arms;
};

struct PairForce {
  Eigen::Vector2d onI = Eigen::Vector2d::Zero(); // the force on j is -onI
  double torqueI = 0.0;
  double torqueJ = 0.0;
};

// Magnitude of the LJ repulsion along n (positive = repulsive) for r < 2^(1/6) sigma, given
// sigma^2 and rInv = 1/r (the caller needs 1/r anyway; one division per pair).
inline double ljForce(double sigmaSq, double rInv, double eps)
{
  const double sr2 = sigmaSq * rInv * rInv;
  const double sr6 = sr2 * sr2 * sr2;
  return 48.0 * eps * rInv * sr6 * (sr6 - 0.5);
}

// Shifted LJ energy 4 eps [(s/r)^12 - (s/r)^6] + eps, zero at and beyond the cutoff.
inline double ljEnergy(double sigmaSq, double rSq, double eps)
{
  if (rSq >= cutoffFactorSq * sigmaSq) return 0.0;
  const double sr2 = sigmaSq / rSq;
  const double sr6 = sr2 * sr2 * sr2;
  return 4.0 * eps * (sr6 * sr6 - sr6) + eps;
}

// Lever arms from the centres to the contact point.  The contact-point arms sum to r, which is
// what makes rigid rotation slip-free and conserves pair angular momentum; the radius arms are
// Rapaport's program's choice, kept for comparison.
template <ArmRule Arms>
inline void contactArms(double r, double di, double dj, double &ai, double &aj)
{
  if constexpr (Arms == ArmRule::Contact) {
    ai = r * di / (di + dj);
    aj = r - ai;
  } else {
    ai = 0.5 * di;
    aj = 0.5 * dj;
  }
}

// Signed tangential force F (along s) opposing the slip: -sign(v_s) min(mu |F_normal|, gamma_s
// |v_s|). At v_s = 0 the magnitude is min(.., 0) = 0, so no 0/0 guard is needed (F = -0.0).
inline double cappedTangential(double slip, double normalForce, double gammaS, double mu)
{
  const double magnitude = std::min(mu * std::abs(normalForce), gammaS * std::abs(slip));
  return -std::copysign(magnitude, slip);
}

// The pair law for a pair inside its cutoff, on plain components (no branches, no vectors) so
// that a loop over many contacts vectorises.  (rx, ry) = r_i - r_j, (vx, vy) = v_i - v_j;
// returns the force on i (the force on j is its negative) and both torques.
template <class V>
inline void contactForce(double rx, double ry, double vx, double vy, double wi, double wj,
                         double di, double dj, const ContactCoeffs &law, double &fx, double &fy,
                         double &torqueI, double &torqueJ)
{
  const double sigma = 0.5 * (di + dj);
  const double r = std::sqrt(rx * rx + ry * ry);
  const double rInv = 1.0 / r;
  const double nx = rx * rInv, ny = ry * rInv;
  double normalForce = ljForce(sigma * sigma, rInv, law.eps);
  if constexpr (V::damping) normalForce -= law.gammaN * (vx * nx + vy * ny);
  double forceX = normalForce * nx, forceY = normalForce * ny;
  double tauI = 0.0, tauJ = 0.0;
  if constexpr (V::tangential) {
    const double sx = -ny, sy = nx; // s = z x n
    double ai, aj;
    contactArms<V::arms>(r, di, dj, ai, aj);
    const double slip = vx * sx + vy * sy - (ai * wi + aj * wj);
    const double F = cappedTangential(slip, normalForce, law.gammaS, law.mu);
    forceX += F * sx;
    forceY += F * sy;
    tauI = -ai * F;
    tauJ = -aj * F;
  }
  // Each output written once: lets the compiler vectorise loops over contacts.
  fx = forceX;
  fy = forceY;
  torqueI = tauI;
  torqueJ = tauJ;
}

// Force and torques of one pair.  rij = r_i - r_j, vij = v_i - v_j, w = omega (CCW), d = diameters.
template <class V>
inline PairForce pairForce(const Eigen::Vector2d &rij, const Eigen::Vector2d &vij, double wi,
                           double wj, double di, double dj, const ContactCoeffs &law)
{
  PairForce out;
  const double sigma = 0.5 * (di + dj);
  if (rij.squaredNorm() >= cutoffFactorSq * sigma * sigma) return out;
  contactForce<V>(rij.x(), rij.y(), vij.x(), vij.y(), wi, wj, di, dj, law, out.onI.x(), out.onI.y(),
                  out.torqueI, out.torqueJ);
  return out;
}

} // namespace sawtooth_ref
