// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* Registers every sawtooth style with LAMMPS: called by 'plugin load' in a PLUGIN-enabled LAMMPS,
   and directly by the lmp_sawtooth launcher, so both modes register the same list. Refuses a
   LAMMPS whose version or integer sizes differ from the headers it was compiled against. */

#include "lammpsplugin.h"
#include "version.h"

#include "check_variable.h"
#include "fix_base_contact.h"
#include "fix_flow_strata.h"
#include "fix_nve_disc.h"
#include "fix_vibrate.h"
#include "pair_gran_lj.h"
#include "sawtooth_provenance.h"

#include "error.h"
#include "library.h"

#include <string>

using namespace LAMMPS_NS;

static Pair *gran_lj_creator(LAMMPS *lmp)
{
  return new PairGranLJ(lmp);
}

static Fix *flow_strata_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixFlowStrata(lmp, argc, argv);
}

static Fix *vibrate_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixVibrate(lmp, argc, argv);
}

static Fix *base_contact_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixBaseContact(lmp, argc, argv);
}

static Fix *nve_disc_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixNVEDisc(lmp, argc, argv);
}

static Command *check_variable_creator(LAMMPS *lmp)
{
  return new CheckVariable(lmp);
}

// Most mismatches stop dlopen already (undefined symbols: mangled names differ); this catches the
// silent ones, same symbols but other class layouts or integer sizes, which would corrupt memory.
// Only the C library interface and lmp->error (the second member of LAMMPS in every version)
// are used before the host is known to match; Error::all resolved, or dlopen would have failed.
static void check_host(LAMMPS *lmp)
{
  std::string problem;
  if (lammps_version(lmp) != LAMMPS_VERSION_NUMBER)
    problem = "it was compiled for LAMMPS " LAMMPS_VERSION " (" +
        std::to_string(LAMMPS_VERSION_NUMBER) + ") but this LAMMPS is " +
        std::to_string(lammps_version(lmp));
  const char *types[] = {"bigint", "tagint", "imageint"};
  const int sizes[] = {(int) sizeof(bigint), (int) sizeof(tagint), (int) sizeof(imageint)};
  for (int k = 0; k < 3 && problem.empty(); k++)
    if (lammps_extract_setting(lmp, types[k]) != sizes[k])
      problem = "it was compiled with " + std::to_string(sizes[k]) + "-byte " + types[k] +
          " but this LAMMPS has " + std::to_string(lammps_extract_setting(lmp, types[k])) +
          " (LAMMPS_SIZES differ)";
  if (!problem.empty())
    lmp->error->all(__FILE__, __LINE__,
                    "sawtoothplugin.so cannot be loaded: " + problem +
                        ". Rebuild it against this LAMMPS: cmake -S plugin -B build-plugin "
                        "-DLAMMPS_BUILD_DIR=<its build directory>");
}

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  check_host((LAMMPS *) lmp);
  auto register_style = (lammpsplugin_regfunc) regfunc;
  lammpsplugin_t plugin;
  plugin.version = LAMMPS_VERSION;
  plugin.author = "sawtooth project";
  plugin.handle = handle;

  plugin.style = "pair";
  plugin.name = "gran/lj";
  plugin.info = "Levanon-Rapaport grain contact: LJ repulsion, normal damping, capped friction "
                "(sawtooth " SAWTOOTH_VERSION ")";
  plugin.creator.v1 = (lammpsplugin_factory1 *) &gran_lj_creator;
  (*register_style)(&plugin, lmp);

  plugin.style = "fix";
  plugin.name = "flow/strata";
  plugin.info = "Stratified horizontal flow of a vibrated granular layer, in blocks "
                "(sawtooth " SAWTOOTH_VERSION ")";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &flow_strata_creator;
  (*register_style)(&plugin, lmp);

  plugin.style = "fix";
  plugin.name = "vibrate";
  plugin.info = "Rigid vibration A(1 - cos 2 pi f t) of a group along one axis, exact velocity "
                "(sawtooth " SAWTOOTH_VERSION ")";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &vibrate_creator;
  (*register_style)(&plugin, lmp);

  plugin.style = "fix";
  plugin.name = "base/contact";
  plugin.info = "Contacts of grains with a rigid fix vibrate base, from its rest positions "
                "(sawtooth " SAWTOOTH_VERSION ")";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &base_contact_creator;
  (*register_style)(&plugin, lmp);

  plugin.style = "fix";
  plugin.name = "nve/disc";
  plugin.info = "Velocity Verlet for 2D disks with optional gravity, in two passes "
                "(sawtooth " SAWTOOTH_VERSION ")";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &nve_disc_creator;
  (*register_style)(&plugin, lmp);

  plugin.style = "command";
  plugin.name = "check_variable";
  plugin.info = "Range check of deck variables with a named error (sawtooth " SAWTOOTH_VERSION ")";
  plugin.creator.v1 = (lammpsplugin_factory1 *) &check_variable_creator;
  (*register_style)(&plugin, lmp);
}
