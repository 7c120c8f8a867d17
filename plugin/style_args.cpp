// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* Argument checking for the sawtooth styles (see style_args.h). */

#include "style_args.h"

#include "error.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <utility>
#include <vector>

using namespace LAMMPS_NS;

namespace Sawtooth {

static std::string bound(double x)
{
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[32];
  snprintf(buf, sizeof(buf), "%.15g", x);
  return buf;
}

std::string Range::str() const
{
  return std::string(lo_open ? "(" : "[") + bound(lo) + ", " + bound(hi) + (hi_open ? ")" : "]");
}

bool Range::contains(double x) const
{
  if (lo_open ? !(x > lo) : !(x >= lo)) return false;
  if (hi_open ? !(x < hi) : !(x <= hi)) return false;
  return true;
}

static size_t digits(const char *text, size_t &k)
{
  const size_t first = k;
  while (text[k] >= '0' && text[k] <= '9') k++;
  return k - first;
}

static void sign(const char *text, size_t &k)
{
  if (text[k] == '+' || text[k] == '-') k++;
}

bool decimal_integer(const char *text, long long &value)
{
  if (!text) return false;
  size_t k = 0;
  sign(text, k);
  if (digits(text, k) == 0 || text[k] != '\0') return false;
  errno = 0;
  value = std::strtoll(text, nullptr, 10);
  return errno == 0;
}

bool decimal_real(const char *text, double &value)
{
  if (!text) return false;
  size_t k = 0;
  sign(text, k);
  size_t n = digits(text, k);
  if (text[k] == '.') n += digits(text, ++k);
  if (n == 0) return false;
  if (text[k] == 'e' || text[k] == 'E') {
    sign(text, ++k);
    if (digits(text, k) == 0) return false;
  }
  if (text[k] != '\0') return false;
  value = std::strtod(text, nullptr);
  return true;
}

double real_arg(Error *error, const std::string &command, const std::string &name, const char *text,
                const Range &range)
{
  double x = 0.0;
  if (!decimal_real(text, x) || !std::isfinite(x) || !range.contains(x))
    error->all(FLERR,
               command + ": " + name + " = " + (text ? text : "(missing)") +
                   " is not allowed; it must be a finite number in " + range.str());
  return x;
}

std::string stop_tag(const std::string &message)
{
  const size_t close = message.find(']');
  if (message.empty() || message[0] != '[' || close == std::string::npos) return "error";
  return message.substr(1, close - 1);
}

// Few listeners (one per fix flow/strata), added and removed outside the time steps.
static std::vector<std::pair<StopListener, void *>> &listeners()
{
  static std::vector<std::pair<StopListener, void *>> list;
  return list;
}

void add_stop_listener(StopListener listener, void *owner)
{
  listeners().emplace_back(listener, owner);
}

void remove_stop_listener(void *owner)
{
  auto &list = listeners();
  for (size_t k = list.size(); k-- > 0;)
    if (list[k].second == owner) list.erase(list.begin() + (long) k);
}

static void tell_listeners(const std::string &message, bool collective)
{
  const auto list = listeners();    // a listener may remove itself
  for (const auto &l : list) l.first(l.second, message, collective);
}

void stop_one(Error *error, const std::string &file, int line, const std::string &message)
{
  tell_listeners(message, false);
  fprintf(stderr, "ERROR: %s\n", message.c_str());
  fflush(stderr);
  error->one(file, line, message);
}

void stop_all(Error *error, const std::string &file, int line, const std::string &message)
{
  tell_listeners(message, true);
  error->all(file, line, message);
}

long integer_arg(Error *error, const std::string &command, const std::string &name,
                 const char *text, long lo, long hi)
{
  long long n = 0;
  if (!decimal_integer(text, n) || n < lo || n > hi)
    error->all(FLERR,
               command + ": " + name + " = " + (text ? text : "(missing)") +
                   " is not allowed; it must be an integer in [" + std::to_string(lo) + ", " +
                   std::to_string(hi) + "]");
  return (long) n;
}

}    // namespace Sawtooth
