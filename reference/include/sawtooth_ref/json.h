// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// The kernel's JSON, through nlohmann::json: the value type and the two rules its files follow.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace sawtooth_ref {

// Keys stay in the order they are written, so summary.json reads like the LAMMPS side's.
using Json = nlohmann::ordered_json;

// null for NaN or infinity. An integral value is written as the integer it is (90, not 90.0),
// as the LAMMPS side writes the deck's values, so that both read back as the same type; any
// other value in nlohmann's shortest form that reads back as the same double.
inline Json jsonNumber(double value)
{
  constexpr double exactIntegers = 9007199254740992.0; // 2^53: every integer below is a double
  if (!std::isfinite(value)) return nullptr;
  const bool negativeZero = value == 0.0 && std::signbit(value);
  if (value == std::trunc(value) && std::fabs(value) < exactIntegers && !negativeZero)
    return static_cast<std::int64_t>(value);
  return value;
}

inline Json jsonNumber(std::optional<double> value)
{
  return value ? jsonNumber(*value) : Json(nullptr);
}

// Pure ASCII text: everything beyond ASCII as \uXXXX (UTF-16 pairs above U+FFFF), bytes that are
// not UTF-8 as U+FFFD, so any input (a path, a host name) gives valid JSON.
inline std::string jsonText(const Json &value, int indent = -1)
{
  return value.dump(indent, ' ', true, Json::error_handler_t::replace);
}

} // namespace sawtooth_ref
