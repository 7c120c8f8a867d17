// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// Minimal JSON formatting helpers for the run summary (numbers round-trip exactly).
#pragma once

#include <optional>
#include <string>

namespace sawtooth_ref {

// Shortest of %.15g/%.17g that reads back to the same double; "null" for NaN or infinity.
std::string jsonNumber(double value);
std::string jsonNumber(std::optional<double> value);
std::string jsonString(const std::string &text);

} // namespace sawtooth_ref
