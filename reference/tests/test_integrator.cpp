// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// The integrator against exact solutions and conservation laws, and the neighbour lists against
// a brute-force pair sum.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "sawtooth_ref/diagnostics.h"
#include "sawtooth_ref/integrator.h"
#include "sawtooth_ref/scene.h"

using namespace sawtooth_ref;
using Eigen::Vector2d;

namespace {

// Free grains in an x-periodic strip, no base, nothing to hit in y.
Scene freeScene(double width)
{
  Scene scene;
  scene.box.xlo = 0.0;
  scene.box.length = width;
  scene.box.yLow = -1e6;
  scene.box.yHigh = 1e6;
  return scene;
}

// A compressed 4 x 4 cluster (spacing 0.95 < sigma_ij cutoff) with random velocities and spins.
Scene cluster(std::uint64_t seed)
{
  Scene scene = freeScene(12.0);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  long id = 1;
  for (int row = 0; row < 4; ++row)
    for (int col = 0; col < 4; ++col) {
      const double d = 0.9 + 0.1 * u(rng);
      scene.grains.add(id++, Vector2d(4.0 + 0.95 * col + 0.1 * row, 3.0 + 0.95 * row),
                       Vector2d(2.0 * u(rng) - 1.0, 2.0 * u(rng) - 1.0), 2.0 * u(rng) - 1.0, d,
                       d * d);
    }
  return scene;
}

// Ten grains round the periodic strip, slightly staggered: they keep colliding for a long time.
Scene ring(std::uint64_t seed)
{
  Scene scene = freeScene(12.0);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 10; ++k) {
    const double d = 0.9 + 0.1 * u(rng);
    scene.grains.add(k + 1, Vector2d(0.6 + 1.2 * k, 3.0 + 0.15 * (k % 2)),
                     Vector2d(2.0 * u(rng) - 1.0, 0.1 * (2.0 * u(rng) - 1.0)), 0.0, d, d * d);
  }
  return scene;
}

ForceField noForceField(double gravity)
{
  ForceField ff;
  ff.law = ContactCoeffs{1.0, 0.0, 0.0, 0.0};
  ff.gravity = gravity;
  return ff;
}

const BaseMotion stillBase{0.0, 0.5, 400};

double maxEnergyDeviation(double dt, double duration)
{
  Simulation sim(cluster(5), noForceField(0.0), stillBase, IntegratorSettings{dt, 0.3, 0.5});
  sim.setup();
  const double e0 = kineticEnergy(sim) + potentialEnergy(sim);
  double worst = 0.0;
  const long steps = std::lround(duration / dt);
  for (long k = 0; k < steps; ++k) {
    sim.step();
    worst = std::max(worst, std::abs(kineticEnergy(sim) + potentialEnergy(sim) - e0));
  }
  return worst;
}

} // namespace

TEST(Integrator, FreeFallFollowsTheParabolaExactly)
{
  Scene scene = freeScene(50.0);
  const Vector2d x0(10.0, 20.0), v0(0.3, 4.0);
  scene.grains.add(1, x0, v0, 0.0, 0.95, 0.95 * 0.95);
  const double g = 5.0, dt = 0.005;
  Simulation sim(scene, noForceField(g), stillBase, IntegratorSettings{dt, 0.3, 0.7});
  sim.setup();
  for (int k = 1; k <= 2000; ++k) {
    sim.step();
    const double t = k * dt;
    if (k % 100 != 0) continue;
    const Grains &gr = sim.grains();
    EXPECT_NEAR(gr.x[0].y(), x0.y() + v0.y() * t - 0.5 * g * t * t, 1e-10) << "t = " << t;
    EXPECT_NEAR(gr.x[0].x() + gr.image[0] * 50.0, x0.x() + v0.x() * t, 1e-10);
    EXPECT_NEAR(gr.v[0].y(), v0.y() - g * t, 1e-11);
  }
}

TEST(Integrator, EnergyConservedWithoutDissipation)
{
  Simulation sim(ring(5), noForceField(0.0), stillBase, IntegratorSettings{0.002, 0.3, 0.5});
  EXPECT_FALSE(sim.rotates()) << "mu = gamma_s = 0 must select the variant without rotation";
  sim.setup();
  const double e0 = kineticEnergy(sim) + potentialEnergy(sim);
  double worst = 0.0, early = 0.0, late = 0.0;
  long lateContacts = 0;
  const long steps = 5000;
  for (long k = 0; k < steps; ++k) {
    sim.step();
    const double pe = potentialEnergy(sim);
    const double e = kineticEnergy(sim) + pe;
    worst = std::max(worst, std::abs(e - e0));
    if (k < 1000) early += e / 1000;
    if (k >= steps - 1000) late += e / 1000;
    if (k >= steps / 2 && pe > 0.0) ++lateContacts;
  }
  EXPECT_LT(worst, 2e-4 * e0);
  EXPECT_NEAR(late, early, 2e-5 * e0) << "no drift";
  EXPECT_GT(lateContacts, steps / 10) << "grains must still collide late in the run";
}

TEST(Integrator, EnergyConservedOnAStillSawtoothUnderGravity)
{
  Params p;
  p.layers = 2;
  p.teeth = 10;
  Simulation sim(buildScene(p), noForceField(p.gravity), stillBase,
                 IntegratorSettings{0.002, 0.3, 0.5});
  sim.setup();
  const double e0 = kineticEnergy(sim) + potentialEnergy(sim);
  double worst = 0.0;
  for (int k = 0; k < 5000; ++k) {
    sim.step();
    worst = std::max(worst, std::abs(kineticEnergy(sim) + potentialEnergy(sim) - e0));
  }
  EXPECT_LT(worst, 1e-4 * e0);
  EXPECT_GT(kineticEnergy(sim), 0.1 * sim.grains().size()) << "grains keep bouncing";
}

TEST(Integrator, EnergyFluctuationScalesAsDtSquared)
{
  const double coarse = maxEnergyDeviation(0.004, 1.0);
  const double fine = maxEnergyDeviation(0.002, 1.0);
  ASSERT_GT(fine, 0.0);
  EXPECT_NEAR(coarse / fine, 4.0, 0.5) << "coarse " << coarse << ", fine " << fine;
}

TEST(Integrator, MomentumConservedWithDampingAndFriction)
{
  ForceField ff;
  ff.law = ContactCoeffs{1.0, 5.0, 5.0, 0.5};
  ff.gravity = 0.0;
  Simulation sim(cluster(9), ff, stillBase, IntegratorSettings{0.005, 0.3, 0.5});
  EXPECT_TRUE(sim.rotates());
  sim.setup();
  const Vector2d p0 = momentum(sim);
  const double e0 = kineticEnergy(sim) + potentialEnergy(sim);
  for (int k = 0; k < 2000; ++k)
    sim.step();
  EXPECT_NEAR((momentum(sim) - p0).norm(), 0.0, 1e-13 * 16);
  EXPECT_LT(kineticEnergy(sim) + potentialEnergy(sim), 0.9 * e0)
      << "damping and friction must have dissipated energy";
}

// Forces and torques from every pair, without lists: the check on the cell and neighbour lists.
struct BruteForce {
  std::vector<Vector2d> f;
  std::vector<double> t;
  std::vector<Vector2d> fromBase; // the base's contacts' part of f
};

BruteForce bruteForce(const Simulation &sim, const std::vector<Vector2d> &v,
                      const std::vector<double> &w, const ForceField &ff)
{
  using Full = Variant<true, true, ArmRule::Contact>;
  const Grains &g = sim.grains();
  const double L = sim.box().length;
  const std::size_t n = g.size();
  BruteForce out{std::vector<Vector2d>(n, Vector2d::Zero()), std::vector<double>(n, 0.0),
                 std::vector<Vector2d>(n, Vector2d::Zero())};
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      Vector2d rij = g.x[i] - g.x[j];
      rij.x() -= L * std::round(rij.x() / L);
      const PairForce pf =
          pairForce<Full>(rij, v[i] - v[j], w[i], w[j], g.diameter[i], g.diameter[j], ff.law);
      out.f[i] += pf.onI;
      out.f[j] -= pf.onI;
      out.t[i] += pf.torqueI;
      out.t[j] += pf.torqueJ;
    }
    for (std::size_t b = 0; b < sim.base().size(); ++b) {
      Vector2d rib = g.x[i] - sim.basePosition(b);
      rib.x() -= L * std::round(rib.x() / L);
      const PairForce pf = pairForce<Full>(rib, v[i] - Vector2d(0, sim.baseVelocity()), w[i], 0.0,
                                           g.diameter[i], sim.base().diameter[b], ff.law);
      out.f[i] += pf.onI;
      out.t[i] += pf.torqueI;
      out.fromBase[i] += pf.onI;
    }
    out.f[i].y() -= g.mass[i] * ff.gravity;
  }
  return out;
}

void expectSameForces(const Simulation &sim, const BruteForce &expected)
{
  for (std::size_t i = 0; i < sim.grains().size(); ++i) {
    EXPECT_NEAR((sim.grainForces()[i] - expected.f[i]).norm(), 0.0,
                1e-9 * (1.0 + expected.f[i].norm()))
        << "grain " << i;
    EXPECT_NEAR(sim.grainTorques()[i], expected.t[i], 1e-9 * (1.0 + std::abs(expected.t[i])))
        << "grain " << i;
  }
}

// The forces of the latest step saw x(t+dt) with half-step velocities: the brute-force sum at
// that state, with the final half kick undone.
BruteForce bruteForceAfterStep(const Simulation &sim, double dt, const ForceField &ff)
{
  const Grains &g = sim.grains();
  std::vector<Vector2d> vHalf(g.size());
  std::vector<double> wHalf(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) {
    vHalf[i] = g.v[i] - 0.5 * dt / g.mass[i] * sim.grainForces()[i];
    const double inertia = g.mass[i] * g.diameter[i] * g.diameter[i] / 8.0;
    wHalf[i] = g.omega[i] - 0.5 * dt / inertia * sim.grainTorques()[i];
  }
  return bruteForce(sim, vHalf, wHalf, ff);
}

TEST(Integrator, ForcesMatchBruteForcePairSumInThePaperScene)
{
  Params p;
  p.layers = 2;
  p.teeth = 10;
  ForceField ff;
  ff.law = ContactCoeffs{p.eps, p.gammaN, p.gammaS, p.mu};
  ff.gravity = p.gravity;
  const double dt = p.dtUsed();
  Simulation sim(buildScene(p), ff, BaseMotion{p.amplitude, p.frequency, p.stepsPerCycle()},
                 IntegratorSettings{dt, 0.3, 0.7});
  sim.setup();
  // Step on until many grains press on the base while it moves fast.
  const auto baseContacts = [&sim] {
    return std::count_if(sim.baseForces().begin(), sim.baseForces().end(),
                         [](const Vector2d &f) { return f.squaredNorm() > 0.0; });
  };
  for (int k = 0; k < 20000 && !(baseContacts() > 40 && std::abs(sim.baseVelocity()) > 1.0); ++k)
    sim.step();
  ASSERT_GT(baseContacts(), 40);

  const BruteForce expected = bruteForceAfterStep(sim, dt, ff);
  expectSameForces(sim, expected);
  // the base's horizontal force on each grain (the field's base_impulse_x), and its sum over
  // the grains the opposite of the base disks' reactions
  std::vector<double> fromBase(sim.grains().size(), 0.0);
  const Simulation::BaseContactsX contacts = sim.baseContactsX();
  for (std::size_t c = 0; c < contacts.count; ++c)
    fromBase[contacts.pair[c].i] += contacts.fx[c];
  double onGrains = 0.0, onDisks = 0.0, scale = 0.0;
  int pushed = 0;
  for (std::size_t i = 0; i < sim.grains().size(); ++i) {
    const double fx = fromBase[i];
    EXPECT_NEAR(fx, expected.fromBase[i].x(), 1e-9 * (1.0 + expected.fromBase[i].norm()))
        << "grain " << i;
    onGrains += fx;
    scale += std::abs(fx);
    pushed += fx != 0.0;
  }
  for (const Vector2d &f : sim.baseForces())
    onDisks += f.x();
  EXPECT_GT(pushed, 5);
  EXPECT_NEAR(onGrains, -onDisks, 1e-12 * scale);
}

TEST(Integrator, ForcesMatchBruteForceInTheNarrowestPeriodicStrip)
{
  // 4.4 wide: three cell columns, every cell touches the periodic seam.
  Scene scene = freeScene(4.4);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 40; ++k) {
    const double d = 0.9 + 0.1 * u(rng);
    scene.grains.add(k + 1,
                     Vector2d(4.4 * (k % 4 + 0.3 * u(rng)) / 4.0, 0.95 * (k / 4) + 0.1 * u(rng)),
                     Vector2d(u(rng) - 0.5, u(rng) - 0.5), u(rng) - 0.5, d, d * d);
  }
  ForceField ff;
  ff.law = ContactCoeffs{1.0, 5.0, 5.0, 0.5};
  ff.gravity = 0.0;
  Simulation sim(scene, ff, stillBase, IntegratorSettings{0.005, 0.3, 0.5});
  sim.setup();
  const BruteForce expected = bruteForce(sim, sim.grains().v, sim.grains().omega, ff);
  int touching = 0;
  for (const Vector2d &f : expected.f)
    touching += f.norm() > 0.0;
  EXPECT_GT(touching, 30);
  expectSameForces(sim, expected);
}

TEST(Integrator, AGrainThrownFromHighAboveMeetsTheBaseOnTime)
{
  // The grain-base list is kept while a grain far above the base has not fallen to within its
  // reach (see buildBaseList): a lone grain thrown down from high above the moving base (only it
  // can call for a rebuild) must feel every base disk from its first contact on.
  Params p;
  p.layers = 1;
  p.teeth = 4;
  p.width = 20.0;
  Scene scene = buildScene(p);
  double baseTop = 0.0;
  for (const Vector2d &c : scene.base.rest)
    baseTop = std::max(baseTop, c.y());
  scene.grains = Grains();
  scene.grains.add(1, Vector2d(3.3, baseTop + 6.0), Vector2d(0.5, -6.0), 0.0, 0.95, 0.95 * 0.95);
  ForceField ff;
  ff.law = ContactCoeffs{p.eps, p.gammaN, p.gammaS, p.mu};
  ff.gravity = p.gravity;
  const double dt = p.dtUsed();
  Simulation sim(scene, ff, BaseMotion{p.amplitude, p.frequency, p.stepsPerCycle()},
                 IntegratorSettings{dt, 0.3, 0.7});
  sim.setup();
  int touching = 0;
  for (int k = 0; k < 800; ++k) {
    sim.step();
    const BruteForce expected = bruteForceAfterStep(sim, dt, ff);
    const Grains &g = sim.grains();
    touching += (expected.f[0] - Vector2d(0.0, -g.mass[0] * ff.gravity)).norm() > 0.0;
    expectSameForces(sim, expected);
    if (HasFailure()) FAIL() << "step " << sim.stepIndex();
  }
  EXPECT_GT(touching, 20) << "the grain must have reached the base";
  EXPECT_LT(sim.baseListBuilds(), 400) << "far from the base the grain needs no rebuilds";
}

// Two grains closing in on each other head-on at w each, among grains at rest, their pair set
// just outside the listed range (cutoff + skin + 0.01): it reaches its cutoff once
// 2 w t > skin + 0.01, by when each grain has moved by more than skin/2 (the rebuild rule, see
// updateListsIfNeeded). The list must hold the pair from then on (a rule twice as lax fails).
TEST(Integrator, TwoGrainsClosingInOnEachOtherAreListedOnTime)
{
  const double skin = 0.3, dt = 0.005, w = 1.0;
  const double cutoff = std::sqrt(cutoffFactorSq); // sigma = 1
  Scene scene = freeScene(40.0);
  for (int k = 0; k < 10; ++k)
    scene.grains.add(k + 1, Vector2d(1.0 + 4.0 * k, 10.0), Vector2d::Zero(), 0.0, 1.0, 1.0);
  const double gap = cutoff + skin + 0.01;
  scene.grains.add(11, Vector2d(20.0, 20.0), Vector2d(w, 0.0), 0.0, 1.0, 1.0);
  scene.grains.add(12, Vector2d(20.0 + gap, 20.0), Vector2d(-w, 0.0), 0.0, 1.0, 1.0);
  ForceField ff;
  ff.gravity = 0.0;
  Simulation sim(scene, ff, stillBase, IntegratorSettings{dt, skin, 0.5});
  sim.setup();
  int touching = 0;
  for (int k = 0; k < 300; ++k) {
    sim.step();
    const BruteForce expected = bruteForceAfterStep(sim, dt, ff);
    touching += expected.f[10].norm() > 0.0;
    expectSameForces(sim, expected);
    if (HasFailure()) FAIL() << "step " << sim.stepIndex();
  }
  EXPECT_GT(touching, 10) << "the two grains must have collided";
}

// The force passes test only the pairs of the inner lists (see updateListsIfNeeded). Two grains
// listed but just outside the grain-grain inner shell (skin/2) close in on each other head-on:
// they reach their cutoff when each has moved by more than half the shell, long before a
// rebuild. The force passes must test the pair from then on (a rule twice as lax fails).
TEST(Integrator, APairOutsideTheInnerShellIsTestedBeforeItCloses)
{
  const double skin = 0.3, dt = 0.005, w = 1.0;
  const double cutoff = std::sqrt(cutoffFactorSq); // sigma = 1
  Scene scene = freeScene(40.0);
  scene.grains.add(1, Vector2d(20.0, 20.0), Vector2d(w, 0.0), 0.0, 1.0, 1.0);
  scene.grains.add(2, Vector2d(20.0 + cutoff + 0.5 * skin + 0.01, 20.0), Vector2d(-w, 0.0), 0.0,
                   1.0, 1.0);
  ForceField ff;
  ff.gravity = 0.0;
  Simulation sim(scene, ff, stillBase, IntegratorSettings{dt, skin, 0.5});
  sim.setup();
  ASSERT_EQ(sim.grainPairs().count, 1u);
  int touching = 0;
  for (int k = 0; k < 40; ++k) {
    sim.step();
    const BruteForce expected = bruteForceAfterStep(sim, dt, ff);
    touching += expected.f[0].norm() > 0.0;
    expectSameForces(sim, expected);
    if (HasFailure()) FAIL() << "step " << sim.stepIndex();
  }
  EXPECT_GT(touching, 10) << "the two grains must have collided";
  EXPECT_EQ(sim.grainListBuilds(), 1) << "the contact must come before a rebuild";
}

// The same for the grain-base inner list: a grain listed with a base disk but just outside the
// inner shell (a third of the grain-base skin, skin/6) falls onto it; the inner list must be
// refreshed before they touch, long before the grain-base list is rebuilt.
TEST(Integrator, AGrainOutsideTheBaseInnerShellFeelsTheBaseOnTime)
{
  const double skin = 0.3, dt = 0.005, w = 1.0, dBase = 0.33;
  const double cutoff = std::sqrt(cutoffFactorSq) * 0.5 * (1.0 + dBase);
  Scene scene = freeScene(40.0);
  scene.base.id = {2};
  scene.base.rest = {Vector2d(20.0, 0.0)};
  scene.base.diameter = {dBase};
  scene.base.mass = {1.0};
  scene.grains.add(1, Vector2d(20.0, cutoff + skin / 6.0 + 0.01), Vector2d(0.0, -w), 0.0, 1.0, 1.0);
  ForceField ff;
  ff.gravity = 0.0;
  Simulation sim(scene, ff, stillBase, IntegratorSettings{dt, skin, 0.5});
  sim.setup();
  ASSERT_EQ(sim.basePairs().count, 1u);
  int touching = 0;
  for (int k = 0; k < 20; ++k) {
    sim.step();
    const BruteForce expected = bruteForceAfterStep(sim, dt, ff);
    touching += expected.f[0].norm() > 0.0;
    expectSameForces(sim, expected);
    if (HasFailure()) FAIL() << "step " << sim.stepIndex();
  }
  EXPECT_GT(touching, 5) << "the grain must have reached the base disk";
  EXPECT_EQ(sim.baseListBuilds(), 1) << "the contact must come before a rebuild";
}

TEST(Integrator, OverlapIsALoudError)
{
  Scene scene = freeScene(20.0);
  scene.grains.add(1, Vector2d(5.0, 5.0), Vector2d::Zero(), 0.0, 1.0, 1.0);
  scene.grains.add(2, Vector2d(5.6, 5.0), Vector2d::Zero(), 0.0, 1.0, 1.0);
  Simulation sim(scene, noForceField(0.0), stillBase, IntegratorSettings{0.005, 0.3, 0.7});
  try {
    sim.setup();
    FAIL() << "r = 0.6 sigma must be rejected";
  } catch (const InstabilityError &e) {
    EXPECT_NE(std::string(e.what()).find("grain 1 and grain 2"), std::string::npos) << e.what();
  }
}

TEST(Integrator, LostGrainAndNonFiniteStateAreLoudErrors)
{
  Scene scene = freeScene(20.0);
  scene.box.yHigh = 10.0;
  scene.grains.add(7, Vector2d(5.0, 9.9), Vector2d(0.0, 100.0), 0.0, 1.0, 1.0);
  Simulation sim(scene, noForceField(0.0), stillBase, IntegratorSettings{0.005, 0.3, 0.7});
  sim.setup();
  EXPECT_THROW(sim.step(), InstabilityError);

  Scene bad = freeScene(20.0);
  bad.grains.add(3, Vector2d(5.0, 5.0), Vector2d(std::nan(""), 0.0), 0.0, 1.0, 1.0);
  Simulation nan(bad, noForceField(0.0), stillBase, IntegratorSettings{0.005, 0.3, 0.7});
  nan.setup();
  EXPECT_THROW(nan.step(), InstabilityError);
}

TEST(Integrator, BaseDisksFollowThePrescribedMotion)
{
  Params p;
  p.layers = 1;
  p.teeth = 10;
  ForceField ff;
  ff.law = ContactCoeffs{p.eps, p.gammaN, p.gammaS, p.mu};
  const long N = p.stepsPerCycle();
  Simulation sim(buildScene(p), ff, BaseMotion{p.amplitude, p.frequency, N},
                 IntegratorSettings{p.dtUsed(), 0.3, 0.7});
  sim.setup();
  const Vector2d rest = sim.basePosition(5);
  const double pi = std::acos(-1.0);
  for (long k = 1; k <= N; ++k) {
    sim.step();
    const double t = k * p.dtUsed();
    EXPECT_NEAR(sim.basePosition(5).y() - rest.y(),
                p.amplitude * (1 - std::cos(2 * pi * p.frequency * t)), 1e-12);
    EXPECT_NEAR(sim.baseVelocity(),
                2 * pi * p.frequency * p.amplitude * std::sin(2 * pi * p.frequency * t), 1e-12);
  }
  EXPECT_EQ(sim.basePosition(5).y(), rest.y()) << "back at its lowest point after a whole cycle";
}

// Two grains approaching head-on at relative speed v in contact (r = sigma): one step moves the
// pair by v dt / sigma. The stop comes exactly above step_limit, with its tag; 0 disables it.
TEST(Integrator, StepLimitStopsAnUnresolvedContact)
{
  const auto approach = [](double v, double stepLimit) {
    Scene scene = freeScene(20.0);
    scene.grains.add(1, Vector2d(5.0, 5.0), Vector2d(0.5 * v, 0.0), 0.0, 1.0, 1.0);
    scene.grains.add(2, Vector2d(6.0, 5.0), Vector2d(-0.5 * v, 0.0), 0.0, 1.0, 1.0);
    IntegratorSettings settings{0.005, 0.3, 0.7, stepLimit};
    Simulation sim(scene, noForceField(0.0), stillBase, settings);
    sim.setup();
  };
  // 0.15 sigma per step at dt = 0.005 is v = 30
  EXPECT_NO_THROW(approach(29.9, 0.15));
  try {
    approach(30.1, 0.15);
    FAIL() << "v dt = 0.1505 sigma must exceed step_limit 0.15";
  } catch (const InstabilityError &e) {
    EXPECT_EQ(e.tag(), "step_limit");
    EXPECT_NE(std::string(e.what()).find("grain 1 and grain 2"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(approach(100.0, 0.0));
}
