// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// Command-line parsing for sawtooth-ref: one table of options drives parsing, help and JSON.
#include "sawtooth_ref/params.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <algorithm>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <utility>

#include "sawtooth_ref/json.h"

namespace sawtooth_ref {

namespace {
constexpr double pi = 3.14159265358979323846;
}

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
  return static_cast<int>(std::ceil((toothHeight + 3.0 * layers + 10.0) / dz - 1e-9));
}

int Params::depths() const
{
  if (cell == CellKind::Slab) return 1;
  return std::max(1, static_cast<int>(std::floor(gap + 1e-9)));
}

long Params::totalSteps() const
{
  return steps ? *steps : cycles * stepsPerCycle();
}

double Params::defaultTop() const
{
  // The base peaks at speed v = 2 pi f A; a grain it throws up elastically leaves at 2v at
  // most and rises (2v)^2/(2g) above the base's highest point, H + 2A (docs/glossary.md).
  const double peakSpeed = 2.0 * pi * frequency * amplitude;
  const double flight = 2.0 * peakSpeed * peakSpeed / gravity;
  return toothHeight + 2.0 * amplitude + 3.0 * layers + flight + 20.0;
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

bool isDigit(char c)
{
  return c >= '0' && c <= '9';
}

// The digits from text[k] on; k moves past them.
std::size_t skipDigits(const std::string &text, std::size_t &k)
{
  const std::size_t first = k;
  while (k < text.size() && isDigit(text[k]))
    ++k;
  return k - first;
}

void skipSign(const std::string &text, std::size_t &k)
{
  if (k < text.size() && (text[k] == '+' || text[k] == '-')) ++k;
}

// [+-]?[0-9]+: no hexadecimal, no fraction or exponent, no blanks or separators, as the deck
// takes an integer.
bool isDecimalInteger(const std::string &text)
{
  std::size_t k = 0;
  skipSign(text, k);
  return skipDigits(text, k) > 0 && k == text.size();
}

// [+-]?(digits[.digits] | .digits)([eE][+-]?digits)?: the numbers a LAMMPS deck can compute
// with (no hexadecimal, inf or nan).
bool isDecimalReal(const std::string &text)
{
  std::size_t k = 0;
  skipSign(text, k);
  std::size_t digits = skipDigits(text, k);
  if (k < text.size() && text[k] == '.') digits += skipDigits(text, ++k);
  if (digits == 0) return false;
  if (k < text.size() && (text[k] == 'e' || text[k] == 'E')) {
    skipSign(text, ++k);
    if (skipDigits(text, k) == 0) return false;
  }
  return k == text.size();
}

double toReal(const std::string &name, const std::string &value, const std::string &allowed)
{
  if (!isDecimalReal(value)) reject(name, value, "is not a decimal number", allowed);
  errno = 0;
  const double x = std::strtod(value.c_str(), nullptr);
  // a value too small for a double reads as 0 or a subnormal: the range decides
  if (!std::isfinite(x) || (errno == ERANGE && std::fabs(x) >= 1.0))
    reject(name, value, "is not a finite number", allowed);
  return x;
}

long long toInteger(const std::string &name, const std::string &value, const std::string &allowed)
{
  if (!isDecimalInteger(value)) reject(name, value, "is not a decimal integer", allowed);
  errno = 0;
  const long long k = std::strtoll(value.c_str(), nullptr, 10);
  if (errno == ERANGE) reject(name, value, "is out of range", allowed);
  return k;
}

constexpr double inf = std::numeric_limits<double>::infinity();

// An allowed interval, written as the deck's check_variable writes it ("[1, 100000]", "(0, inf)"),
// so that one reading of `sawtooth-ref --help` and of inputs/parameters.lmp compares the two.
struct Range {
  double low, high;
  bool lowOpen, highOpen;

  bool contains(double x) const
  {
    return (lowOpen ? x > low : x >= low) && (highOpen ? x < high : x <= high);
  }
  std::string text(const char *kind) const
  {
    const auto bound = [](double b) {
      if (std::isinf(b)) return std::string(b > 0 ? "inf" : "-inf");
      std::ostringstream out;
      out.precision(17);
      out << b;
      return out.str();
    };
    return std::string(kind) + " in " + (lowOpen ? "(" : "[") + bound(low) + ", " + bound(high) +
           (highOpen ? ")" : "]");
  }
};

constexpr Range positive{0.0, inf, true, true};
constexpr Range nonNegative{0.0, inf, false, true};

// The allowed column of --help: the range, then what else the option must satisfy.
std::string allowedText(const Range &range, const char *kind, const std::string &note)
{
  return range.text(kind) + (note.empty() ? "" : "; " + note);
}

Option real(const std::string &name, double &target, const Range &range,
            const std::string &note = "")
{
  const std::string allowed = allowedText(range, "a real number", note);
  return {name, allowed,
          [&target, range, name, allowed](const std::string &value) {
            const double x = toReal(name, value, allowed);
            if (!range.contains(x)) reject(name, value, "is out of range", allowed);
            target = x;
          },
          [&target] { return jsonNumber(target); }};
}

// A real number, or the word `unset` for a value derived elsewhere (auto; or the name of the
// grains' value a wall's takes, the deck's word for it).
Option optionalReal(const std::string &name, std::optional<double> &target, const Range &range,
                    const std::string &unset = "auto")
{
  const std::string allowed = allowedText(range, "a real number", "") + " or " + unset;
  return {name, allowed,
          [&target, range, name, allowed, unset](const std::string &value) {
            if (value == unset) {
              target.reset();
              return;
            }
            const double x = toReal(name, value, allowed);
            if (!range.contains(x)) reject(name, value, "is out of range", allowed);
            target = x;
          },
          [&target, unset] { return target ? jsonNumber(*target) : Json(unset); }};
}

// An integer in [low, high]; high = inf means as large as Int holds.
template <class Int> bool integerFits(long long k, long long low, double high)
{
  return k >= low && static_cast<double>(k) <= high &&
         static_cast<unsigned long long>(k) <=
             static_cast<unsigned long long>(std::numeric_limits<Int>::max());
}

template <class Int>
Option integer(const std::string &name, Int &target, long long low, double high,
               const std::string &note = "", bool *given = nullptr)
{
  const std::string allowed =
      allowedText({static_cast<double>(low), high, false, std::isinf(high)}, "an integer", note);
  return {name, allowed,
          [&target, low, high, name, allowed, given](const std::string &value) {
            const long long k = toInteger(name, value, allowed);
            if (!integerFits<Int>(k, low, high)) reject(name, value, "is out of range", allowed);
            target = static_cast<Int>(k);
            if (given) *given = true;
          },
          [&target] { return Json(target); }};
}

template <class Int>
Option optionalInteger(const std::string &name, std::optional<Int> &target, long long low,
                       double high, bool allowAuto)
{
  const std::string range =
      allowedText({static_cast<double>(low), high, false, std::isinf(high)}, "an integer", "");
  const std::string shown = allowAuto ? range + " or auto" : range;
  return {name, shown,
          [&target, low, high, name, shown, allowAuto](const std::string &value) {
            if (allowAuto && value == "auto") {
              target.reset();
              return;
            }
            const long long k = toInteger(name, value, shown);
            if (!integerFits<Int>(k, low, high)) reject(name, value, "is out of range", shown);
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

std::vector<Option> optionTable(Params &p)
{
  // The ranges of the shared options are the deck's (inputs/parameters.lmp, docs/glossary.md).
  const Range unit{0.0, 1.0, false, false};      // a fraction
  const Range diameter{0.0, 1.0, true, false};   // the length unit is the largest diameter
  const Range belowOne{0.0, 1.0, false, true};   // a fraction of sigma_ij; 0 disables
  const Range atLeastOne{1.0, inf, false, true}; // one grain column
  std::vector<Option> table = {
      real("f", p.frequency, positive, "cycles per time unit"),
      integer("s", p.teeth, 1, 100000, "number of teeth"),
      integer("h", p.layers, 1, 100000, "rows of the initial grid"),
      real("A", p.amplitude, nonNegative),
      real("tooth_height", p.toothHeight, nonNegative, "0: a flat-topped base"),
      real("gentle", p.gentle, unit),
      real("width", p.width, atLeastOne, "room for one grain column"),
      real("base_d", p.baseDiameter, positive),
      real("base_spacing", p.baseSpacing, positive),
      real("dmin", p.dmin, diameter, "and dmin <= dmax"),
      real("dmax", p.dmax, diameter, "the length unit is the largest diameter; dmin <= dmax"),
      real("g", p.gravity, nonNegative),
      real("eps", p.eps, positive),
      real("gamma_n", p.gammaN, nonNegative),
      real("gamma_s", p.gammaS, nonNegative),
      real("mu", p.mu, nonNegative),
      real("dt", p.dt, positive),
      integer("cycles", p.cycles, 1, 1e8, "", &p.cyclesGiven),
      integer("equilibrate", p.equilibrate, 0, 1e8, "and equilibrate < cycles"),
      integer("blocks", p.blocks, 1, 1e5, "dividing cycles - equilibrate"),
      real("dz", p.dz, positive),
      optionalInteger("nlevels", p.nlevels, 1, 1e5, true),
      integer("seed", p.seed, 1, 9e8, "LAMMPS's generator takes no other"),
      choice<bool>("strata", p.strata, {{"yes", true}, {"no", false}}),
      choice<bool>("field", p.field, {{"no", false}, {"yes", true}}),
      integer("field_nx", p.fieldNx, 1, 10000, "field bins across a tooth"),
      integer("field_nz", p.fieldNz, 1, 10000, "field bins of height dz"),
      integer("field_nphase", p.fieldNphase, 1, 10000,
              "field phase bins, at most the steps sampled per cycle"),
      integer("field_every", p.fieldEvery, 1, 1e9,
              "steps between field samples, dividing the "
              "steps per cycle"),
      choice<bool>("field_height", p.fieldMoving, {{"cycle", false}, {"moving", true}}),
      optionalInteger("field_blocks", p.fieldBlocks, 1, 1e5, true),
      choice<bool>("field_forces", p.fieldForces, {{"no", false}, {"yes", true}}),
      choice<ArmRule>("arms", p.arms, {{"contact", ArmRule::Contact}, {"radius", ArmRule::Radius}}),
      real("overlap_limit", p.overlapLimit, belowOne, "0 disables the check"),
      real("step_limit", p.stepLimit, belowOne,
           "stop when one step moves a pair in contact by more than step_limit sigma_ij along "
           "its normal (0 disables the check)"),
      choice<BaseShape>("base", p.base,
                        {{"sawtooth", BaseShape::Sawtooth},
                         {"flat", BaseShape::Flat},
                         {"symmetric", BaseShape::Symmetric}}),
      choice<bool>("mirror", p.mirror, {{"no", false}, {"yes", true}}),
      optionalInteger("steps", p.steps, 0, maxRunSteps, false),
      optionalReal("y_top", p.yTop, positive),
      real("skin", p.skin, positive, "neighbour-list skin; speed only"),
      text("out", p.out, "a directory (created if missing)"),
      text("control", p.control,
           "a file read at every block end: 'stop' ends the run there; none: no such file"),
      text("from_data", p.fromData, "a LAMMPS data file (atom_style sphere)"),
      choice<int>("dimension", p.dimension, {{"2", 2}, {"3", 3}}),
      choice<CellKind>(
          "cell", p.cell,
          {{"walls", CellKind::Walls}, {"periodic", CellKind::Periodic}, {"slab", CellKind::Slab}}),
      real("gap", p.gap, positive,
           "the cell's depth; walls: gap >= dmax, periodic: gap > 2 2^(1/6) dmax"),
      optionalReal("mu_w", p.muW, nonNegative, "mu"),
      optionalReal("gamma_s_w", p.gammaSW, nonNegative, "gamma_s"),
      text("write_data", p.writeData, "a file name"),
      text("dump_forces", p.dumpForces, "a file name"),
      text("trajectory", p.trajectory, "a file name"),
      integer("every", p.every, 1, inf, "steps between frames"),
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

// The options of the 3D cell only, refused with --dimension 2.
const char *const cellOptions[] = {"cell", "gap", "mu_w", "gamma_s_w"};

// The value of an option as given, or its default as the summary writes it.
std::string valueOf(const std::map<std::string, std::string> &given, const std::string &name,
                    double fallback)
{
  const auto o = given.find(name);
  if (o != given.end()) return o->second;
  std::ostringstream text;
  text << fallback;
  return text.str();
}

// The cell's options against --dimension and the grains (docs/model.md "The cell in 3D").
void checkCell(const Params &p, const std::map<std::string, std::string> &given)
{
  std::ostringstream msg;
  if (p.dimension == 2) {
    for (const char *name : cellOptions)
      if (const auto o = given.find(name); o != given.end()) {
        msg << "option --" << name << ": value '" << o->second
            << "' is an option of the 3D cell; allowed: only with --dimension 3";
        throw UsageError(msg.str());
      }
    return;
  }
  const char *twoD = p.field                ? "field"
                     : p.image              ? "image"
                     : !p.writeData.empty() ? "write_data"
                                            : nullptr;
  if (twoD) {
    msg << "option --" << twoD << ": value '" << given.at(twoD)
        << "' is of the 2D scene only; allowed with --dimension 3: "
        << (p.field || p.image ? "no" : "none");
    throw UsageError(msg.str());
  }
  const double cellCut = 2.0 * std::pow(2.0, 1.0 / 6.0) * p.dmax;
  if (p.cell == CellKind::Walls && p.gap < p.dmax) {
    msg << "option --gap: value '" << valueOf(given, "gap", p.gap)
        << "' is out of range with --cell walls; allowed: gap >= dmax = " << p.dmax
        << " (the largest grain fits between the walls)";
    throw UsageError(msg.str());
  }
  if (p.cell == CellKind::Periodic && p.gap <= cellCut) {
    msg << "option --gap: value '" << valueOf(given, "gap", p.gap)
        << "' is out of range with --cell periodic; allowed: gap > 2 x 2^(1/6) x dmax = " << cellCut
        << " (a grain meets at most one image of another)";
    throw UsageError(msg.str());
  }
}

// Relations between options, checked once all are read.
void checkConsistency(const Params &p, const std::map<std::string, std::string> &given)
{
  std::ostringstream msg;
  if (p.dmin > p.dmax) {
    msg << "options --dmin " << p.dmin << " and --dmax " << p.dmax << ": need dmin <= dmax";
    throw UsageError(msg.str());
  }
  // in doubles first: 1/(f dt) can be far beyond any integer
  const double stepsPerCycle = std::round(1.0 / (p.frequency * p.dt));
  if (!(stepsPerCycle >= minStepsPerCycle && stepsPerCycle <= maxStepsPerCycle)) {
    // round(1/(f dt)) >= 2 <=> dt <= 1/(1.5 f); <= 1e9 <=> dt > 1/((1e9 + 0.5) f)
    msg << "options --f " << p.frequency << " and --dt " << p.dt
        << ": steps per cycle round(1/(f dt)) = " << stepsPerCycle << "; allowed: an integer in ["
        << minStepsPerCycle << ", " << maxStepsPerCycle << "], that is dt in ("
        << 1.0 / ((maxStepsPerCycle + 0.5) * p.frequency) << ", " << 1.0 / (1.5 * p.frequency)
        << "] for f = " << p.frequency;
    throw UsageError(msg.str());
  }
  if (p.measuring() && p.cycles * stepsPerCycle > maxRunSteps) {
    msg << "options --cycles " << p.cycles << ", --f " << p.frequency << " and --dt " << p.dt
        << ": the run takes cycles x steps per cycle = " << p.cycles << " x " << stepsPerCycle
        << " = " << p.cycles * stepsPerCycle << " steps; allowed: at most " << maxRunSteps
        << " = 2^31 - 1, the longest run LAMMPS takes (both engines keep it)";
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
    if (p.field && (p.cycles - p.equilibrate) % p.fieldBlockCount() != 0) {
      msg << "option --field_blocks: value '" << p.fieldBlockCount()
          << "' does not divide cycles - equilibrate = " << p.cycles - p.equilibrate
          << "; allowed: a divisor of cycles - equilibrate";
      throw UsageError(msg.str());
    }
  }
  if (p.fieldForces) {
    if (!p.field)
      msg << "option --field_forces: value 'yes' needs --field yes: the balance is of the "
             "field's levels";
    else if (p.fieldMoving)
      msg << "option --field_forces: value 'yes' needs --field_height cycle: a level's momentum "
             "balance needs its grains to stay in it through the cycle";
    else if (p.equilibrate == 0)
      msg << "option --field_forces: value 'yes' needs --equilibrate >= 1: the measurement's "
             "first step, which counts half, must be the end of a step";
    if (!msg.str().empty()) throw UsageError(msg.str());
  }
  checkCell(p, given);
  if (p.field && std::fmod(stepsPerCycle, static_cast<double>(p.fieldEvery)) != 0.0) {
    msg << "option --field_every: value '" << p.fieldEvery
        << "' does not divide the steps per cycle, " << stepsPerCycle
        << "; allowed: a divisor of the steps per cycle (the samples fall on the same phases in "
           "every cycle)";
    throw UsageError(msg.str());
  }
  if (p.field && p.fieldNphase > stepsPerCycle / static_cast<double>(p.fieldEvery)) {
    msg << "option --field_nphase: value '" << p.fieldNphase
        << "' is out of range; allowed: at most the steps sampled per cycle (steps per cycle / "
           "field_every), "
        << stepsPerCycle / static_cast<double>(p.fieldEvery);
    throw UsageError(msg.str());
  }
}

} // namespace

Params parseCommandLine(const std::vector<std::string> &args)
{
  Params p;
  std::vector<Option> table = optionTable(p);
  // an option given more than once: the first value wins and a warning says so, as LAMMPS
  // does with -var
  std::vector<std::pair<std::string, std::string>> kept; // name, value, in the order given
  std::map<std::string, std::string> given;              // name, the value kept
  std::map<std::string, int> times;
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
    if (times[name]++ > 0) continue;
    option->set(value);
    kept.emplace_back(name, value);
    given[name] = value;
  }
  for (const auto &[name, value] : kept)
    if (times[name] > 1)
      p.warnings.push_back("option --" + name + " is given " + std::to_string(times[name]) +
                           " times: the first value (" + value +
                           ") is kept, as LAMMPS keeps the first -var");
  if (!p.help) checkConsistency(p, given);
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
    else if (o.name == "dimension") // a number, as the deck's variable is
      json[o.name] = params.dimension;
    else if (o.name == "gentle" && params.base == BaseShape::Symmetric)
      json[o.name] = jsonNumber(0.5);
    else
      json[o.name] = o.json();
  }
  return json;
}

} // namespace sawtooth_ref
