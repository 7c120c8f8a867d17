// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// The pair law against hand formulas and the exact properties docs/model.md promises.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sawtooth_ref/contact.h"

using namespace sawtooth_ref;
using Eigen::Vector2d;

namespace {

using Full = Variant<true, true, ArmRule::Contact>;
using RadiusArms = Variant<true, true, ArmRule::Radius>;
using Conservative = Variant<false, false, ArmRule::Contact>;
using DampedOnly = Variant<true, false, ArmRule::Contact>;

const ContactCoeffs paperLaw{1.0, 5.0, 5.0, 0.5};

// Independent transcription of the paper's formulas, with std::pow.
double handForce(double r, double sigma, double eps)
{
  return 48.0 * eps / r * (std::pow(sigma / r, 12) - 0.5 * std::pow(sigma / r, 6));
}
double handEnergy(double r, double sigma, double eps)
{
  return 4.0 * eps * (std::pow(sigma / r, 12) - std::pow(sigma / r, 6)) + eps;
}

// ljEnergy at separation r (it takes the squares, as the force loop has them).
double energyAt(double r, double sigma, double eps)
{
  return ljEnergy(sigma * sigma, r * r, eps);
}

Vector2d unit(double angle)
{
  return Vector2d(std::cos(angle), std::sin(angle));
}
Vector2d perp(const Vector2d &n)
{
  return Vector2d(-n.y(), n.x());
}

struct RandomPair {
  Vector2d rij, vij;
  double wi, wj, di, dj;
};

RandomPair randomPair(std::mt19937_64 &rng)
{
  std::uniform_real_distribution<double> u(0.0, 1.0);
  RandomPair p;
  p.di = 0.9 + 0.1 * u(rng);
  p.dj = u(rng) < 0.3 ? 0.33 : 0.9 + 0.1 * u(rng);
  const double sigma = 0.5 * (p.di + p.dj);
  const double r = sigma * (0.8 + 0.32 * u(rng)); // 0.8 .. 1.12 sigma: inside the cutoff mostly
  p.rij = r * unit(6.283185307179586 * u(rng));
  p.vij = Vector2d(4.0 * u(rng) - 2.0, 4.0 * u(rng) - 2.0);
  p.wi = 6.0 * u(rng) - 3.0;
  p.wj = 6.0 * u(rng) - 3.0;
  return p;
}

} // namespace

TEST(ContactLaw, LjAtSigmaIsTwentyFourEpsOverSigmaAndEnergyEps)
{
  // At r = sigma: (s/r)^12 - 0.5 (s/r)^6 = 1/2, so f = 24 eps/sigma and E = eps exactly.
  const double di = 0.9, dj = 1.0, sigma = 0.95, eps = 1.7;
  const ContactCoeffs law{eps, 0.0, 0.0, 0.0};
  const Vector2d n = unit(0.3);
  const PairForce p =
      pairForce<Conservative>(sigma * n, Vector2d(0.3, -0.2), 0.0, 0.0, di, dj, law);
  EXPECT_NEAR(p.onI.dot(n), 24.0 * eps / sigma, 1e-12);
  EXPECT_NEAR(p.onI.dot(perp(n)), 0.0, 1e-12);
  EXPECT_NEAR(energyAt(sigma, sigma, eps), eps, 1e-14);
}

TEST(ContactLaw, PureLjMatchesHandFormulaAtSeveralDistances)
{
  const double di = 1.0, dj = 0.33, sigma = 0.665;
  for (const double ratio : {0.85, 0.93, 1.0, 1.05, 1.1}) {
    const double r = ratio * sigma;
    const Vector2d n = unit(2.0);
    const PairForce p = pairForce<Conservative>(r * n, Vector2d::Zero(), 0, 0, di, dj, paperLaw);
    EXPECT_NEAR(p.onI.dot(n), handForce(r, sigma, 1.0), 1e-10 * std::abs(handForce(r, sigma, 1.0)))
        << "r/sigma = " << ratio;
    EXPECT_NEAR(energyAt(r, sigma, 1.0), handEnergy(r, sigma, 1.0), 1e-12) << "r/sigma = " << ratio;
    EXPECT_GT(p.onI.dot(n), 0.0) << "the cut LJ force is purely repulsive";
  }
}

TEST(ContactLaw, EnergyAndForceVanishContinuouslyAtCutoff)
{
  const double sigma = 0.95, rc = std::pow(2.0, 1.0 / 6.0) * sigma;
  EXPECT_NEAR(handEnergy(rc, sigma, 1.0), 0.0, 1e-14) << "hand formula sanity";
  EXPECT_NEAR(energyAt(rc * (1.0 - 1e-9), sigma, 1.0), 0.0, 1e-12);
  EXPECT_EQ(energyAt(rc * (1.0 + 1e-12), sigma, 1.0), 0.0);
  EXPECT_EQ(energyAt(2.0 * rc, sigma, 1.0), 0.0);
  const Vector2d n = unit(0.7);
  const PairForce inside =
      pairForce<Full>(rc * (1.0 - 1e-9) * n, Vector2d::Zero(), 0, 0, 0.9, 1.0, paperLaw);
  EXPECT_NEAR(inside.onI.norm(), 0.0, 1e-6);
  const PairForce outside =
      pairForce<Full>(rc * (1.0 + 1e-12) * n, Vector2d(-3, 1), 2, 1, 0.9, 1.0, paperLaw);
  EXPECT_EQ(outside.onI.norm(), 0.0) << "no damping or friction beyond the cutoff either";
  EXPECT_EQ(outside.torqueI, 0.0);
}

TEST(ContactLaw, ForceIsMinusEnergyDerivative)
{
  const double di = 0.93, dj = 0.97, sigma = 0.95, h = 1e-6;
  for (const double ratio : {0.82, 0.9, 0.97, 1.03, 1.09}) {
    const double r = ratio * sigma;
    const double dEdr = (energyAt(r + h, sigma, 1.0) - energyAt(r - h, sigma, 1.0)) / (2.0 * h);
    const Vector2d n = unit(-1.1);
    const PairForce p = pairForce<Conservative>(r * n, Vector2d::Zero(), 0, 0, di, dj, paperLaw);
    EXPECT_NEAR(p.onI.dot(n), -dEdr, 1e-6 * std::max(1.0, std::abs(dEdr))) << "r/sigma = " << ratio;
  }
}

TEST(ContactLaw, NormalDampingOpposesNormalRelativeVelocity)
{
  const double sigma = 0.95, r = 0.98 * sigma;
  const Vector2d n = unit(0.4), s = perp(n);
  const double approach = -2.0, sideways = 1.5; // v_ij . n < 0: closing
  const Vector2d vij = approach * n + sideways * s;
  const PairForce p = pairForce<DampedOnly>(r * n, vij, 0, 0, 0.9, 1.0, paperLaw);
  EXPECT_NEAR(p.onI.dot(n), handForce(r, sigma, 1.0) - 5.0 * approach, 1e-10);
  EXPECT_NEAR(p.onI.dot(s), 0.0, 1e-12) << "normal damping has no tangential part";
  EXPECT_EQ(p.torqueI, 0.0);

  // Separating fast at the edge of the contact: the net normal force turns attractive (not
  // clipped).
  const double rEdge = 1.1 * sigma;
  const PairForce q = pairForce<DampedOnly>(rEdge * n, 3.0 * n, 0, 0, 0.9, 1.0, paperLaw);
  EXPECT_NEAR(q.onI.dot(n), handForce(rEdge, sigma, 1.0) - 15.0, 1e-10);
  EXPECT_LT(q.onI.dot(n), 0.0);
}

TEST(ContactLaw, ViscousRegimeBelowCoulombCap)
{
  const double di = 0.9, dj = 1.0, sigma = 0.95, r = 0.97 * sigma;
  const Vector2d n = unit(1.3), s = perp(n);
  const double wi = 0.2, wj = -0.1, vt = 0.05;
  const double ai = r * di / (di + dj), aj = r - ai;
  const double slip = vt - (ai * wi + aj * wj);
  const double fNormal = handForce(r, sigma, 1.0); // no normal relative velocity
  ASSERT_LT(5.0 * std::abs(slip), 0.5 * fNormal) << "test must sit in the viscous regime";
  const PairForce p = pairForce<Full>(r * n, vt * s, wi, wj, di, dj, paperLaw);
  const double F = -5.0 * slip;
  EXPECT_NEAR(p.onI.dot(s), F, 1e-12);
  EXPECT_NEAR(p.onI.dot(n), fNormal, 1e-10);
  EXPECT_NEAR(p.torqueI, -ai * F, 1e-12);
  EXPECT_NEAR(p.torqueJ, -aj * F, 1e-12);
}

TEST(ContactLaw, CoulombCapUsesNetNormalForce)
{
  const double di = 1.0, dj = 0.33, sigma = 0.665, r = 0.95 * sigma;
  const Vector2d n = unit(-0.6), s = perp(n);
  const double un = -0.8, vt = -20.0; // closing, fast negative slip
  const double fNormal = handForce(r, sigma, 1.0) - 5.0 * un;
  ASSERT_GT(5.0 * std::abs(vt), 0.5 * std::abs(fNormal)) << "test must sit in the Coulomb regime";
  const PairForce p = pairForce<Full>(r * n, un * n + vt * s, 0.0, 0.0, di, dj, paperLaw);
  EXPECT_NEAR(p.onI.dot(s), +0.5 * std::abs(fNormal), 1e-10) << "F = -sign(v_s) mu |f_r + f_n|";
  EXPECT_NEAR(p.onI.dot(n), fNormal, 1e-10);
}

TEST(ContactLaw, ZeroSlipGivesExactlyZeroTangentialForce)
{
  // n along x makes v_ij . s exactly zero for a purely normal v_ij.
  const PairForce p =
      pairForce<Full>(Vector2d(0.9, 0.0), Vector2d(-1.0, 0.0), 0, 0, 0.9, 1.0, paperLaw);
  EXPECT_EQ(p.onI.y(), 0.0);
  EXPECT_EQ(p.torqueI, 0.0);
  EXPECT_EQ(p.torqueJ, 0.0);
  EXPECT_EQ(cappedTangential(0.0, 10.0, 5.0, 0.5), 0.0);
}

TEST(ContactLaw, RigidRotationOfAPairHasNoSlip)
{
  const double di = 0.92, dj = 0.98, Omega = 1.7;
  const Vector2d centre(0.3, -0.4), xi(1.0, 2.0), xj = xi - 0.9 * unit(0.8);
  const auto rigid = [&](const Vector2d &x) -> Vector2d {
    return Omega * perp(x - centre);
  }; // Omega z x (x - c)
  const PairForce p =
      pairForce<Full>(xi - xj, rigid(xi) - rigid(xj), Omega, Omega, di, dj, paperLaw);
  const Vector2d n = (xi - xj).normalized();
  EXPECT_NEAR(p.onI.dot(perp(n)), 0.0, 1e-12);
  EXPECT_NEAR(p.torqueI, 0.0, 1e-12);
  // The radius-arm variant is not slip-free away from r = sigma_ij: the two variants differ.
  const PairForce q =
      pairForce<RadiusArms>(xi - xj, rigid(xi) - rigid(xj), Omega, Omega, di, dj, paperLaw);
  EXPECT_GT(std::abs(q.onI.dot(perp(n))), 1e-3);
}

TEST(ContactLaw, TangentialForceAlwaysDissipates)
{
  std::mt19937_64 rng(7);
  int touching = 0;
  for (int k = 0; k < 20000; ++k) {
    const RandomPair c = randomPair(rng);
    const double r = c.rij.norm();
    const Vector2d n = c.rij / r, s = perp(n);
    const double ai = r * c.di / (c.di + c.dj), aj = r - ai;
    const double slip = c.vij.dot(s) - (ai * c.wi + c.wj * aj);
    const PairForce p = pairForce<Full>(c.rij, c.vij, c.wi, c.wj, c.di, c.dj, paperLaw);
    const double F = p.onI.dot(s);
    if (F != 0.0) ++touching;
    EXPECT_LE(F * slip, 0.0);
    // Power of tangential force and torques, from the outputs alone.
    const double power = F * c.vij.dot(s) + p.torqueI * c.wi + p.torqueJ * c.wj;
    EXPECT_LE(power, 1e-12 * (1.0 + std::abs(F)));
  }
  EXPECT_GT(touching, 10000) << "most random pairs must be in contact for the test to mean much";
}

TEST(ContactLaw, PairAngularMomentumIsConserved)
{
  std::mt19937_64 rng(11);
  for (int k = 0; k < 5000; ++k) {
    const RandomPair c = randomPair(rng);
    const PairForce p = pairForce<Full>(c.rij, c.vij, c.wi, c.wj, c.di, c.dj, paperLaw);
    // d/dt of total angular momentum about any point: r_i x F + r_j x (-F) + tau_i + tau_j.
    const double cross = c.rij.x() * p.onI.y() - c.rij.y() * p.onI.x();
    EXPECT_NEAR(cross + p.torqueI + p.torqueJ, 0.0, 1e-11 * (1.0 + p.onI.norm()));
  }
}

TEST(ContactLaw, NewtonsThirdLawUnderExchangeOfPartners)
{
  std::mt19937_64 rng(13);
  for (int k = 0; k < 2000; ++k) {
    const RandomPair c = randomPair(rng);
    const PairForce ij = pairForce<Full>(c.rij, c.vij, c.wi, c.wj, c.di, c.dj, paperLaw);
    const PairForce ji = pairForce<Full>(-c.rij, -c.vij, c.wj, c.wi, c.dj, c.di, paperLaw);
    EXPECT_NEAR((ij.onI + ji.onI).norm(), 0.0, 1e-11 * (1.0 + ij.onI.norm()));
    EXPECT_NEAR(ij.torqueI, ji.torqueJ, 1e-11 * (1.0 + std::abs(ij.torqueI)));
    EXPECT_NEAR(ij.torqueJ, ji.torqueI, 1e-11 * (1.0 + std::abs(ij.torqueJ)));
  }
}
