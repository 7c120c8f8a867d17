// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* How the sawtooth styles write their result files: whole, through a temporary file and a
   rename, and with JSON numbers that read back as the doubles they are. */

#ifndef SAWTOOTH_OUTPUT_FILES_H
#define SAWTOOTH_OUTPUT_FILES_H

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <unistd.h>

namespace Sawtooth {

// Keys stay in the order they are written.
using Json = nlohmann::ordered_json;

// Written whole to a temporary file, then renamed: a reader never sees a half-written file. The
// temporary name is the process's own: a stopping rank may write while rank 0 does.
inline bool write_atomically(const std::string &path, const std::string &bytes)
{
  const std::string tmp = path + ".tmp" + std::to_string(getpid());
  FILE *fp = fopen(tmp.c_str(), "wb");
  if (!fp) return false;
  const bool written = fwrite(bytes.data(), 1, bytes.size(), fp) == bytes.size();
  return (fclose(fp) == 0) && written && rename(tmp.c_str(), path.c_str()) == 0;
}

// null for NaN or infinity; a whole number as the integer it is; any other value in nlohmann's
// shortest form that reads back as the same double.
inline Json json_number(double x)
{
  constexpr double EXACT_INTEGERS = 9007199254740992.0;    // 2^53: every integer below is a double
  if (!std::isfinite(x)) return nullptr;
  const bool negative_zero = x == 0.0 && std::signbit(x);
  if (x == std::trunc(x) && std::fabs(x) < EXACT_INTEGERS && !negative_zero) return (int64_t) x;
  return x;
}

}    // namespace Sawtooth

#endif
