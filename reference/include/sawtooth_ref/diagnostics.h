// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// What a run's state says besides its forces: energies and momentum (for the tests of the
// integrator), and the reports of the stops, which name the atoms that caused them.
#pragma once

#include <Eigen/Core>

#include "sawtooth_ref/integrator.h"

namespace sawtooth_ref {

// Translational + rotational (uniform disks), grains only.
double kineticEnergy(const Simulation &sim);
// The shifted LJ energies of the listed pairs in contact + m g y of every grain.
double potentialEnergy(const Simulation &sim);
// Sum of m v over the grains.
Eigen::Vector2d momentum(const Simulation &sim);

// The stops of the integrator, each an InstabilityError with its tag and a message naming the
// step, the atoms and their values. They search the state for the culprit, so they are only
// called once a step's branch-free test has seen that one exists. A state that is not finite
// is always reported as non_finite, whichever test saw it first.
// overlap_limit: the listed pair closest relative to its sigma_ij.
[[noreturn]] void reportOverlap(const Simulation &sim);
// step_limit: the pair in contact that one step moves furthest along its normal, in sigma_ij.
[[noreturn]] void reportStepLimit(const Simulation &sim);
// lost_grains: the first grain outside the box (or not finite) during the drift of step `step`.
[[noreturn]] void reportLostGrain(const Simulation &sim, long step);
// non_finite: the first grain with a non-finite x, v, omega, force or torque.
[[noreturn]] void reportNonFinite(const Simulation &sim);

} // namespace sawtooth_ref
