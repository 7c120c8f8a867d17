// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// Command-line parsing for sawtooth-ref: one table of options drives parsing, help and JSON.
#include "sawtooth_ref/params.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <sstream>

#include "sawtooth_ref/json.h"

namespace sawtooth_ref {

long Params::stepsPerCycle() const
{
  return std::lround(1.0 / (frequency * dt));
}

double Params::dtUsed() const
{
  return 1.0 / (frequency * static_cast<double>(stepsPerCycle()));
}

int Params::levelCount() const
{
  if (nlevels) return *nlevels;
  // The small tolerance keeps exact quotients such as 24/1.2 from rounding up a level.
  return static_cast<int>(std::ceil((toothHeight + 3.0 * layers + 10.0) / levelThickness - 1e-9));
}

long Params::totalSteps() const
{
  return steps ? *steps : cycles * stepsPerCycle();
}

double Params::defaultTop() const
{
  return toothHeight + 2.0 * amplitude + 10.0 * layers + 50.0;
}

namespace {

struct Option {
  std::string name; // canonical spelling, with underscores
  std::string allowed;
  std::function<void(const std::string &)> set;
  std::function<Json()> json;
};

[[noreturn]] void reject(const std::string &name, const std::string &value, const std::string &why,
                         const std::string &allowed)
{
  throw UsageError("option --" + name + ": value '" + value + "' " + why + "; allowed: " + allowed);
}

double toReal(const std::string &name, const std::string &value, const std::string &allowed)
{
  const char *begin = value.c_str();
  char *end = nullptr;
  errno = 0;
  const double x = std::strtod(begin, &end);
  if (value.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(x))
    reject(name, value, "is not a finite number", allowed);
  return x;
}

long long toInteger(const std::string &name, const std::string &value, const std::string &allowed)
{
  const char *begin = value.c_str();
  char *end = nullptr;
  errno = 0;
  const long long k = std::strtoll(begin, &end, 10);
  if (value.empty() || *end != '\0' || errno == ERANGE)
    reject(name, value, "is not an integer", allowed);
  return k;
}

Option real(const std::string &name, double &target, std::function<bool(double)> ok,
            const std::string &allowed)
{
  return {name, allowed,
          [&target, ok, name, allowed](const std::string &value) {
            const double x = toReal(name, value, allowed);
            if (!ok(x)) reject(name, value, "is out of range", allowed);
            target = x;
          },
          [&target] { return jsonNumber(target); }};
}

Option optionalReal(const std::string &name, std::optional<double> &target,
                    std::function<bool(double)> ok, const std::string &allowed)
{
  return {name, allowed + " or auto",
          [&target, ok, name, allowed](const std::string &value) {
            if (value == "auto") {
              target.reset();
              return;
            }
            const double x = toReal(name, value, allowed + " or auto");
            if (!ok(x)) reject(name, value, "is out of range", allowed + " or auto");
            target = x;
          },
          [&target] { return target ? jsonNumber(*target) : Json("auto"); }};
}

template <class Int>
Option integer(const std::string &name, Int &target, long long minimum, const std::string &allowed,
               bool *given = nullptr)
{
  return {name, allowed,
          [&target, minimum, name, allowed, given](const std::string &value) {
            const long long k = toInteger(name, value, allowed);
            if (k < minimum || k > static_cast<long long>(std::numeric_limits<Int>::max()))
              reject(name, value, "is out of range", allowed);
            target = static_cast<Int>(k);
            if (given) *given = true;
          },
          [&target] { return Json(target); }};
}

template <class Int>
Option optionalInteger(const std::string &name, std::optional<Int> &target, long long minimum,
                       const std::string &allowed, bool allowAuto)
{
  const std::string shown = allowAuto ? allowed + " or auto" : allowed;
  return {name, shown,
          [&target, minimum, name, shown, allowAuto](const std::string &value) {
            if (allowAuto && value == "auto") {
              target.reset();
              return;
            }
            const long long k = toInteger(name, value, shown);
            if (k < minimum || k > static_cast<long long>(std::numeric_limits<Int>::max()))
              reject(name, value, "is out of range", shown);
            target = static_cast<Int>(k);
          },
          [&target] { return target ? Json(*target) : Json(nullptr); }};
}

template <class T>
Option choice(const std::string &name, T &target, std::vector<std::pair<std::string, T>> words)
{
  std::string allowed;
  for (const auto &w : words)
    allowed += (allowed.empty() ? "" : " | ") + w.first;
  return {name, allowed,
          [&target, words, name, allowed](const std::string &value) {
            for (const auto &w : words)
              if (w.first == value) {
                target = w.second;
                return;
              }
            reject(name, value, "is not a known choice", allowed);
          },
          [&target, words] {
            for (const auto &w : words)
              if (w.second == target) return Json(w.first);
            return Json(nullptr);
          }};
}

Option text(const std::string &name, std::string &target, const std::string &allowed)
{
  return {name, allowed,
          [&target, name, allowed](const std::string &value) {
            if (value.empty()) reject(name, value, "is empty", allowed);
            target = value;
          },
          [&target] { return target.empty() ? Json(nullptr) : Json(target); }};
}

std::uint64_t seedValue(const std::string &value)
{
  const std::string allowed = "an integer 0 <= seed < 2^64";
  if (value.empty() || value[0] == '-') reject("seed", value, "is out of range", allowed);
  char *end = nullptr;
  errno = 0;
  const unsigned long long k = std::strtoull(value.c_str(), &end, 10);
  if (*end != '\0' || errno == ERANGE) reject("seed", value, "is not an integer", allowed);
  return k;
}

std::vector<Option> optionTable(Params &p)
{
  const auto positive = [](double x) { return x > 0.0; };
  const auto nonNegative = [](double x) { return x >= 0.0; };
  std::vector<Option> table = {
      real("f", p.frequency, positive, "f > 0 (cycles per time unit)"),
      integer("s", p.teeth, 1, "a positive integer number of teeth"),
      integer("h", p.layers, 1, "a positive integer number of grain rows"),
      real("A", p.amplitude, nonNegative, "A >= 0"),
      real("tooth_height", p.toothHeight, positive, "tooth_height > 0"),
      real(
          "gentle", p.gentle, [](double x) { return x >= 0.0 && x <= 1.0; }, "0 <= gentle <= 1"),
      real("width", p.width, positive, "width > 0"),
      real("base_d", p.baseDiameter, positive, "base_d > 0"),
      real("base_spacing", p.baseSpacing, positive, "base_spacing > 0"),
      real("dmin", p.dmin, positive, "dmin > 0 (and dmin <= dmax)"),
      real("dmax", p.dmax, positive, "dmax > 0 (and dmin <= dmax)"),
      real("g", p.gravity, nonNegative, "g >= 0"),
      real("eps", p.eps, positive, "eps > 0"),
      real("gamma_n", p.gammaN, nonNegative, "gamma_n >= 0"),
      real("gamma_s", p.gammaS, nonNegative, "gamma_s >= 0"),
      real("mu", p.mu, nonNegative, "mu >= 0"),
      real("dt", p.dt, positive, "dt > 0"),
      integer("cycles", p.cycles, 1, "a positive integer", &p.cyclesGiven),
      integer("equilibrate", p.equilibrate, 0, "an integer 0 <= equilibrate < cycles"),
      integer("blocks", p.blocks, 1, "a positive integer dividing cycles - equilibrate"),
      real("dz", p.levelThickness, positive, "dz > 0"),
      optionalInteger("nlevels", p.nlevels, 1, "a positive integer", true),
      {"seed", "an integer 0 <= seed < 2^64",
       [&p](const std::string &value) { p.seed = seedValue(value); },
       [&p] { return Json(p.seed); }},
      choice<bool>("strata", p.strata, {{"yes", true}, {"no", false}}),
      choice<ArmRule>("arms", p.arms, {{"contact", ArmRule::Contact}, {"radius", ArmRule::Radius}}),
      real(
          "overlap_limit", p.overlapLimit, [](double x) { return x >= 0.0 && x < 1.0; },
          "0 <= overlap_limit < 1 (0 disables the check)"),
      real(
          "step_limit", p.stepLimit, [](double x) { return x >= 0.0 && x < 1.0; },
          "0 <= step_limit < 1: stop when one step moves a pair in contact by more than "
          "step_limit sigma_ij along its normal (0 disables the check)"),
      choice<BaseShape>("base", p.base,
                        {{"sawtooth", BaseShape::Sawtooth},
                         {"flat", BaseShape::Flat},
                         {"symmetric", BaseShape::Symmetric}}),
      choice<bool>("mirror", p.mirror, {{"no", false}, {"yes", true}}),
      optionalInteger("steps", p.steps, 0, "an integer >= 0", false),
      optionalReal("y_top", p.yTop, positive, "y_top > 0"),
      real("skin", p.skin, positive, "skin > 0 (neighbour-list skin; speed only)"),
      text("out", p.out, "a directory (created if missing)"),
      text("from_data", p.fromData, "a LAMMPS data file (atom_style sphere)"),
      text("write_data", p.writeData, "a file name"),
      text("dump_forces", p.dumpForces, "a file name"),
      text("trajectory", p.trajectory, "a file name"),
      integer("every", p.every, 1, "a positive integer number of steps"),
      choice<bool>("image", p.image, {{"no", false}, {"yes", true}}),
  };
  return table;
}

std::string canonicalName(std::string name)
{
  for (char &c : name)
    if (c == '-') c = '_';
  return name;
}

// Relations between options, checked once all are read.
void checkConsistency(const Params &p)
{
  std::ostringstream msg;
  if (p.dmin > p.dmax) {
    msg << "options --dmin " << p.dmin << " and --dmax " << p.dmax << ": need dmin <= dmax";
    throw UsageError(msg.str());
  }
  if (p.stepsPerCycle() < 1) {
    msg << "options --f " << p.frequency << " and --dt " << p.dt
        << ": steps per cycle round(1/(f dt)) = " << p.stepsPerCycle() << "; need >= 1";
    throw UsageError(msg.str());
  }
  if (p.measuring()) {
    if (p.equilibrate >= p.cycles) {
      msg << "option --equilibrate: value '" << p.equilibrate
          << "' is out of range; allowed: 0 <= equilibrate < cycles = " << p.cycles;
      throw UsageError(msg.str());
    }
    if ((p.cycles - p.equilibrate) % p.blocks != 0) {
      msg << "option --blocks: value '" << p.blocks
          << "' does not divide cycles - equilibrate = " << p.cycles << " - " << p.equilibrate
          << " = " << p.cycles - p.equilibrate << "; allowed: a divisor of cycles - equilibrate";
      throw UsageError(msg.str());
    }
  }
}

} // namespace

Params parseCommandLine(const std::vector<std::string> &args)
{
  Params p;
  std::vector<Option> table = optionTable(p);
  for (std::size_t k = 0; k < args.size(); ++k) {
    const std::string &arg = args[k];
    if (arg == "--help" || arg == "-h") {
      p.help = true;
      continue;
    }
    if (arg.rfind("--", 0) != 0 || arg.size() == 2)
      throw UsageError("unexpected argument '" + arg +
                       "': options are --name value or --name=value");
    std::string name = arg.substr(2), value;
    bool haveValue = false;
    if (const auto eq = name.find('='); eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      haveValue = true;
    }
    name = canonicalName(name);
    Option *option = nullptr;
    for (Option &o : table)
      if (o.name == name) option = &o;
    if (!option) throw UsageError("unknown option --" + name + " (sawtooth-ref --help lists them)");
    if (!haveValue) {
      if (k + 1 >= args.size())
        throw UsageError("option --" + name + " needs a value; allowed: " + option->allowed);
      value = args[++k];
    }
    option->set(value);
  }
  if (!p.help) checkConsistency(p);
  return p;
}

std::string usageText()
{
  Params defaults;
  std::ostringstream out;
  out << "sawtooth-ref: reference kernel for grains on a vibrated sawtooth (Levanon & Rapaport "
         "2001)\n"
         "usage: sawtooth-ref [--name value | --name=value]...   ('-' and '_' are "
         "interchangeable)\n"
         "options (default in brackets):\n";
  for (const Option &o : optionTable(defaults))
    out << "  --" << o.name << "  [" << jsonText(o.json()) << "]  " << o.allowed << "\n";
  out << "  --steps N alone runs N steps without measuring; with --cycles it measures and stops at "
         "N.\n";
  return out.str();
}

Json parametersJson(const Params &params)
{
  Params copy = params;
  Json json = Json::object();
  for (const Option &o : optionTable(copy)) {
    if (o.name == "nlevels")
      json[o.name] = params.levelCount();
    else if (o.name == "gentle" && params.base == BaseShape::Symmetric)
      json[o.name] = jsonNumber(0.5);
    else
      json[o.name] = o.json();
  }
  return json;
}

} // namespace sawtooth_ref
