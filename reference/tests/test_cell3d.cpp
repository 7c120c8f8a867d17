// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// The 3D cell's walls and rods against analytic values (a sphere pressed on a wall feels the LJ
// force of sigma/2 along the wall's normal; a sphere rolling without slip on a wall that moves
// with it feels no friction), and the cell's scene and integration (depths, the slab's plane).
#include <gtest/gtest.h>

#include <cmath>

#include "sawtooth_ref/cell3d.h"
#include "sawtooth_ref/contact3d.h"

using namespace sawtooth_ref;
using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

using Full = Variant<true, true, ArmRule::Contact>;
using RadiusArms = Variant<true, true, ArmRule::Radius>;

const ContactCoeffs paperLaw{1.0, 5.0, 5.0, 0.5};

double lj(double r, double sigma)
{
  return 48.0 / r * (std::pow(sigma / r, 12) - 0.5 * std::pow(sigma / r, 6));
}

// One sphere (and rods, if any) in a cell without gravity, its forces set up at t = 0.
CellSimulation cellOf(const Spheres &grains, const CellGeometry &cell, BaseDisks base = {},
                      double gravity = 0.0)
{
  CellScene scene;
  scene.grains = grains;
  scene.base = std::move(base);
  scene.box = Box{0.0, 20.0, -5.0, 50.0};
  scene.cell = cell;
  CellForceField field{paperLaw, paperLaw, ArmRule::Contact, gravity};
  return CellSimulation(scene, field, BaseMotion{0.0, 0.5, 400}, IntegratorSettings{});
}

Spheres oneSphere(const Vector3d &x, const Vector3d &v, const Vector3d &w, double d)
{
  Spheres s;
  const double m = d * d * d;
  s.add(1, x, v, w, d, m, m * d * d / 10.0);
  return s;
}

} // namespace

TEST(CellWalls, ASpherePressedOnAWallFeelsTheLjForceOfHalfItsDiameterAlongTheNormal)
{
  const double d = 0.93;
  for (const double side : {-1.0, 1.0}) // the wall at z = -gap/2, then at +gap/2
    for (const double overlap : {0.9, 0.97, 1.05, 1.12}) {
      const double r = overlap * 0.5 * d;
      const Vector3d normal(0.0, 0.0, -side); // from the wall towards the centre
      const PairForce3 f = wallForce3<Full>(r, normal, Vector3d::Zero(), Vector3d::Zero(),
                                            Vector3d::Zero(), d, paperLaw);
      EXPECT_NEAR((f.onI - lj(r, 0.5 * d) * normal).norm(), 0.0, 1e-12 * (1.0 + lj(r, 0.5 * d)));
      // the same through the cell: a sphere that far from that wall, at rest
      const CellGeometry cell{CellKind::Walls, 4.0, 1};
      CellSimulation sim = cellOf(
          oneSphere(Vector3d(3.0, 10.0, side * (2.0 - r)), Vector3d::Zero(), Vector3d::Zero(), d),
          cell);
      sim.setup();
      EXPECT_NEAR((sim.grainForces()[0] - lj(r, 0.5 * d) * normal).norm(), 0.0,
                  1e-12 * (1.0 + lj(r, 0.5 * d)));
    }
}

TEST(CellWalls, NoForceBeyondTheCutoffOfHalfTheDiameter)
{
  const double d = 1.0, r = 1.0001 * std::pow(2.0, 1.0 / 6.0) * 0.5 * d;
  CellSimulation sim = cellOf(oneSphere(Vector3d(3.0, 10.0, -2.0 + r), Vector3d(0.3, 0.0, -0.1),
                                        Vector3d(1.0, 2.0, 3.0), d),
                              CellGeometry{CellKind::Walls, 4.0, 1});
  sim.setup();
  EXPECT_EQ(sim.grainForces()[0].norm(), 0.0);
  EXPECT_EQ(sim.grainTorques()[0].norm(), 0.0);
}

TEST(CellWalls, ASphereRollingWithoutSlipOnAMovingWallFeelsNoFriction)
{
  const double d = 0.95, r = 0.97 * 0.5 * d;
  const Vector3d normal(0.0, 0.0, 1.0); // the wall at z = -gap/2, the sphere above it
  const Vector3d wall(0.0, 1.3, 0.0);   // the wall moves with the base
  const Vector3d spin(0.7, -1.1, 0.4);
  // the material point at the contact (arm a_i = r along -n, radius arms d/2) moves with the
  // wall: v = v_wall - w x (-a n)
  for (const bool contactArms : {true, false}) {
    const double arm = contactArms ? r : 0.5 * d;
    const Vector3d v = wall - spin.cross(-arm * normal);
    const PairForce3 f = contactArms
                             ? wallForce3<Full>(r, normal, v, wall, spin, d, paperLaw)
                             : wallForce3<RadiusArms>(r, normal, v, wall, spin, d, paperLaw);
    EXPECT_NEAR((f.onI - lj(r, 0.5 * d) * normal).norm(), 0.0, 1e-12);
    EXPECT_NEAR(f.torqueI.norm(), 0.0, 1e-12);
    // sliding instead: the friction opposes the slip and is capped at mu |F_n|
    const Vector3d slip(0.2, -0.1, 0.0);
    const PairForce3 g = contactArms
                             ? wallForce3<Full>(r, normal, v + slip, wall, spin, d, paperLaw)
                             : wallForce3<RadiusArms>(r, normal, v + slip, wall, spin, d, paperLaw);
    const Vector3d tangential = g.onI - g.onI.dot(normal) * normal;
    const double expected = std::min(0.5 * lj(r, 0.5 * d), 5.0 * slip.norm());
    EXPECT_NEAR((tangential + expected * slip.normalized()).norm(), 0.0, 1e-12);
    EXPECT_NEAR((g.torqueI - (-arm * normal).cross(tangential)).norm(), 0.0, 1e-12);
  }
}

TEST(CellRods, ARodPushesInThePlaneWhateverTheDepth)
{
  const double d = 0.91, rodD = 0.33, sigma = 0.5 * (d + rodD);
  const Vector2d rod(5.0, 2.0);
  const Vector2d n = Vector2d(0.6, 0.8);
  const double r = 0.95 * sigma;
  BaseDisks base;
  base.id = {2};
  base.rest = {rod};
  base.diameter = {rodD};
  base.mass = {rodD * rodD};
  for (const double z : {-1.3, 0.0, 0.8}) {
    const Vector3d x(rod.x() + r * n.x(), rod.y() + r * n.y(), z);
    CellSimulation sim = cellOf(oneSphere(x, Vector3d::Zero(), Vector3d::Zero(), d),
                                CellGeometry{CellKind::Periodic, 4.0, 1}, base);
    sim.setup();
    const Vector3d expected = lj(r, sigma) * Vector3d(n.x(), n.y(), 0.0);
    EXPECT_NEAR((sim.grainForces()[0] - expected).norm(), 0.0, 1e-12 * expected.norm());
    std::vector<Vector3d> reaction, torque;
    sim.baseReactions(reaction, torque);
    EXPECT_NEAR((reaction[0] + expected).norm(), 0.0, 1e-12 * expected.norm());
  }
}

TEST(CellSlab, SpheresOfTheSlabStayInThePlane)
{
  // two disks in contact along a slanted line, spinning, with gravity: no force, torque or
  // motion across the slab, however long they move
  Spheres s;
  const double m = 0.81;
  s.add(1, Vector3d(3.0, 3.0, 0.0), Vector3d(0.4, -0.3, 0.0), Vector3d(0.0, 0.0, 2.0), 0.9, m,
        m * 0.81 / 8.0);
  s.add(2, Vector3d(3.6, 3.7, 0.0), Vector3d(-0.2, 0.1, 0.0), Vector3d(0.0, 0.0, -1.0), 0.9, m,
        m * 0.81 / 8.0);
  CellSimulation sim = cellOf(s, CellGeometry{CellKind::Slab, 1.05, 1}, {}, 5.0);
  sim.setup();
  double moved = 0.0;
  for (int k = 0; k < 200; ++k) {
    sim.step();
    for (std::size_t i = 0; i < 2; ++i) {
      const Spheres &g = sim.grains();
      EXPECT_EQ(g.x[i].z(), 0.0);
      EXPECT_EQ(g.v[i].z(), 0.0);
      EXPECT_EQ(g.omega[i].x(), 0.0);
      EXPECT_EQ(g.omega[i].y(), 0.0);
      moved = std::max(moved, std::abs(g.v[i].y()));
    }
  }
  EXPECT_GT(moved, 1.0); // they fell
}

TEST(CellScene, TheGridHasItsDepthsBetweenTheWallsAndUnitSpeeds)
{
  Params p;
  p.dimension = 3;
  p.layers = 2;
  p.gap = 3.4;
  const CellScene scene = buildCellScene(p);
  const long columns = 90;
  ASSERT_EQ(scene.cell.depths, 3);
  ASSERT_EQ(scene.grains.size(), static_cast<std::size_t>(columns * 2 * 3));
  for (std::size_t i = 0; i < scene.grains.size(); ++i) {
    const int k = static_cast<int>(i % 3);
    EXPECT_NEAR(scene.grains.x[i].z(), -1.7 + (k + 0.5) * 3.4 / 3.0, 1e-12);
    EXPECT_NEAR(scene.grains.v[i].norm(), 1.0, 1e-12);
    const double d = scene.grains.diameter[i];
    EXPECT_DOUBLE_EQ(scene.grains.mass[i], d * d * d);
    EXPECT_DOUBLE_EQ(scene.grains.inertia[i], d * d * d * d * d / 10.0);
  }
  // the directions fill the sphere: every octant is used, and the mean is near zero
  int octants[8] = {};
  Vector3d mean = Vector3d::Zero();
  for (const Vector3d &v : scene.grains.v) {
    ++octants[(v.x() > 0) + 2 * (v.y() > 0) + 4 * (v.z() > 0)];
    mean += v / static_cast<double>(scene.grains.size());
  }
  for (const int count : octants)
    EXPECT_GT(count, 30);
  EXPECT_LT(mean.norm(), 4.0 / std::sqrt(static_cast<double>(scene.grains.size())));
  EXPECT_EQ(scene.base.id.front(), static_cast<long>(scene.grains.size()) + 1);
}
