// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* Argument checking shared by the sawtooth styles: every bad value stops LAMMPS with a message
   that names the command, the argument, the value and the allowed range. */

#ifndef SAWTOOTH_STYLE_ARGS_H
#define SAWTOOTH_STYLE_ARGS_H

#include <limits>
#include <string>

namespace LAMMPS_NS {
class Error;
}

namespace Sawtooth {

struct Range {
  double lo, hi;
  bool lo_open, hi_open;
  std::string str() const;
  bool contains(double x) const;
};

constexpr double INF = std::numeric_limits<double>::infinity();
inline Range non_negative()
{
  return {0.0, INF, false, true};
}
inline Range positive()
{
  return {0.0, INF, true, true};
}

// Text that spells a decimal integer, [+-]?[0-9]+ (no hexadecimal, fraction, exponent, blank or
// separator), and its value; false for any other text or one beyond the range of long long.
bool decimal_integer(const char *text, long long &value);
// Text that spells a decimal number, [+-]?(digits[.digits] | .digits)([eE][+-]?digits)? (no
// hexadecimal, inf or nan), and its value (infinite when it overflows a double).
bool decimal_real(const char *text, double &value);

// A finite real in range, or error->all("<command>: <name> = <text> ...").
double real_arg(LAMMPS_NS::Error *error, const std::string &command, const std::string &name,
                const char *text, const Range &range);

// A run stops on a physics fault with a message that starts with a machine-readable tag in
// brackets, e.g. "[step_limit] pair gran/lj: ...", so that a harness can classify the stop from
// the ERROR line or the summary without guessing from the wording. The tags both engines use:
//   step_limit, overlap_limit, non_finite, lost_grains (physics); signal, io_error, busy, control
//   (the run's end from outside: fix flow/strata).
// "error" is the tag of a message that carries none.
std::string stop_tag(const std::string &message);

// Called with the message just before a run is stopped (e.g. fix flow/strata marks its summary
// as stopped): on the one rank that stops it, or on every rank (collective); remove_stop_listener
// drops every listener of that owner.
using StopListener = void (*)(void *owner, const std::string &message, bool collective);
void add_stop_listener(StopListener listener, void *owner);
void remove_stop_listener(void *owner);

// error->one, after telling the stop listeners and writing the message to this rank's stderr:
// error->one alone writes only on rank 0 and, in a LAMMPS built with exceptions, leaves it in a
// buffer that MPI_Abort discards.
[[noreturn]] void stop_one(LAMMPS_NS::Error *error, const std::string &file, int line,
                           const std::string &message);
// error->all (every rank calls it), after telling the stop listeners.
[[noreturn]] void stop_all(LAMMPS_NS::Error *error, const std::string &file, int line,
                           const std::string &message);

// A decimal integer in [lo, hi], or error->all naming it.
long integer_arg(LAMMPS_NS::Error *error, const std::string &command, const std::string &name,
                 const char *text, long lo, long hi);

}    // namespace Sawtooth

#endif
