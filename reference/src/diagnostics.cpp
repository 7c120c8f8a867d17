// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// Energies, momentum and the stop reports, read from the integrator's state; none runs while a
// step is stable.
#include "sawtooth_ref/diagnostics.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace sawtooth_ref {

double kineticEnergy(const Simulation &sim)
{
  const Grains &g = sim.grains();
  double e = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double m = g.mass[i];
    const double d = g.diameter[i];
    e += 0.5 * m * g.v[i].squaredNorm();
    e += 0.5 * (m * d * d / 8.0) * g.omega[i] * g.omega[i];
  }
  return e;
}

double potentialEnergy(const Simulation &sim)
{
  const Grains &g = sim.grains();
  const BaseDisks &base = sim.base();
  const double length = sim.box().length;
  const double eps = sim.forceField().law.eps;
  double e = 0.0;
  const NeighbourList &grainPairs = sim.grainPairs();
  for (std::size_t k = 0; k < grainPairs.count; ++k) {
    const PairIndex p = grainPairs.pairs[k];
    Eigen::Vector2d rij = g.x[p.i] - g.x[p.j];
    rij.x() = minimumImage(rij.x(), length);
    const double sigma = 0.5 * (g.diameter[p.i] + g.diameter[p.j]);
    e += ljEnergy(sigma * sigma, rij.squaredNorm(), eps);
  }
  const NeighbourList &basePairs = sim.basePairs();
  for (std::size_t k = 0; k < basePairs.count; ++k) {
    const PairIndex p = basePairs.pairs[k];
    Eigen::Vector2d rib = g.x[p.i] - sim.basePosition(p.j);
    rib.x() = minimumImage(rib.x(), length);
    const double sigma = 0.5 * (g.diameter[p.i] + base.diameter[p.j]);
    e += ljEnergy(sigma * sigma, rib.squaredNorm(), eps);
  }
  for (std::size_t i = 0; i < g.size(); ++i)
    e += g.mass[i] * sim.forceField().gravity * g.x[i].y();
  return e;
}

Eigen::Vector2d momentum(const Simulation &sim)
{
  const Grains &g = sim.grains();
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < g.size(); ++i)
    p += g.mass[i] * g.v[i];
  return p;
}

namespace {

// Calls visit(i, partner id, is a base disk, partner position, partner velocity, partner
// diameter) for every listed pair of grain i.
template <class Visit> void forEachListedPair(const Simulation &sim, Visit &&visit)
{
  const Grains &g = sim.grains();
  const BaseDisks &base = sim.base();
  const NeighbourList &grainPairs = sim.grainPairs();
  for (std::size_t k = 0; k < grainPairs.count; ++k) {
    const PairIndex p = grainPairs.pairs[k];
    visit(p.i, g.id[p.j], false, g.x[p.j], g.v[p.j], g.diameter[p.j]);
  }
  const NeighbourList &basePairs = sim.basePairs();
  for (std::size_t k = 0; k < basePairs.count; ++k) {
    const PairIndex p = basePairs.pairs[k];
    visit(p.i, base.id[p.j], true, sim.basePosition(p.j), Eigen::Vector2d(0.0, sim.baseVelocity()),
          base.diameter[p.j]);
  }
}

std::size_t firstLost(const Grains &g, const Box &box)
{
  std::size_t i = 0;
  while (i + 1 < g.size() && g.x[i].y() >= box.yLow && g.x[i].y() <= box.yHigh &&
         std::isfinite(g.x[i].x()))
    ++i;
  return i;
}

bool finiteState(const Simulation &sim, std::size_t i)
{
  const Grains &g = sim.grains();
  const Eigen::Vector2d &f = sim.grainForces()[i];
  for (const double q : {g.x[i].x(), g.x[i].y(), g.v[i].x(), g.v[i].y(), g.omega[i], f.x(), f.y(),
                         sim.grainTorques()[i]})
    if (!std::isfinite(q)) return false;
  return true;
}

// The first grain whose position, velocity, spin, force or torque is not finite, or the number
// of grains.
std::size_t firstNonFinite(const Simulation &sim)
{
  std::size_t i = 0;
  while (i < sim.grains().size() && finiteState(sim, i))
    ++i;
  return i;
}

// non_finite at step `step`, naming grain i.
[[noreturn]] void nonFiniteStop(const Simulation &sim, std::size_t i, long step)
{
  const Grains &g = sim.grains();
  const Eigen::Vector2d &f = sim.grainForces()[i];
  std::ostringstream msg;
  msg.precision(10);
  msg << "step " << step << ": grain " << g.id[i] << " has a non-finite state: x = " << g.x[i].x()
      << ", y = " << g.x[i].y() << ", v = " << g.v[i].x() << ", " << g.v[i].y()
      << ", omega = " << g.omega[i] << ", f = " << f.x() << ", " << f.y();
  throw InstabilityError("non_finite", msg.str());
}

// A state that is not finite fails the other tests too (a NaN is outside every box, an
// infinite force moves a pair too far): it is named for what it is, before them.
void stopIfNotFinite(const Simulation &sim, long step)
{
  const std::size_t i = firstNonFinite(sim);
  if (i < sim.grains().size()) nonFiniteStop(sim, i, step);
}

} // namespace

void reportOverlap(const Simulation &sim)
{
  stopIfNotFinite(sim, sim.stepIndex());
  const Grains &g = sim.grains();
  double worst = 1e300, r = 0.0, sigma = 0.0;
  std::size_t gi = 0;
  long partner = 0;
  bool withBase = false;
  forEachListedPair(sim, [&](std::size_t i, long id, bool base, const Eigen::Vector2d &other,
                             const Eigen::Vector2d &, double dOther) {
    Eigen::Vector2d rij = g.x[i] - other;
    rij.x() = minimumImage(rij.x(), sim.box().length);
    const double s = 0.5 * (g.diameter[i] + dOther);
    if (rij.norm() / s < worst) {
      worst = rij.norm() / s;
      r = rij.norm();
      sigma = s;
      gi = i;
      partner = id;
      withBase = base;
    }
  });
  std::ostringstream msg;
  msg.precision(10);
  msg << "step " << sim.stepIndex() << ": grain " << g.id[gi] << " and "
      << (withBase ? "base disk " : "grain ") << partner << " at r = " << r
      << " < overlap_limit * sigma_ij = " << sim.settings().overlapLimit << " * " << sigma
      << " (grain at x = " << g.x[gi].x() << ", y = " << g.x[gi].y() << ", v = " << g.v[gi].x()
      << ", " << g.v[gi].y() << "): the time step no longer resolves the contact";
  throw InstabilityError("overlap_limit", msg.str());
}

void reportStepLimit(const Simulation &sim)
{
  stopIfNotFinite(sim, sim.stepIndex());
  const Grains &g = sim.grains();
  const double dt = sim.settings().dt;
  double worst = -1.0, speed = 0.0;
  long a = 0, b = 0;
  bool withBase = false;
  forEachListedPair(sim, [&](std::size_t i, long id, bool base, const Eigen::Vector2d &other,
                             const Eigen::Vector2d &vOther, double dOther) {
    Eigen::Vector2d rij = g.x[i] - other;
    rij.x() = minimumImage(rij.x(), sim.box().length);
    const double sigma = 0.5 * (g.diameter[i] + dOther);
    if (rij.squaredNorm() >= cutoffFactorSq * sigma * sigma) return;
    const double vn = (g.v[i] - vOther).dot(rij) / rij.norm();
    if (std::fabs(vn) * dt / sigma > worst) {
      worst = std::fabs(vn) * dt / sigma;
      speed = std::fabs(vn);
      a = g.id[i];
      b = id;
      withBase = base;
    }
  });
  std::ostringstream msg;
  msg.precision(6);
  msg << "step " << sim.stepIndex() << ": grain " << a << " and "
      << (withBase ? "base disk " : "grain ") << b << " approach or separate at normal speed "
      << speed << ": one step (dt = " << dt << ") moves them by " << worst
      << " sigma_ij, more than step_limit " << sim.settings().stepLimit
      << "; the contact is not resolved and its restitution would be wrong: reduce dt";
  throw InstabilityError("step_limit", msg.str());
}

void reportLostGrain(const Simulation &sim, long step)
{
  stopIfNotFinite(sim, step);
  const Grains &g = sim.grains();
  const Box &box = sim.box();
  const std::size_t i = firstLost(g, box);
  std::ostringstream msg;
  msg.precision(10);
  msg << "step " << step << ": grain " << g.id[i] << " left the box: x = " << g.x[i].x()
      << ", y = " << g.x[i].y() << " (allowed " << box.yLow << " <= y <= " << box.yHigh
      << "), v = " << g.v[i].x() << ", " << g.v[i].y();
  throw InstabilityError("lost_grains", msg.str());
}

void reportNonFinite(const Simulation &sim)
{
  // the integrator's test saw one, so there is a grain to name
  nonFiniteStop(sim, std::min(firstNonFinite(sim), sim.grains().size() - 1), sim.stepIndex());
}

} // namespace sawtooth_ref
