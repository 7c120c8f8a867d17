// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* check_variable NAME KIND [RULE] [from NAMES] [because TEXT] [NAME KIND [RULE] ...]
     int|real RANGE   a decimal integer (a decimal number) in RANGE, an interval such as [1,1000],
                      (0,inf), [0,1)
     choice a,b,c     one of the words
     path             a path LAMMPS can take as one word (no spaces, quotes, $, &, #, braces)
     file             a path to a readable file (not a directory)
     directory        a path to a directory for outputs: created with its parents if missing
     output           a path to a file the deck writes next (with print, which fails with
                      LAMMPS's own untagged ERROR): opened for writing now, or the deck stops
                      [io_error]
     lines N          a file the deck wrote (with print, which does not check its writes) holds
                      N whole lines; one cut short is removed and the deck stops [io_error]
   A kind may be followed by 'from a,b' (a derived value: the message names the variables it
   comes from, with their values) and 'because TEXT' (the reason, quoted, shown in the message);
   with a leading 'warn' every failed int, real or choice rule is a warning instead of an
   error.
   check_variable command_line [NAME ...]
     every variable set with -var on the command line must have been checked before (in this
     process) or be one of the NAMEs; a name given twice is warned about. */

#include "check_variable.h"

#include "run_files.h"
#include "style_args.h"

#include "comm.h"
#include "error.h"
#include "fmt/format.h"
#include "input.h"
#include "variable.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <set>
#include <sys/stat.h>
#include <system_error>
#include <unistd.h>
#include <vector>

using namespace LAMMPS_NS;

static const char *const USAGE =
    "check_variable NAME int|real RANGE | NAME choice LIST | NAME path|file|directory|output | "
    "NAME lines N ..., e.g. check_variable s int [1,1000] strata choice yes,no out directory; "
    "or check_variable command_line [NAME ...]";

// The variables checked so far in this process: the deck's own, for 'command_line'.
static std::set<std::string> &checked_names()
{
  static std::set<std::string> names;
  return names;
}

// Parses "[lo,hi]" with ( ) for open ends; false when malformed.
static bool parse_range(const std::string &text, Sawtooth::Range &r)
{
  if (text.size() < 5) return false;
  const char open = text.front(), close = text.back();
  const size_t comma = text.find(',');
  if ((open != '[' && open != '(') || (close != ']' && close != ')') || comma == std::string::npos)
    return false;
  auto bound = [](const std::string &s, double &x) {
    if (s == "inf")
      x = Sawtooth::INF;
    else if (s == "-inf")
      x = -Sawtooth::INF;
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
  if (narg == 0) error->all(FLERR, "Illegal check_variable command: {}", USAGE);
  if (strcmp(arg[0], "command_line") == 0) return check_command_line(narg - 1, arg + 1);
  const bool warn = strcmp(arg[0], "warn") == 0;
  int k = warn ? 1 : 0;
  while (k < narg) {
    if (k + 1 >= narg) error->all(FLERR, "Illegal check_variable command: {}", USAGE);
    const std::string name = arg[k], kind = arg[k + 1];
    const char *value = input->variable->retrieve(name.c_str());
    if (!value) error->all(FLERR, "check_variable: deck variable {} is not defined", name);
    const bool is_path = kind == "path" || kind == "file" || kind == "directory" ||
        kind == "output";
    if (!is_path && k + 2 >= narg) error->all(FLERR, "Illegal check_variable command: {}", USAGE);
    const std::string rule = is_path ? "" : arg[k + 2];
    k += is_path ? 2 : 3;
    std::string reason, origin;
    while (k + 1 < narg && (strcmp(arg[k], "because") == 0 || strcmp(arg[k], "from") == 0)) {
      if (strcmp(arg[k], "because") == 0)
        reason = std::string(" (") + arg[k + 1] + ")";
      else
        origin = derived_from(arg[k + 1]);
      k += 2;
    }
    // derived quantities (equal-style, or checked 'from' others) are checked too, but they are
    // no variables for -var to set
    if (origin.empty() && !input->variable->equalstyle(input->variable->find(name.c_str())))
      checked_names().insert(name);
    if (is_path) {
      check_path(name, value, reason);
      if (kind == "file") check_file(name, value, reason);
      if (kind == "directory") check_directory(name, value, reason);
      if (kind == "output") check_output(name, value, reason);
      continue;
    }
    const auto fail = [&](const std::string &must) {
      const std::string message =
          fmt::format("Deck variable: {} = {}{} is not allowed{}; it must be {}", name, value,
                      origin, reason, must);
      if (!warn) error->all(FLERR, message);
      error->warning(FLERR,
                     message.substr(0, message.find(" is not allowed")) + " is doubtful" + reason +
                         "; it should be " + must);
    };
    if (kind == "choice") {
      if (("," + rule + ",").find("," + std::string(value) + ",") == std::string::npos)
        fail("one of " + rule);
      continue;
    }
    if (kind == "lines") {
      check_path(name, value, reason);
      check_lines(name, value, rule, reason);
      continue;
    }
    Sawtooth::Range range;
    if (kind != "int" && kind != "real")
      error->all(FLERR,
                 "check_variable: kind {} for {} must be int, real, choice, path, file, "
                 "directory, output or lines",
                 kind, name);
    if (!parse_range(rule, range))
      error->all(FLERR, "check_variable: range {} for {} is not an interval like [1,10] or (0,inf)",
                 rule, name);
    bool number = false;
    double x = 0.0;
    if (kind == "int") {
      long long n = 0;
      number = Sawtooth::decimal_integer(value, n);
      x = (double) n;
    } else
      number = Sawtooth::decimal_real(value, x) && std::isfinite(x);
    if (!number || !range.contains(x))
      fail((kind == "int" ? "an integer in " : "a finite number in ") + range.str());
  }
}

// " (from a = 1, b = 2)": the variables a derived value comes from, as they are now.
std::string CheckVariable::derived_from(const std::string &names)
{
  std::string text;
  for (size_t start = 0; start <= names.size();) {
    size_t end = names.find(',', start);
    if (end == std::string::npos) end = names.size();
    const std::string name = names.substr(start, end - start);
    const char *value = input->variable->retrieve(name.c_str());
    if (!value) error->all(FLERR, "check_variable: 'from' names {}, which is not defined", name);
    text += fmt::format("{}{} = {}", text.empty() ? " (from " : ", ", name, value);
    start = end + 1;
  }
  return text + ")";
}

// LAMMPS splits a command at spaces and substitutes $ before it sees a file name.
void CheckVariable::check_path(const std::string &name, const std::string &value,
                               const std::string &reason)
{
  const bool bad = value.empty() || value.find_first_of(" \t\n\r\"'$&#{}") != std::string::npos;
  if (bad)
    error->all(FLERR,
               "Deck variable: {} = '{}' is not allowed{}; it must be a path without "
               "spaces, quotes, '$', '&', '#' or braces (LAMMPS splits and substitutes command "
               "words)",
               name, value, reason);
}

void CheckVariable::check_file(const std::string &name, const std::string &value,
                               const std::string &reason)
{
  int ok = 1;
  std::string why;
  if (comm->me == 0) {
    std::error_code ec;
    FILE *fp = fopen(value.c_str(), "rb");
    if (!fp)
      why = strerror(errno);
    else if (std::filesystem::is_directory(value, ec))
      why = "it is a directory";
    if (fp) fclose(fp);
    ok = why.empty();
  }
  MPI_Bcast(&ok, 1, MPI_INT, 0, world);
  if (!ok)
    error->all(FLERR, "Deck variable: {} = {} is not allowed{}; it must name a readable file{}",
               name, value, reason, why.empty() ? "" : ": " + why);
}

void CheckVariable::check_directory(const std::string &name, const std::string &value,
                                    const std::string &reason)
{
  int ok = 1;
  std::string why;
  if (comm->me == 0) {
    std::error_code ec;
    std::filesystem::create_directories(value, ec);
    if (!ec && !std::filesystem::is_directory(value, ec))
      why = "exists and is not a directory";
    else if (ec)
      why = ec.message();
    ok = why.empty();
  }
  MPI_Bcast(&ok, 1, MPI_INT, 0, world);
  if (!ok)
    error->all(FLERR,
               "Deck variable: {} = {} is not allowed{}; it must be a directory for the "
               "outputs (created with its parents if missing){}",
               name, value, reason, why.empty() ? "" : ": " + why);
}

// A file the deck is about to write: opened for writing without truncating it (a file this
// check creates is removed again), so that a file that cannot be written stops the deck
// [io_error] here, naming the variable, rather than with the writer's own untagged ERROR.
void CheckVariable::check_output(const std::string &name, const std::string &value,
                                 const std::string &reason)
{
  int ok = 1;
  std::string why;
  if (comm->me == 0) {
    struct stat before;
    const bool existed = ::lstat(value.c_str(), &before) == 0;
    const int fd = ::open(value.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0)
      why = Sawtooth::io_failure("open for writing", value, errno);
    else {
      ::close(fd);
      if (!existed) ::unlink(value.c_str());
    }
    ok = why.empty();
  }
  MPI_Bcast(&ok, 1, MPI_INT, 0, world);
  if (!ok)
    Sawtooth::stop_all(
        error, FLERR,
        fmt::format("[io_error] check_variable: {} = {}{}: {}", name, value, reason, why));
}

// The newlines of a file (its whole lines) and whether text follows the last one (a line cut
// short); "" or the io_error's message when it cannot be read.
static std::string count_lines(const std::string &path, long long &lines, bool &cut)
{
  FILE *fp = fopen(path.c_str(), "rb");
  if (!fp) return Sawtooth::io_failure("read", path, errno);
  std::vector<char> buffer(1 << 16);
  char last = '\n';
  size_t n = 0;
  lines = 0;
  while ((n = fread(buffer.data(), 1, buffer.size(), fp)) > 0) {
    lines += std::count(buffer.data(), buffer.data() + n, '\n');
    last = buffer[n - 1];
  }
  const int failed = ferror(fp) ? errno : 0;
  fclose(fp);
  cut = last != '\n';
  return failed ? Sawtooth::io_failure("read", path, failed) : "";
}

// LAMMPS's print writes on rank 0 and lets a failed write pass: the file it left must hold
// what the deck printed into it, or the deck stops [io_error] (as a stop of the run, like a run's
// other files) before anything reads it, the cut file removed (a run's file is whole or none).
void CheckVariable::check_lines(const std::string &name, const std::string &value,
                                const std::string &rule, const std::string &reason)
{
  long long expected = 0;
  if (!Sawtooth::decimal_integer(rule.c_str(), expected) || expected < 0)
    error->all(FLERR, "check_variable: line count {} for {} is not a decimal integer >= 0", rule,
               name);
  enum { WHOLE, INCOMPLETE, LONGER };
  int state = WHOLE;
  std::string said;
  if (comm->me == 0) {
    long long lines = 0;
    bool cut = false;
    said = count_lines(value, lines, cut);
    if (!said.empty() || lines < expected) {
      state = INCOMPLETE;
      if (said.empty()) {
        std::error_code ec;
        std::filesystem::remove(value, ec);
        said = fmt::format("the file '{}' is incomplete{}: it holds {} of the {} lines the deck "
                           "printed into it{} (a write failed: the disk is full?); {}",
                           value, reason, lines, expected, cut ? ", and part of the next" : "",
                           ec ? "it cannot be removed: " + ec.message() : "removed");
      }
    } else if (lines > expected || cut) {
      state = LONGER;
      said = fmt::format("Deck variable: {} = {}{}: the file holds more than the {} lines the "
                         "deck wrote into it ({} lines{})",
                         name, value, reason, expected, lines, cut ? " and a part of one" : "");
    }
  }
  MPI_Bcast(&state, 1, MPI_INT, 0, world);
  if (state == INCOMPLETE) Sawtooth::stop_all(error, FLERR, "[io_error] check_variable: " + said);
  if (state == LONGER) error->all(FLERR, said);
}

// The names after -var / -v on this process's command line, in order (Linux: /proc/self/cmdline;
// LAMMPS keeps no copy of its arguments). Empty when unreadable.
static std::vector<std::string> command_line_variables(bool &readable)
{
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  readable = (bool) in;
  std::vector<std::string> args, names;
  std::string a;
  while (std::getline(in, a, '\0')) args.push_back(a);
  for (size_t k = 0; k + 1 < args.size(); k++)
    if (args[k] == "-var" || args[k] == "-v") names.push_back(args[k + 1]);
  return names;
}

void CheckVariable::check_command_line(int narg, char **arg)
{
  std::set<std::string> known = checked_names();
  for (int k = 0; k < narg; k++) known.insert(arg[k]);
  bool readable = false;
  const std::vector<std::string> given = command_line_variables(readable);
  if (!readable) {
    error->warning(FLERR,
                   "check_variable: cannot read this process's command line: -var names "
                   "are not checked");
    return;
  }
  std::vector<std::string> unknown;
  for (const std::string &name : given)
    if (!known.count(name) && std::find(unknown.begin(), unknown.end(), name) == unknown.end())
      unknown.push_back(name);
  if (!unknown.empty()) {
    std::string list, known_list;
    for (const std::string &n : unknown) list += (list.empty() ? "" : ", ") + n;
    for (const std::string &n : known) known_list += (known_list.empty() ? "" : " ") + n;
    error->all(FLERR,
               "Deck variable: -var {} is not a variable of this deck (misspelt?); the "
               "deck's variables are: {}",
               list, known_list);
  }
  std::set<std::string> warned;
  for (const std::string &name : given) {
    const long times = std::count(given.begin(), given.end(), name);
    if (times > 1 && warned.insert(name).second) {
      const char *value = input->variable->retrieve(name.c_str());
      error->warning(FLERR,
                     "-var {} is given {} times: LAMMPS keeps the first value ({}) and "
                     "ignores the others",
                     name, times, value ? value : "?");
    }
  }
}
