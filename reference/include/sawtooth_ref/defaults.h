// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// The paper's values (docs/model.md), written once: the command line's defaults (Params) and the
// defaults of the inner structs (contact coefficients, force field, base motion, integrator) all
// take them from here, so they cannot drift apart (the deck's are compared with --help by
// tests/engines/test_shared_defaults.py).
#pragma once

namespace sawtooth_ref::defaults {

inline constexpr double frequency = 0.5; // f
inline constexpr double amplitude = 1.0; // A
inline constexpr double gravity = 5.0;   // g
inline constexpr double eps = 1.0;
inline constexpr double gammaN = 5.0;
inline constexpr double gammaS = 5.0;
inline constexpr double mu = 0.5;
inline constexpr double dt = 0.005;
inline constexpr double skin = 0.6; // neighbour-list skin: speed only (docs/glossary.md)
inline constexpr double overlapLimit = 0.7;
inline constexpr double stepLimit = 0.15;
// N = round(1/(f dt)) at the defaults
inline constexpr long stepsPerCycle = static_cast<long>(1.0 / (frequency * dt) + 0.5);

} // namespace sawtooth_ref::defaults
