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

// The pair law of one pair of spheres inside its cutoff, on plain components (no branches, no
// vectors) so that a loop over many contacts vectorises, as contactForce does in 2D.
// r = r_i - r_j, v = v_i - v_j, wi and wj the spins, d the diameters; writes the force on i
// (the force on j is its negative) and the torques on i and j. The slip is the velocity of i's
// material point at the contact point relative to j's, less its normal part:
// u = v + w_i x (-a_i n) - w_j x (a_j n) = v - (a_i w_i + a_j w_j) x n.
template <class V>
inline void contactForce3(const double r[3], const double v[3], const double wi[3],
                          const double wj[3], double di, double dj, const ContactCoeffs &law,
                          double f[3], double ti[3], double tj[3])
{
  const double sigma = 0.5 * (di + dj);
  const double distance = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
  const double rInv = 1.0 / distance;
  const double n[3] = {r[0] * rInv, r[1] * rInv, r[2] * rInv};
  double normalForce = ljForce(sigma * sigma, rInv, law.eps);
  if constexpr (V::damping) normalForce -= law.gammaN * (v[0] * n[0] + v[1] * n[1] + v[2] * n[2]);
  double force[3] = {normalForce * n[0], normalForce * n[1], normalForce * n[2]};
  double tauI[3] = {0.0, 0.0, 0.0}, tauJ[3] = {0.0, 0.0, 0.0};
  if constexpr (V::tangential) {
    double ai, aj;
    contactArms<V::arms>(distance, di, dj, ai, aj);
    const double c[3] = {ai * wi[0] + aj * wj[0], ai * wi[1] + aj * wj[1], ai * wi[2] + aj * wj[2]};
    const double u[3] = {v[0] - (c[1] * n[2] - c[2] * n[1]), v[1] - (c[2] * n[0] - c[0] * n[2]),
                         v[2] - (c[0] * n[1] - c[1] * n[0])};
    const double un = u[0] * n[0] + u[1] * n[1] + u[2] * n[2];
    const double slip[3] = {u[0] - un * n[0], u[1] - un * n[1], u[2] - un * n[2]};
    const double speed = std::sqrt(slip[0] * slip[0] + slip[1] * slip[1] + slip[2] * slip[2]);
    const double magnitude = std::min(law.mu * std::abs(normalForce), law.gammaS * speed);
    // no slip, no force: a select, not a branch
    const double scale = speed > 0.0 ? magnitude / speed : 0.0;
    const double ft[3] = {-scale * slip[0], -scale * slip[1], -scale * slip[2]};
    force[0] += ft[0];
    force[1] += ft[1];
    force[2] += ft[2];
    // (contact - centre) x force: -a_i n x f_t on i, a_j n x (-f_t) on j
    const double nxf[3] = {n[1] * ft[2] - n[2] * ft[1], n[2] * ft[0] - n[0] * ft[2],
                           n[0] * ft[1] - n[1] * ft[0]};
    for (int k = 0; k < 3; ++k) {
      tauI[k] = -ai * nxf[k];
      tauJ[k] = -aj * nxf[k];
    }
  }
  for (int k = 0; k < 3; ++k) {
    f[k] = force[k];
    ti[k] = tauI[k];
    tj[k] = tauJ[k];
  }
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
  if (rij.squaredNorm() >= cutoffFactorSq * sigma * sigma) return out;
  contactForce3<V>(rij.data(), vij.data(), wi.data(), wj.data(), di, dj, law, out.onI.data(),
                   out.torqueI.data(), out.torqueJ.data());
  return out;
}

// A sphere and a flat wall of the cell (docs/model.md "The cell in 3D"): the pair law with a
// grain of diameter 0 at the foot of the sphere's perpendicular on the wall, which moves with
// vWall and does not rotate. r is the distance from the centre to the wall plane, n the wall's
// unit normal towards the centre; v, w and d are the sphere's velocity, spin and diameter. The
// contact arms are then a_i = r and a_w = 0 (radius arms: d/2 and 0). The cell evaluates the same
// in its vectorised passes (contactForce3 with r n and a partner of diameter 0).
template <class V>
inline PairForce3 wallForce3(double r, const Eigen::Vector3d &n, const Eigen::Vector3d &v,
                             const Eigen::Vector3d &vWall, const Eigen::Vector3d &w, double d,
                             const ContactCoeffs &law)
{
  return pairForce3<V>(r * n, v - vWall, w, Eigen::Vector3d::Zero(), d, 0.0, law);
}

// A sphere and a base rod, a cylinder along z of diameter dRod: the pair law with a base disk at
// the closest point of the rod's axis, (dx, dy) the sphere's centre less the axis in the xy
// plane; the rod moves with vRod and does not rotate.
template <class V>
inline PairForce3 rodForce3(double dx, double dy, const Eigen::Vector3d &v,
                            const Eigen::Vector3d &vRod, const Eigen::Vector3d &w, double d,
                            double dRod, const ContactCoeffs &law)
{
  return pairForce3<V>(Eigen::Vector3d(dx, dy, 0.0), v - vRod, w, Eigen::Vector3d::Zero(), d, dRod,
                       law);
}

} // namespace sawtooth_ref
