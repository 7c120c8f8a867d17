// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* default_log FILE
     When this process's log is LAMMPS's default, ./log.lammps (no -log or -l on the command
     line, one partition), it becomes FILE: the file is moved there with what it holds so far and
     LAMMPS goes on writing to it. Otherwise (a log chosen with -log or the log command, no log,
     multi-partition runs) nothing changes. */

#include "default_log.h"

#include "comm.h"
#include "error.h"
#include "universe.h"
#include "utils.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <sys/stat.h>

using namespace LAMMPS_NS;

static constexpr const char *DEFAULT = "log.lammps";

// Whether this process's command line (Linux: /proc/self/cmdline) names a log file; false where
// it cannot be read, or names another program (the lammps Python module): then only the file
// identity below decides.
static bool log_on_command_line()
{
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string a;
  while (std::getline(in, a, '\0'))
    if (a == "-log" || a == "-l") return true;
  return false;
}

static bool same_file(const struct stat &a, const struct stat &b)
{
  return a.st_dev == b.st_dev && a.st_ino == b.st_ino;
}

void DefaultLog::command(int narg, char **arg)
{
  if (narg != 1) error->all(FLERR, "Illegal default_log command: default_log FILE");
  if (universe->nworlds > 1 || comm->me != 0 || !logfile || log_on_command_line()) return;
  struct stat open_log, default_log, target;
  if (fstat(fileno(logfile), &open_log) != 0 || stat(DEFAULT, &default_log) != 0 ||
      !same_file(open_log, default_log))
    return;
  if (stat(arg[0], &target) == 0 && same_file(open_log, target)) return;
  fflush(logfile);
  // the open stream follows a rename; across file systems the text is copied into a new file
  if (std::rename(DEFAULT, arg[0]) != 0) {
    if (errno != EXDEV)
      error->one(FLERR, "default_log: cannot move {} to {}: {}", DEFAULT, arg[0],
                 std::strerror(errno));
    FILE *moved = fopen(arg[0], "w");
    if (!moved) error->one(FLERR, "default_log: cannot write {}: {}", arg[0], std::strerror(errno));
    FILE *old = fopen(DEFAULT, "r");
    char buffer[65536];
    size_t n = 0;
    while (old && (n = fread(buffer, 1, sizeof(buffer), old)) > 0) fwrite(buffer, 1, n, moved);
    if (old) fclose(old);
    fclose(logfile);
    logfile = moved;
    universe->ulogfile = logfile;
    if (std::remove(DEFAULT) != 0)
      error->warning(FLERR, "default_log: cannot remove {}: {}", DEFAULT, std::strerror(errno));
  }
  utils::logmesg(lmp, "Log file: {} (no -log on the command line)\n", arg[0]);
}
