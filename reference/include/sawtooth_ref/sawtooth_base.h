// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// Geometry of the base (sawtooth, flat row, mirrored teeth) and its prescribed vertical motion.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "sawtooth_ref/defaults.h"

namespace sawtooth_ref {

struct ToothProfile {
  double width = 90.0;  // L
  int teeth = 20;       // s
  double gentle = 0.99; // peak at x = k w + gentle w
  double height = 2.0;
  double spacing = 0.165;
};

// Disk centres on the sawtooth polyline, tooth by tooth from x = 0: per tooth the valley, the
// interior points of the gentle edge, the peak, the interior points of the steep edge.  Each
// edge is cut into edgeIntervals(length, spacing) equal intervals, so valleys and peaks carry a
// disk.
std::vector<Eigen::Vector2d> sawtoothCentres(const ToothProfile &profile);

// A flat row at y = 0 with edgeIntervals(width, spacing) equal intervals.
std::vector<Eigen::Vector2d> flatCentres(double width, double spacing);

// round(length/spacing), at least one: an edge of zero length still has its end points.
long edgeIntervals(double length, double spacing);

// The largest distance between neighbouring disk centres on the profile (on the edge whose
// rounding stretches the spacing most).
double largestDiskSpacing(const ToothProfile &profile);

// x -> L - x, folded back into [0, L): steep edges on the left.
std::vector<Eigen::Vector2d> mirrored(std::vector<Eigen::Vector2d> centres, double width);

// y_base(t) = A (1 - cos 2 pi f t), v_base = 2 pi f A sin 2 pi f t, at t = step dt with
// dt = 1/(f N): the phase is taken as 2 pi (step mod N)/N so whole cycles are exact minima.
struct BaseMotion {
  double amplitude = defaults::amplitude;
  double frequency = defaults::frequency;
  long stepsPerCycle = defaults::stepsPerCycle;

  double offset(long step) const;
  double velocity(long step) const;
};

} // namespace sawtooth_ref
