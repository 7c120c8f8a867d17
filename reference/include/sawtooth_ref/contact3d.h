// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// The pair law of docs/model.md for spheres in 3D (section "Spheres in 3D") as a pure function
// on Eigen 3-vectors: the 2D law's repulsion and normal damping, and the Coulomb-capped viscous
// force opposing the relative velocity of the contact points.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "sawtooth_ref/contact.h"

namespace sawtooth_ref {

struct PairForce3 {
  Eigen::Vector3d onI = Eigen::Vector3d::Zero(); // the force on j is -onI
  Eigen::Vector3d torqueI = Eigen::Vector3d::Zero();
  Eigen::Vector3d torqueJ = Eigen::Vector3d::Zero();
};

// Velocity of the contact point of i relative to that of j, less its normal part: the slip.
// The contact point lies a_i from i's centre along -n and a_j from j's along +n.
inline Eigen::Vector3d contactSlip(const Eigen::Vector3d &n, const Eigen::Vector3d &vij,
                                   const Eigen::Vector3d &wi, const Eigen::Vector3d &wj, double ai,
                                   double aj)
{
  const Eigen::Vector3d pointI = wi.cross(-ai * n); // omega_i x (contact - r_i)
  const Eigen::Vector3d pointJ = wj.cross(aj * n);  // omega_j x (contact - r_j)
  const Eigen::Vector3d relative = vij + pointI - pointJ;
  return relative - relative.dot(n) * n;
}

// Force and torques of one pair of spheres. rij = r_i - r_j, vij = v_i - v_j, w = angular
// velocities, d = diameters; zero beyond the cutoff 2^(1/6) sigma_ij.
template <class V>
inline PairForce3 pairForce3(const Eigen::Vector3d &rij, const Eigen::Vector3d &vij,
                             const Eigen::Vector3d &wi, const Eigen::Vector3d &wj, double di,
                             double dj, const ContactCoeffs &law)
{
  PairForce3 out;
  const double sigma = 0.5 * (di + dj);
  const double rSq = rij.squaredNorm();
  if (rSq >= cutoffFactorSq * sigma * sigma) return out;
  const double r = std::sqrt(rSq);
  const Eigen::Vector3d n = rij / r;
  double normalForce = ljForce(sigma * sigma, 1.0 / r, law.eps);
  if constexpr (V::damping) normalForce -= law.gammaN * vij.dot(n);
  out.onI = normalForce * n;
  if constexpr (V::tangential) {
    double ai, aj;
    contactArms<V::arms>(r, di, dj, ai, aj);
    const Eigen::Vector3d slip = contactSlip(n, vij, wi, wj, ai, aj);
    const double speed = slip.norm();
    if (speed == 0.0) return out;
    const double magnitude = std::min(law.mu * std::abs(normalForce), law.gammaS * speed);
    const Eigen::Vector3d tangential = -(magnitude / speed) * slip;
    out.onI += tangential;
    // lever arm (contact - centre) x force: -a_i n x f_t on i, a_j n x (-f_t) on j
    out.torqueI = (-ai * n).cross(tangential);
    out.torqueJ = (aj * n).cross(-tangential);
  }
  return out;
}

} // namespace sawtooth_ref
