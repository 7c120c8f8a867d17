/* check_variable NAME int|real RANGE [NAME ...]  or  check_variable NAME choice a,b,c [NAME ...]
   RANGE is an interval such as [1,1000], (0,inf) or [0,1); every bound may be inf or -inf. */

#include "command_check_variable.h"

#include "style_args.h"

#include "error.h"
#include "input.h"
#include "variable.h"

#include <cmath>
#include <cstdlib>
#include <string>

using namespace LAMMPS_NS;

static const char *const USAGE =
    "check_variable NAME int|real|choice RANGE|LIST ..., e.g. check_variable s int [1,1000] "
    "strata choice yes,no";

// Parses "[lo,hi]" with ( ) for open ends; false when malformed.
static bool parse_range(const std::string &text, Sawtooth::Range &r)
{
  if (text.size() < 5) return false;
  const char open = text.front(), close = text.back();
  const size_t comma = text.find(',');
  if ((open != '[' && open != '(') || (close != ']' && close != ')') || comma == std::string::npos)
    return false;
  auto bound = [](const std::string &s, double &x) {
    if (s == "inf") x = Sawtooth::INF;
    else if (s == "-inf") x = -Sawtooth::INF;
    else {
      char *end = nullptr;
      x = strtod(s.c_str(), &end);
      return !s.empty() && *end == '\0';
    }
    return true;
  };
  if (!bound(text.substr(1, comma - 1), r.lo) ||
      !bound(text.substr(comma + 1, text.size() - comma - 2), r.hi))
    return false;
  r.lo_open = open == '(';
  r.hi_open = close == ')';
  return r.lo <= r.hi;
}

void CheckVariable::command(int narg, char **arg)
{
  if (narg == 0 || narg % 3) error->all(FLERR, "Illegal check_variable command: {}", USAGE);
  for (int k = 0; k < narg; k += 3) {
    const std::string name = arg[k], kind = arg[k + 1];
    const char *value = input->variable->retrieve(name.c_str());
    if (!value) error->all(FLERR, "check_variable: deck variable {} is not defined", name);
    if (kind == "choice") {
      const std::string list = std::string(",") + arg[k + 2] + ",";
      if (list.find(std::string(",") + value + ",") == std::string::npos)
        error->all(FLERR, "Deck variable: {} = {} is not allowed; it must be one of {}", name,
                   value, arg[k + 2]);
      continue;
    }
    Sawtooth::Range range;
    if (kind != "int" && kind != "real")
      error->all(FLERR, "check_variable: kind {} for {} must be int, real or choice", kind, name);
    if (!parse_range(arg[k + 2], range))
      error->all(FLERR, "check_variable: range {} for {} is not an interval like [1,10] or (0,inf)",
                 arg[k + 2], name);
    const std::string what = "Deck variable";
    const double x = Sawtooth::real_arg(error, what, name, value, range);
    if (kind == "int" && x != std::floor(x))
      error->all(FLERR, "Deck variable: {} = {} is not allowed; it must be an integer in {}", name,
                 value, range.str());
  }
}
