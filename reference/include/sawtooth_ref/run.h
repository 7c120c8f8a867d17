// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// The whole protocol of one command-line run: scene, setup, cycles, blocks, files.
#pragma once

#include "sawtooth_ref/params.h"

namespace sawtooth_ref {

// Returns the process exit code; throws InstabilityError, UsageError or std::runtime_error.
int runSimulation(const Params &params);

} // namespace sawtooth_ref
