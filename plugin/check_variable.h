// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* check_variable: stops a deck with a LAMMPS ERROR when an input variable is not of the required
   kind (a decimal number in a range, a choice, a path LAMMPS can take, a readable file, a usable
   output directory), naming the variable, its value (and for a derived value the variables it
   comes from) and the rule; stops it [io_error] when a file the deck writes next cannot be
   opened for writing, or one it wrote is cut short; and
   stops it when the command line sets a variable (-var) that the deck does not know. */

#ifndef SAWTOOTH_CHECK_VARIABLE_H
#define SAWTOOTH_CHECK_VARIABLE_H

#include "command.h"

#include <string>

namespace LAMMPS_NS {

class CheckVariable : public Command {
 public:
  CheckVariable(class LAMMPS *lmp) : Command(lmp) {}
  void command(int, char **) override;

 private:
  // reason: " (why the rule holds)" or empty, for the message
  void check_path(const std::string &name, const std::string &value, const std::string &reason);
  void check_file(const std::string &name, const std::string &value, const std::string &reason);
  void check_directory(const std::string &name, const std::string &value,
                       const std::string &reason);
  void check_output(const std::string &name, const std::string &value, const std::string &reason);
  void check_lines(const std::string &name, const std::string &value, const std::string &rule,
                   const std::string &reason);
  void check_command_line(int narg, char **arg);
  std::string derived_from(const std::string &names);
};

}    // namespace LAMMPS_NS

#endif
