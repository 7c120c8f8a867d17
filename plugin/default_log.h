// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* default_log FILE: moves LAMMPS's log to FILE when it is the default one, log.lammps in the
   working directory that LAMMPS opens before it reads the deck, so that a run started without
   -log leaves its log with its other outputs and nothing in the directory it was started from. */

#ifndef SAWTOOTH_DEFAULT_LOG_H
#define SAWTOOTH_DEFAULT_LOG_H

#include "command.h"

namespace LAMMPS_NS {

class DefaultLog : public Command {
 public:
  DefaultLog(class LAMMPS *lmp) : Command(lmp) {}
  void command(int, char **) override;
};

}    // namespace LAMMPS_NS

#endif
