// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// The base profile as a list of disk centres, and the base's prescribed motion.
#include "sawtooth_ref/sawtooth_base.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace sawtooth_ref {

namespace {

constexpr double pi = 3.14159265358979323846;

// Points from 'from' (included) towards 'to' (excluded), edgeIntervals equal steps.
void appendEdge(const Eigen::Vector2d &from, const Eigen::Vector2d &to, double spacing,
                std::vector<Eigen::Vector2d> &centres)
{
  const long intervals = edgeIntervals((to - from).norm(), spacing);
  for (long k = 0; k < intervals; ++k)
    centres.push_back(from +
                      (to - from) * (static_cast<double>(k) / static_cast<double>(intervals)));
}

// The gentle and the steep edge of one tooth, as vectors.
std::pair<Eigen::Vector2d, Eigen::Vector2d> toothEdges(const ToothProfile &profile)
{
  const double w = profile.width / profile.teeth;
  return {Eigen::Vector2d(profile.gentle * w, profile.height),
          Eigen::Vector2d((1.0 - profile.gentle) * w, -profile.height)};
}

} // namespace

long edgeIntervals(double length, double spacing)
{
  return std::max(1L, std::lround(length / spacing));
}

double largestDiskSpacing(const ToothProfile &profile)
{
  const auto [gentle, steep] = toothEdges(profile);
  return std::max(gentle.norm() / edgeIntervals(gentle.norm(), profile.spacing),
                  steep.norm() / edgeIntervals(steep.norm(), profile.spacing));
}

std::vector<Eigen::Vector2d> sawtoothCentres(const ToothProfile &profile)
{
  std::vector<Eigen::Vector2d> centres;
  const double w = profile.width / profile.teeth;
  for (int k = 0; k < profile.teeth; ++k) {
    const Eigen::Vector2d valley(k * w, 0.0);
    const Eigen::Vector2d peak(k * w + profile.gentle * w, profile.height);
    const Eigen::Vector2d nextValley((k + 1) * w, 0.0);
    appendEdge(valley, peak, profile.spacing, centres);
    appendEdge(peak, nextValley, profile.spacing, centres);
  }
  return centres;
}

std::vector<Eigen::Vector2d> flatCentres(double width, double spacing)
{
  std::vector<Eigen::Vector2d> centres;
  appendEdge(Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(width, 0.0), spacing, centres);
  return centres;
}

std::vector<Eigen::Vector2d> mirrored(std::vector<Eigen::Vector2d> centres, double width)
{
  for (Eigen::Vector2d &c : centres) {
    c.x() = width - c.x();
    if (c.x() >= width) c.x() -= width;
  }
  return centres;
}

double BaseMotion::offset(long step) const
{
  const double phase = 2.0 * pi * static_cast<double>(step % stepsPerCycle) / stepsPerCycle;
  return amplitude * (1.0 - std::cos(phase));
}

double BaseMotion::velocity(long step) const
{
  const double phase = 2.0 * pi * static_cast<double>(step % stepsPerCycle) / stepsPerCycle;
  return 2.0 * pi * frequency * amplitude * std::sin(phase);
}

} // namespace sawtooth_ref
