// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// Building the paper's initial state: base disks on the profile, grains on a grid above it.
#include "sawtooth_ref/scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>
#include <stdexcept>

#include "sawtooth_ref/sawtooth_base.h"

namespace sawtooth_ref {

namespace {
constexpr double pi = 3.14159265358979323846;
// the box's bottom, below the valley line: no grain goes below the base
constexpr double boxBottom = -5.0;
constexpr double maxBaseDisks = 1e7;
constexpr double maxBoxHeight = 1e9;
} // namespace

void Grains::add(long atomId, const Eigen::Vector2d &position, const Eigen::Vector2d &velocity,
                 double angularVelocity, double d, double m, int ix)
{
  id.push_back(atomId);
  x.push_back(position);
  v.push_back(velocity);
  omega.push_back(angularVelocity);
  diameter.push_back(d);
  mass.push_back(m);
  image.push_back(ix);
}

std::vector<AtomRef> atomsInIdOrder(const Grains &grains, const BaseDisks &base)
{
  std::vector<AtomRef> order;
  for (std::size_t i = 0; i < grains.size(); ++i)
    order.push_back({grains.id[i], false, i});
  for (std::size_t b = 0; b < base.size(); ++b)
    order.push_back({base.id[b], true, b});
  std::sort(order.begin(), order.end());
  return order;
}

double unitUniform(std::uint64_t bits)
{
  return static_cast<double>(bits >> 11) * 0x1.0p-53;
}

namespace {

ToothProfile toothProfile(const Params &p)
{
  ToothProfile profile;
  profile.width = p.width;
  profile.teeth = p.teeth;
  profile.gentle = p.base == BaseShape::Symmetric ? 0.5 : p.gentle;
  profile.height = p.toothHeight;
  profile.spacing = p.baseSpacing;
  return profile;
}

// The base's disk count, in doubles: a huge width or a tiny spacing asks for more disks than any
// integer holds, and the count is checked before any disk is placed.
double baseDiskCount(const Params &p)
{
  const auto intervals = [&](double length) {
    return std::max(1.0, std::round(length / p.baseSpacing));
  };
  if (p.base == BaseShape::Flat) return intervals(p.width);
  const ToothProfile profile = toothProfile(p);
  const double w = profile.width / profile.teeth;
  const auto edge = [&](double run) {
    return std::sqrt(run * run + profile.height * profile.height);
  };
  return profile.teeth *
         (intervals(edge(profile.gentle * w)) + intervals(edge((1.0 - profile.gentle) * w)));
}

// The sizes the scene would have, refused before anything is made when a parameter makes them
// absurd (the same limits as inputs/parameters.lmp), naming the parameters they come from.
void checkSizes(const Params &p)
{
  std::ostringstream msg;
  const double disks = baseDiskCount(p);
  if (!(disks < maxBaseDisks)) {
    msg << "options --width " << p.width
        << (p.base == BaseShape::Flat ? "" : ", --s " + std::to_string(p.teeth))
        << " and --base_spacing " << p.baseSpacing << ": the base would have " << disks
        << " disks; allowed: fewer than " << maxBaseDisks;
    throw UsageError(msg.str());
  }
  if (!p.yTop && !(p.gravity > 0.0))
    throw UsageError("option --g: value '0': a scene built on the grid needs g > 0 for the top "
                     "of its box (without gravity a grain thrown up never comes back); allowed: "
                     "g > 0, or --y_top, or --from_data");
  const double height = (p.yTop ? *p.yTop : p.defaultTop()) - boxBottom;
  if (!(height < maxBoxHeight)) {
    if (p.yTop)
      msg << "option --y_top: value '" << *p.yTop << "': a box " << height << " high";
    else
      msg << "options --h " << p.layers << ", --A " << p.amplitude << ", --f " << p.frequency
          << ", --g " << p.gravity << " and --tooth_height " << p.toothHeight
          << ": the box's top tooth_height + 2 A + 3 h + 2 (2 pi f A)^2/g + 20 makes it " << height
          << " high";
    msg << "; allowed: below " << maxBoxHeight;
    throw UsageError(msg.str());
  }
}

// Degenerate bases: refused when they are no sawtooth of disks, warned about when the grains
// cannot follow the teeth (the same rules as inputs/parameters.lmp).
void checkBase(const Params &p)
{
  const double w = p.width / p.teeth;
  const double spacing = p.base == BaseShape::Flat ? p.width / edgeIntervals(p.width, p.baseSpacing)
                                                   : largestDiskSpacing(toothProfile(p));
  std::ostringstream msg;
  if (p.base != BaseShape::Flat && w < p.baseDiameter) {
    msg << "options --width " << p.width << " and --s " << p.teeth
        << ": the tooth width width/s = " << w
        << " is narrower than a base disk (base_d = " << p.baseDiameter
        << "): no tooth; allowed: width/s >= base_d";
    throw UsageError(msg.str());
  }
  if (spacing - p.baseDiameter >= p.dmin) {
    msg << "option --base_spacing " << p.baseSpacing << ": neighbouring base disks are "
        << spacing - p.baseDiameter
        << " apart (spacing - base_d), so grains of diameter dmin = " << p.dmin
        << " fall between them; allowed: spacing - base_d < dmin";
    throw UsageError(msg.str());
  }
  if (p.base != BaseShape::Flat && w < p.dmax)
    std::fprintf(stderr,
                 "sawtooth-ref: warning: the tooth width width/s = %g is below the largest "
                 "grain (dmax = %g): grains cannot enter the valleys, the base acts as a rough "
                 "flat one\n",
                 w, p.dmax);
}

} // namespace

Scene buildScene(const Params &p)
{
  checkSizes(p);
  checkBase(p);
  Scene scene;
  std::vector<Eigen::Vector2d> centres = p.base == BaseShape::Flat
                                             ? flatCentres(p.width, p.baseSpacing)
                                             : sawtoothCentres(toothProfile(p));
  if (p.mirror) centres = mirrored(std::move(centres), p.width);

  const long columns = static_cast<long>(std::floor(p.width + 1e-9));
  const long grainCount = columns * p.layers;
  if (columns < 1)
    throw UsageError("option --width: value '" + std::to_string(p.width) +
                     "' leaves no room for a grain column; allowed: width >= 1");

  double baseTop = 0.0;
  for (const Eigen::Vector2d &c : centres)
    baseTop = std::max(baseTop, c.y());

  // Grains first (ids 1..n, row by row, x increasing), then base disks.
  std::mt19937_64 rng(p.seed);
  const double yRow0 = baseTop + 0.5 * p.baseDiameter + 0.5 * p.dmax + 0.01;
  for (long row = 0; row < p.layers; ++row) {
    for (long column = 0; column < columns; ++column) {
      const double d = p.dmin + (p.dmax - p.dmin) * unitUniform(rng());
      const double angle = 2.0 * pi * unitUniform(rng());
      const long id = row * columns + column + 1;
      scene.grains.add(id, Eigen::Vector2d(0.5 + column, yRow0 + row),
                       Eigen::Vector2d(std::cos(angle), std::sin(angle)), 0.0, d, d * d);
    }
  }
  for (std::size_t b = 0; b < centres.size(); ++b) {
    scene.base.id.push_back(grainCount + 1 + static_cast<long>(b));
    scene.base.rest.push_back(centres[b]);
    scene.base.diameter.push_back(p.baseDiameter);
    scene.base.mass.push_back(p.baseDiameter * p.baseDiameter);
  }

  scene.box.xlo = 0.0;
  scene.box.length = p.width;
  scene.valleyY = 0.0;
  scene.box.yLow = scene.valleyY + boxBottom;
  scene.box.yHigh = p.yTop ? *p.yTop : p.defaultTop();
  if (scene.box.yHigh <= yRow0 + p.layers)
    throw UsageError("option --y_top: value '" + std::to_string(scene.box.yHigh) +
                     "' is out of range; allowed: above the initial grains' top row + 1 = " +
                     std::to_string(yRow0 + p.layers));
  return scene;
}

} // namespace sawtooth_ref
