/* check_variable: stops a deck with a LAMMPS ERROR when an input variable is not a number of
   the required kind in the required range, naming the variable, its value and the range. */

#ifndef SAWTOOTH_COMMAND_CHECK_VARIABLE_H
#define SAWTOOTH_COMMAND_CHECK_VARIABLE_H

#include "command.h"

namespace LAMMPS_NS {

class CheckVariable : public Command {
 public:
  CheckVariable(class LAMMPS *lmp) : Command(lmp) {}
  void command(int, char **) override;
};

}    // namespace LAMMPS_NS

#endif
