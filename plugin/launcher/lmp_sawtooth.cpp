// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* lmp_sawtooth: LAMMPS from the system library with the sawtooth styles built in, plus a 'plugin'
   command (load, list) for LAMMPS builds without the PLUGIN package, so that decks written for
   'plugin load' run unchanged. Same command line as lmp; works under mpirun and -partition.
   'clear' rebuilds LAMMPS's style tables without our styles: 'plugin load builtin' (which
   inputs/styles.lmp issues) registers them again. 'lmp_sawtooth --version' prints the sawtooth
   version and commit and the LAMMPS version, and exits (LAMMPS itself has no such option, so it
   is answered before LAMMPS parses the command line). The launcher also sets -var plugin builtin
   and -var inputs (the directory of a sawtooth -in deck) unless the command line sets them. */

#include "command.h"
#include "error.h"
#include "force.h"
#include "input.h"
#include "lammps.h"
#include "lammpsplugin.h"
#include "lmppython.h"
#include "modify.h"
#include "utils.h"
#include "version.h"

#include "sawtooth_provenance.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <dlfcn.h>
#include <mpi.h>
#include <string>
#include <unistd.h>
#include <vector>

using namespace LAMMPS_NS;

extern "C" void sawtooth_register_styles(void *lmp, void *handle, void *regfunc);

namespace {

std::vector<std::string> registered;    // "style name (origin)", for 'plugin list'
std::string loading_from = "built in";

void register_style(lammpsplugin_t *p, void *ptr)
{
  auto lmp = (LAMMPS *) ptr;
  const std::string style = p->style;
  if (style == "pair")
    (*lmp->force->pair_map)[p->name] = (Force::PairCreator) p->creator.v1;
  else if (style == "fix")
    (*lmp->modify->fix_map)[p->name] = (Modify::FixCreator) p->creator.v2;
  else if (style == "compute")
    (*lmp->modify->compute_map)[p->name] = (Modify::ComputeCreator) p->creator.v2;
  else if (style == "command")
    (*lmp->input->command_map)[p->name] = (Input::CommandCreator) p->creator.v1;
  else
    lmp->error->all(FLERR,
                    "lmp_sawtooth: cannot register {} style {}: only pair, fix, compute "
                    "and command styles are supported",
                    style, p->name);
  const std::string entry = style + " " + p->name + " (" + loading_from + ")";
  if (std::find(registered.begin(), registered.end(), entry) == registered.end())
    registered.push_back(entry);
}

class PluginCommand : public Command {
 public:
  PluginCommand(LAMMPS *lmp) : Command(lmp) {}

  void command(int narg, char **arg) override
  {
    const std::string usage =
        "lmp_sawtooth supports 'plugin load FILE [FILE ...]', 'plugin load "
        "builtin' (the built-in styles again, after 'clear') and 'plugin list'";
    if (narg < 1) error->all(FLERR, "Illegal plugin command: {}", usage);
    const std::string action = arg[0];
    if (action == "load") {
      if (narg < 2) error->all(FLERR, "Illegal plugin load command: no file given; {}", usage);
      for (int i = 1; i < narg; i++) {
        if (std::string(arg[i]) == "builtin")
          sawtooth_register_styles(lmp, nullptr, (void *) &register_style);
        else
          load(arg[i]);
      }
    } else if (action == "list") {
      utils::logmesg(lmp, "Currently registered sawtooth styles:\n");
      for (const auto &r : registered) utils::logmesg(lmp, "  {}\n", r);
    } else {
      error->all(FLERR, "Illegal plugin command '{}': {}", action, usage);
    }
  }

 private:
  void load(const char *file)
  {
    // never dlclose: LAMMPS deletes the style instances only at the end
    void *handle = dlopen(file, RTLD_NOW | RTLD_GLOBAL);
    if (!handle) error->all(FLERR, "plugin load: cannot open {}: {}", file, dlerror());
    void *init = dlsym(handle, "lammpsplugin_init");
    if (!init)
      error->all(FLERR, "plugin load: {} has no lammpsplugin_init(): not a LAMMPS plugin", file);
    loading_from = file;
    ((lammpsplugin_initfunc) init)(lmp, handle, (void *) &register_style);
    loading_from = "built in";
    utils::logmesg(lmp, "Loaded plugin {}\n", file);
  }
};

Command *plugin_command_creator(LAMMPS *lmp)
{
  return new PluginCommand(lmp);
}

// The -var NAME VALUE the launcher adds to its command line, each unless the command line sets
// NAME itself: plugin builtin (the decks' styles.lmp then registers the built-in styles again,
// as it must after a 'clear'), and inputs, the directory of the -in deck if it is a directory of
// sawtooth decks (it holds setup.lmp, which they include as ${inputs}/setup.lmp), so that a deck
// finds its includes wherever it is started from.
std::vector<std::string> default_variables(const std::vector<std::string> &words)
{
  std::string deck;
  std::vector<std::string> given;
  for (size_t k = 1; k + 1 < words.size(); k++) {
    if (words[k] == "-in" || words[k] == "-i") deck = words[k + 1];
    if (words[k] == "-var" || words[k] == "-v") given.push_back(words[k + 1]);
  }
  auto unset = [&](const char *name) {
    return std::find(given.begin(), given.end(), name) == given.end();
  };
  std::vector<std::string> extra;
  if (unset("plugin")) extra.insert(extra.end(), {"-var", "plugin", "builtin"});
  char *real = deck.empty() ? nullptr : realpath(deck.c_str(), nullptr);
  if (real && unset("inputs")) {
    std::string dir = real;
    dir = dir.substr(0, dir.rfind('/'));
    if (access((dir + "/setup.lmp").c_str(), R_OK) == 0)
      extra.insert(extra.end(), {"-var", "inputs", dir});
  }
  free(real);
  return extra;
}

std::string version_line()
{
  return std::string("sawtooth " SAWTOOTH_VERSION " (commit " SAWTOOTH_GIT_COMMIT) +
      (SAWTOOTH_GIT_DIRTY ? ", with uncommitted changes" : "") + "), LAMMPS " LAMMPS_VERSION;
}

const char *const SINGLETON_ISOLATED = "OMPI_MCA_ess_singleton_isolated";

// Started without mpirun (one rank), Open MPI's singleton start-up forks a helper daemon (orted)
// that only MPI_Comm_spawn would use: ess_singleton_isolated leaves it out (about 0.1 s of CPU and
// more of wall time per process). Not when an MPI launcher started the process, nor when the
// environment already says; the setting is taken back after MPI_Init, so that the deck's shell
// commands do not inherit it. Other MPI libraries do not read it.
bool isolate_singleton()
{
  const char *launched[] = {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK"};
  for (const char *name : launched)
    if (getenv(name)) return false;
  if (getenv(SINGLETON_ISOLATED)) return false;
  return setenv(SINGLETON_ISOLATED, "1", 0) == 0;
}

}    // namespace

int main(int argc, char **argv)
{
  const bool isolated = isolate_singleton();
  MPI_Init(&argc, &argv);
  if (isolated) unsetenv(SINGLETON_ISOLATED);
  if (argc == 2 && strcmp(argv[1], "--version") == 0) {
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    if (rank == 0) printf("lmp_sawtooth %s\n", version_line().c_str());
    MPI_Finalize();
    return 0;
  }
  std::vector<std::string> words(argv, argv + argc);
  const std::vector<std::string> extra = default_variables(words);
  words.insert(words.begin() + 1, extra.begin(), extra.end());
  std::vector<char *> args;
  for (auto &w : words) args.push_back(&w[0]);
  args.push_back(nullptr);
  LAMMPS *lammps = new LAMMPS((int) words.size(), args.data(), MPI_COMM_WORLD);
  sawtooth_register_styles(lammps, nullptr, (void *) &register_style);
  (*lammps->input->command_map)["plugin"] = &plugin_command_creator;
  utils::logmesg(lammps, "lmp_sawtooth: {}\n", version_line());
  utils::logmesg(lammps, "lmp_sawtooth: styles built in:");
  for (const auto &r : registered) utils::logmesg(lammps, " {}", r.substr(0, r.find(" (")));
  utils::logmesg(lammps, "\n");
  lammps->input->file();
  delete lammps;
  Python::finalize();
  MPI_Barrier(MPI_COMM_WORLD);
  MPI_Finalize();
  return 0;
}
