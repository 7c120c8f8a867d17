// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// sawtooth-ref: command-line driver of the reference kernel (see reference/README.md).
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "sawtooth_ref/integrator.h"
#include "sawtooth_ref/params.h"
#include "sawtooth_ref/run.h"
#include "sawtooth_ref/stop.h"
#include "sawtooth_provenance.h"

int main(int argc, char **argv)
{
  using namespace sawtooth_ref;
  if (argc == 2 && std::string(argv[1]) == "--version") {
    std::cout << "sawtooth-ref " << SAWTOOTH_VERSION << " (commit " << SAWTOOTH_GIT_COMMIT
              << (SAWTOOTH_GIT_DIRTY ? ", with uncommitted changes" : "") << ")\n";
    return 0;
  }
  try {
    const Params params = parseCommandLine(std::vector<std::string>(argv + 1, argv + argc));
    for (const std::string &warning : params.warnings)
      std::cerr << "WARNING: sawtooth-ref: " << warning << "\n";
    if (params.help) {
      std::cout << usageText();
      return 0;
    }
    return runSimulation(params);
  } catch (const UsageError &e) {
    std::cerr << "sawtooth-ref: " << e.what() << "\n";
    return 2;
  } catch (const InstabilityError &e) {
    // the tag in brackets, as LAMMPS's styles print it, for harnesses
    std::cerr << "ERROR: [" << e.tag() << "] sawtooth-ref: UNSTABLE, run aborted: " << e.what()
              << "\n";
    return 3;
  } catch (const RunStop &e) {
    std::cerr << "ERROR: [" << e.tag() << "] sawtooth-ref: " << e.what() << "\n";
    return e.exitStatus();
  } catch (const std::exception &e) {
    std::cerr << "sawtooth-ref: error: " << e.what() << "\n";
    return 1;
  }
}
