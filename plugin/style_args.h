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
inline Range non_negative() { return {0.0, INF, false, true}; }
inline Range positive() { return {0.0, INF, true, true}; }

// A finite real in range, or error->all("<command>: <name> = <text> ...").
double real_arg(LAMMPS_NS::Error *error, const std::string &command, const std::string &name,
                const char *text, const Range &range);

// error->one, after writing the message to this rank's stderr: error->one alone writes only on
// rank 0 and, in a LAMMPS built with exceptions, leaves it in a buffer that MPI_Abort discards.
[[noreturn]] void stop_one(LAMMPS_NS::Error *error, const std::string &file, int line,
                           const std::string &message);

// An integer in [lo, hi], or error->all naming it.
long integer_arg(LAMMPS_NS::Error *error, const std::string &command, const std::string &name,
                 const char *text, long lo, long hi);

}    // namespace Sawtooth

#endif
