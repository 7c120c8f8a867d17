// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// The 3D pair law against hand formulas, its 2D limit, and the exact properties docs/model.md
// promises in 3D (rigid rotation, dissipation, angular momentum).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sawtooth_ref/contact3d.h"

using namespace sawtooth_ref;
using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

using Full = Variant<true, true, ArmRule::Contact>;
using RadiusArms = Variant<true, true, ArmRule::Radius>;

const ContactCoeffs paperLaw{1.0, 5.0, 5.0, 0.5};

double handForce(double r, double sigma, double eps)
{
  return 48.0 * eps / r * (std::pow(sigma / r, 12) - 0.5 * std::pow(sigma / r, 6));
}

struct RandomPair {
  Vector3d rij, vij, wi, wj;
  double di, dj;
};

Vector3d randomUnit(std::mt19937_64 &rng)
{
  std::normal_distribution<double> g(0.0, 1.0);
  return Vector3d(g(rng), g(rng), g(rng)).normalized();
}

// Unequal radii (grains and base-sized spheres), spins about every axis, relative speeds from
// sticking-slow to sliding-fast.
RandomPair randomPair(std::mt19937_64 &rng)
{
  std::uniform_real_distribution<double> u(0.0, 1.0);
  RandomPair p;
  p.di = 0.9 + 0.1 * u(rng);
  p.dj = u(rng) < 0.3 ? 0.33 : 0.9 + 0.1 * u(rng);
  const double sigma = 0.5 * (p.di + p.dj);
  p.rij = sigma * (0.8 + 0.32 * u(rng)) * randomUnit(rng);
  const double speed = u(rng) < 0.5 ? 0.02 : 3.0;
  p.vij = speed * (2.0 * u(rng)) * randomUnit(rng);
  p.wi = speed * (2.0 * u(rng)) * randomUnit(rng);
  p.wj = speed * (2.0 * u(rng)) * randomUnit(rng);
  return p;
}

Vector3d tangentialPart(const Vector3d &f, const Vector3d &n)
{
  return f - f.dot(n) * n;
}

} // namespace

TEST(ContactLaw3d, NormalForceIsTheLjAndDampingOfTheHandFormula)
{
  const double di = 0.93, dj = 0.33, sigma = 0.5 * (di + dj), r = 0.95 * sigma;
  const Vector3d n = Vector3d(0.3, -0.5, 0.8).normalized();
  const double un = -0.7;
  const PairForce3 p =
      pairForce3<Full>(r * n, un * n, Vector3d::Zero(), Vector3d::Zero(), di, dj, paperLaw);
  const double expected = handForce(r, sigma, 1.0) - 5.0 * un;
  EXPECT_NEAR(p.onI.dot(n), expected, 1e-12 * expected);
  EXPECT_NEAR(tangentialPart(p.onI, n).norm(), 0.0, 1e-14);
  EXPECT_NEAR(p.torqueI.norm(), 0.0, 1e-14); // the slip is round-off of the normal motion
}

TEST(ContactLaw3d, ViscousAndCoulombRegimesOfTheSlipOfTheContactPoints)
{
  const double di = 0.9, dj = 1.0, sigma = 0.95, r = 0.97 * sigma;
  const Vector3d n = Vector3d(-0.2, 0.6, 0.4).normalized();
  const Vector3d wi(0.1, -0.3, 0.2), wj(-0.2, 0.05, 0.1);
  const double ai = r * di / (di + dj), aj = r - ai;
  for (const double scale : {0.01, 10.0}) { // viscous, then Coulomb-capped
    const Vector3d vij = scale * Vector3d(0.3, 0.1, -0.4);
    const Vector3d vt = vij - vij.dot(n) * n - (ai * wi + aj * wj).cross(n);
    const double fNormal = handForce(r, sigma, 1.0) - 5.0 * vij.dot(n);
    const double magnitude = std::min(5.0 * vt.norm(), 0.5 * std::abs(fNormal));
    const Vector3d ft = -magnitude * vt.normalized();
    const PairForce3 p = pairForce3<Full>(r * n, vij, wi, wj, di, dj, paperLaw);
    EXPECT_NEAR((tangentialPart(p.onI, n) - ft).norm(), 0.0, 1e-12 * (1.0 + magnitude));
    EXPECT_NEAR((p.torqueI + ai * n.cross(ft)).norm(), 0.0, 1e-12);
    EXPECT_NEAR((p.torqueJ + aj * n.cross(ft)).norm(), 0.0, 1e-12);
  }
}

TEST(ContactLaw3d, ZeroSlipGivesExactlyZeroTangentialForce)
{
  const PairForce3 p =
      pairForce3<Full>(Vector3d(0.9, 0.0, 0.0), Vector3d(-1.0, 0.0, 0.0), Vector3d(3.0, 0.0, 0.0),
                       Vector3d(-2.0, 0.0, 0.0), 0.9, 1.0, paperLaw);
  EXPECT_EQ(p.onI.y(), 0.0);
  EXPECT_EQ(p.onI.z(), 0.0);
  EXPECT_EQ(p.torqueI.norm(), 0.0);
  EXPECT_EQ(p.torqueJ.norm(), 0.0);
}

TEST(ContactLaw3d, InThePlaneWithSpinsAboutZItIsThe2dLaw)
{
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 5000; ++k) {
    const double di = 0.9 + 0.1 * u(rng), dj = u(rng) < 0.3 ? 0.33 : 0.9 + 0.1 * u(rng);
    const double angle = 6.283185307179586 * u(rng);
    const Vector2d rij =
        0.5 * (di + dj) * (0.8 + 0.32 * u(rng)) * Vector2d(std::cos(angle), std::sin(angle));
    const double speed = u(rng) < 0.5 ? 0.02 : 3.0;
    const Vector2d vij = speed * Vector2d(2.0 * u(rng) - 1.0, 2.0 * u(rng) - 1.0);
    const double wi = speed * (2.0 * u(rng) - 1.0), wj = speed * (2.0 * u(rng) - 1.0);
    const PairForce two = pairForce<Full>(rij, vij, wi, wj, di, dj, paperLaw);
    const PairForce3 three =
        pairForce3<Full>(Vector3d(rij.x(), rij.y(), 0.0), Vector3d(vij.x(), vij.y(), 0.0),
                         Vector3d(0.0, 0.0, wi), Vector3d(0.0, 0.0, wj), di, dj, paperLaw);
    const double scale = 1e-13 * (1.0 + two.onI.norm());
    EXPECT_NEAR(three.onI.x(), two.onI.x(), scale);
    EXPECT_NEAR(three.onI.y(), two.onI.y(), scale);
    EXPECT_EQ(three.onI.z(), 0.0);
    EXPECT_NEAR(three.torqueI.z(), two.torqueI, scale);
    EXPECT_NEAR(three.torqueJ.z(), two.torqueJ, scale);
    EXPECT_EQ(three.torqueI.x(), 0.0);
    EXPECT_EQ(three.torqueI.y(), 0.0);
  }
}

TEST(ContactLaw3d, RigidRotationAboutAnyAxisHasNoSlip)
{
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 1000; ++k) {
    const Vector3d axis = 2.0 * randomUnit(rng), centre(u(rng), u(rng), u(rng));
    const Vector3d drift(u(rng), u(rng), u(rng));
    const double di = 0.92, dj = 0.33 + 0.6 * (u(rng) + 1.0) / 2.0;
    const Vector3d xi(u(rng), u(rng), u(rng));
    const Vector3d xj = xi - 0.5 * (di + dj) * (0.85 + 0.1 * u(rng)) * randomUnit(rng);
    const auto rigid = [&](const Vector3d &x) -> Vector3d {
      return drift + axis.cross(x - centre);
    };
    const PairForce3 p =
        pairForce3<Full>(xi - xj, rigid(xi) - rigid(xj), axis, axis, di, dj, paperLaw);
    const Vector3d n = (xi - xj).normalized();
    EXPECT_NEAR(tangentialPart(p.onI, n).norm(), 0.0, 1e-12);
    EXPECT_NEAR(p.torqueI.norm(), 0.0, 1e-12);
    EXPECT_NEAR(p.torqueJ.norm(), 0.0, 1e-12);
  }
  // the radius arms are not slip-free away from r = sigma_ij
  const Vector3d rij(0.0, 0.0, 0.85), w(1.0, 0.5, 0.0);
  const PairForce3 q = pairForce3<RadiusArms>(rij, w.cross(rij), w, w, 0.9, 1.0, paperLaw);
  EXPECT_GT(tangentialPart(q.onI, rij.normalized()).norm(), 1e-3);
}

TEST(ContactLaw3d, EveryContactDissipates)
{
  std::mt19937_64 rng(7);
  int sliding = 0, sticking = 0;
  for (int k = 0; k < 20000; ++k) {
    const RandomPair c = randomPair(rng);
    const PairForce3 p = pairForce3<Full>(c.rij, c.vij, c.wi, c.wj, c.di, c.dj, paperLaw);
    const Vector3d n = c.rij.normalized();
    const Vector3d ft = tangentialPart(p.onI, n);
    const double power = ft.dot(c.vij) + p.torqueI.dot(c.wi) + p.torqueJ.dot(c.wj);
    EXPECT_LE(power, 1e-12 * (1.0 + ft.norm()));
    if (ft.norm() > 0.0) {
      const double cap = 0.5 * std::abs(p.onI.dot(n));
      ++(std::abs(ft.norm() - cap) <= 1e-12 * cap ? sliding : sticking);
    }
  }
  EXPECT_GT(sliding, 2000);
  EXPECT_GT(sticking, 2000);
}

TEST(ContactLaw3d, PairAngularMomentumIsConservedAboutAnyPoint)
{
  std::mt19937_64 rng(11);
  for (int k = 0; k < 5000; ++k) {
    const RandomPair c = randomPair(rng);
    const PairForce3 p = pairForce3<Full>(c.rij, c.vij, c.wi, c.wj, c.di, c.dj, paperLaw);
    // r_i x F + r_j x (-F) + tau_i + tau_j, with r_j anywhere
    const Vector3d rj(0.7, -1.3, 2.1), ri = rj + c.rij;
    const Vector3d total = ri.cross(p.onI) + rj.cross(-p.onI) + p.torqueI + p.torqueJ;
    EXPECT_NEAR(total.norm(), 0.0, 1e-11 * (1.0 + p.onI.norm()));
  }
}

TEST(ContactLaw3d, NewtonsThirdLawUnderExchangeOfPartners)
{
  std::mt19937_64 rng(13);
  for (int k = 0; k < 2000; ++k) {
    const RandomPair c = randomPair(rng);
    const PairForce3 ij = pairForce3<Full>(c.rij, c.vij, c.wi, c.wj, c.di, c.dj, paperLaw);
    const PairForce3 ji = pairForce3<Full>(-c.rij, -c.vij, c.wj, c.wi, c.dj, c.di, paperLaw);
    EXPECT_NEAR((ij.onI + ji.onI).norm(), 0.0, 1e-11 * (1.0 + ij.onI.norm()));
    EXPECT_NEAR((ij.torqueI - ji.torqueJ).norm(), 0.0, 1e-11 * (1.0 + ij.torqueI.norm()));
    EXPECT_NEAR((ij.torqueJ - ji.torqueI).norm(), 0.0, 1e-11 * (1.0 + ij.torqueJ.norm()));
  }
}

TEST(ContactLaw3d, NothingBeyondTheCutoff)
{
  const double sigma = 0.95, rc = std::pow(2.0, 1.0 / 6.0) * sigma;
  const Vector3d n = Vector3d(1.0, 2.0, 2.0) / 3.0;
  const PairForce3 p = pairForce3<Full>(rc * (1.0 + 1e-12) * n, Vector3d(-3, 1, 2),
                                        Vector3d(1, 2, 3), Vector3d(0, -1, 0), 0.9, 1.0, paperLaw);
  EXPECT_EQ(p.onI.norm(), 0.0);
  EXPECT_EQ(p.torqueI.norm(), 0.0);
}
