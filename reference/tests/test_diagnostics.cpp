// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// Energies and momentum of hand-built states against their formulas, and the stop reports
// naming the atoms that caused them.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sawtooth_ref/diagnostics.h"

using namespace sawtooth_ref;
using Eigen::Vector2d;

namespace {

Scene strip()
{
  Scene scene;
  scene.box.length = 20.0;
  scene.box.yLow = -5.0;
  scene.box.yHigh = 30.0;
  return scene;
}

ForceField law(double eps, double gravity)
{
  ForceField ff;
  ff.law = ContactCoeffs{eps, 0.0, 0.0, 0.0};
  ff.gravity = gravity;
  return ff;
}

const BaseMotion stillBase{0.0, 0.5, 400};
const IntegratorSettings settings{0.005, 0.3, 0.5};

// What a stop says: its tag and message.
InstabilityError stopOf(Simulation &sim, bool setupOnly)
{
  try {
    sim.setup();
    if (!setupOnly) sim.step();
  } catch (const InstabilityError &e) {
    return e;
  }
  ADD_FAILURE() << "no stop";
  return InstabilityError("", "");
}

} // namespace

TEST(Diagnostics, KineticEnergyOfTranslationAndRotationOfUniformDisks)
{
  Scene scene = strip();
  scene.grains.add(1, Vector2d(2.0, 3.0), Vector2d(3.0, 4.0), 2.0, 1.0, 2.0);
  scene.grains.add(2, Vector2d(9.0, 3.0), Vector2d(-1.0, 0.0), -3.0, 0.9, 0.81);
  const Simulation sim(scene, law(1.0, 0.0), stillBase, settings);
  // 1/2 m v^2 + 1/2 (m d^2/8) omega^2: 25 + 0.5 for grain 1, 0.405 + 0.4100625 for grain 2
  EXPECT_NEAR(kineticEnergy(sim), 25.5 + 0.405 + 0.5 * (0.81 * 0.81 / 8.0) * 9.0, 1e-13);
  EXPECT_NEAR(momentum(sim).x(), 2.0 * 3.0 - 0.81, 1e-15);
  EXPECT_NEAR(momentum(sim).y(), 2.0 * 4.0, 1e-15);
}

TEST(Diagnostics, PotentialEnergyIsTheShiftedLJOfPairsInContactPlusGravity)
{
  const double eps = 1.5, g = 2.0;
  Scene scene = strip();
  // grains 1 and 2 (sigma 1) at r = 0.98 across the periodic seam; grain 3 at 0.6 from a base
  // disk of d = 0.33 (sigma 0.665); grain 4 touches nothing
  scene.grains.add(1, Vector2d(0.49, 3.0), Vector2d::Zero(), 0.0, 1.0, 1.0);
  scene.grains.add(2, Vector2d(19.51, 3.0), Vector2d::Zero(), 0.0, 1.0, 1.0);
  scene.grains.add(3, Vector2d(8.0, 0.6), Vector2d::Zero(), 0.0, 1.0, 2.0);
  scene.grains.add(4, Vector2d(14.0, 10.0), Vector2d::Zero(), 0.0, 1.0, 0.5);
  scene.base.id.push_back(5);
  scene.base.rest.push_back(Vector2d(8.0, 0.0));
  scene.base.diameter.push_back(0.33);
  scene.base.mass.push_back(0.1);
  Simulation sim(scene, law(eps, g), stillBase, settings);
  sim.setup();
  const auto lj = [eps](double sigma, double r) {
    const double s6 = std::pow(sigma / r, 6);
    return 4.0 * eps * (s6 * s6 - s6) + eps;
  };
  const double gravity = g * (1.0 * 3.0 + 1.0 * 3.0 + 2.0 * 0.6 + 0.5 * 10.0);
  EXPECT_NEAR(potentialEnergy(sim), lj(1.0, 0.98) + lj(0.665, 0.6) + gravity, 1e-11);
}

TEST(Diagnostics, AnOverlapReportNamesTheClosestPair)
{
  Scene scene = strip();
  // pair 1-2 at 0.6 sigma, pair 3-4 at 0.55 sigma: the report names 3 and 4
  scene.grains.add(1, Vector2d(2.0, 5.0), Vector2d::Zero(), 0.0, 1.0, 1.0);
  scene.grains.add(2, Vector2d(2.6, 5.0), Vector2d::Zero(), 0.0, 1.0, 1.0);
  scene.grains.add(3, Vector2d(10.0, 5.0), Vector2d::Zero(), 0.0, 1.0, 1.0);
  scene.grains.add(4, Vector2d(10.0, 5.55), Vector2d::Zero(), 0.0, 1.0, 1.0);
  Simulation sim(scene, law(1.0, 0.0), stillBase, IntegratorSettings{0.005, 0.3, 0.7});
  const InstabilityError e = stopOf(sim, true);
  EXPECT_EQ(e.tag(), "overlap_limit");
  EXPECT_NE(std::string(e.what()).find("step 0: grain 3 and grain 4 at r = 0.55"),
            std::string::npos)
      << e.what();
}

TEST(Diagnostics, ALostGrainReportNamesTheGrainAndTheStepOfItsDrift)
{
  Scene scene = strip();
  scene.box.yHigh = 10.0;
  scene.grains.add(1, Vector2d(2.0, 5.0), Vector2d::Zero(), 0.0, 1.0, 1.0);
  scene.grains.add(7, Vector2d(5.0, 9.9), Vector2d(0.0, 100.0), 0.0, 1.0, 1.0);
  Simulation sim(scene, law(1.0, 0.0), stillBase, settings);
  const InstabilityError e = stopOf(sim, false);
  EXPECT_EQ(e.tag(), "lost_grains");
  EXPECT_NE(std::string(e.what()).find("step 1: grain 7 left the box"), std::string::npos)
      << e.what();
}

TEST(Diagnostics, ANonFiniteReportNamesTheGrain)
{
  Scene scene = strip();
  scene.grains.add(1, Vector2d(2.0, 5.0), Vector2d::Zero(), 0.0, 1.0, 1.0);
  scene.grains.add(3, Vector2d(5.0, 5.0), Vector2d(0.0, 0.0), std::nan(""), 1.0, 1.0);
  Simulation sim(scene, law(1.0, 0.0), stillBase, settings);
  const InstabilityError e = stopOf(sim, false);
  EXPECT_EQ(e.tag(), "non_finite");
  EXPECT_NE(std::string(e.what()).find("step 1: grain 3 has a non-finite state"), std::string::npos)
      << e.what();
}

TEST(Diagnostics, ANaNVelocityIsNonFiniteThoughTheGrainAlsoLeavesTheBox)
{
  // the drift takes the grain to y = NaN, outside every box: the lost-grain test sees it first
  Scene scene = strip();
  scene.grains.add(1, Vector2d(2.0, 5.0), Vector2d::Zero(), 0.0, 1.0, 1.0);
  scene.grains.add(4, Vector2d(8.0, 5.0), Vector2d(0.0, std::nan("")), 0.0, 1.0, 1.0);
  Simulation sim(scene, law(1.0, 0.0), stillBase, settings);
  const InstabilityError e = stopOf(sim, false);
  EXPECT_EQ(e.tag(), "non_finite") << e.what();
  EXPECT_NE(std::string(e.what()).find("step 1: grain 4 has a non-finite state"), std::string::npos)
      << e.what();
}

TEST(Diagnostics, GrainsOnOneSpotAreNonFiniteThoughTheyAlsoOverlap)
{
  // r = 0: the pair's force is 0/0, and the pair is closer than overlap_limit sigma too
  Scene scene = strip();
  scene.grains.add(1, Vector2d(2.0, 5.0), Vector2d::Zero(), 0.0, 1.0, 1.0);
  scene.grains.add(2, Vector2d(2.0, 5.0), Vector2d::Zero(), 0.0, 1.0, 1.0);
  Simulation sim(scene, law(1.0, 0.0), stillBase, IntegratorSettings{0.005, 0.3, 0.7});
  const InstabilityError e = stopOf(sim, true);
  EXPECT_EQ(e.tag(), "non_finite") << e.what();
  EXPECT_NE(std::string(e.what()).find("step 0: grain 1 has a non-finite state"), std::string::npos)
      << e.what();
}
