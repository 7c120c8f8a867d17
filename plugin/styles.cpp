// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* Registers every sawtooth style with LAMMPS, in the plugin interface's terms: called by the
   plugin's loader (sawtoothplugin.cpp) once it has found this LAMMPS to be the one the styles were
   compiled for, and directly by the lmp_sawtooth launcher, so both modes register the same list. */

#include "lammpsplugin.h"
#include "version.h"

#include "check_variable.h"
#include "default_log.h"
#include "fix_base_contact.h"
#include "fix_flow_field.h"
#include "fix_flow_strata.h"
#include "fix_nve_disc.h"
#include "fix_vibrate.h"
#include "fix_wall_cell.h"
#include "pair_gran_lj.h"
#include "sawtooth_provenance.h"

using namespace LAMMPS_NS;

// One creator per kind of style, as LAMMPS's own style tables make them (modify.cpp's
// fix_creator): a pair and a command take the LAMMPS instance, a fix its arguments too.
template <class T> static Pair *pair_creator(LAMMPS *lmp)
{
  return new T(lmp);
}

template <class T> static Fix *fix_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new T(lmp, argc, argv);
}

template <class T> static Command *command_creator(LAMMPS *lmp)
{
  return new T(lmp);
}

namespace {
struct Style {
  const char *style, *name, *info;
  lammpsplugin_factory1 *v1;    // a pair's or a command's creator, or
  lammpsplugin_factory2 *v2;    // a fix's
};
}    // namespace

// in the order LAMMPS lists them; every info ends with the sawtooth version
static const Style STYLES[] = {
    {"pair", "gran/lj",
     "Levanon-Rapaport grain contact: LJ repulsion, normal damping, capped friction "
     "(sawtooth " SAWTOOTH_VERSION ")",
     (lammpsplugin_factory1 *) &pair_creator<PairGranLJ>, nullptr},
    {"fix", "flow/strata",
     "Stratified horizontal flow of a vibrated granular layer, in blocks "
     "(sawtooth " SAWTOOTH_VERSION ")",
     nullptr, (lammpsplugin_factory2 *) &fix_creator<FixFlowStrata>},
    {"fix", "flow/field",
     "Flow field of a vibrated granular layer over one tooth and one base cycle, in "
     "blocks (sawtooth " SAWTOOTH_VERSION ")",
     nullptr, (lammpsplugin_factory2 *) &fix_creator<FixFlowField>},
    {"fix", "vibrate",
     "Rigid vibration A(1 - cos 2 pi f t) of a group along one axis, exact velocity "
     "(sawtooth " SAWTOOTH_VERSION ")",
     nullptr, (lammpsplugin_factory2 *) &fix_creator<FixVibrate>},
    {"fix", "base/contact",
     "Contacts of grains with a rigid fix vibrate base, from its rest positions "
     "(sawtooth " SAWTOOTH_VERSION ")",
     nullptr, (lammpsplugin_factory2 *) &fix_creator<FixBaseContact>},
    {"fix", "wall/cell",
     "Front and back walls of a 3D cell moving with a fix vibrate base, gran/lj's law "
     "(sawtooth " SAWTOOTH_VERSION ")",
     nullptr, (lammpsplugin_factory2 *) &fix_creator<FixWallCell>},
    {"fix", "nve/disc",
     "Velocity Verlet for 2D disks (or a slab of them in 3D) with optional gravity "
     "(sawtooth " SAWTOOTH_VERSION ")",
     nullptr, (lammpsplugin_factory2 *) &fix_creator<FixNVEDisc>},
    {"command", "check_variable",
     "Range check of deck variables with a named error (sawtooth " SAWTOOTH_VERSION ")",
     (lammpsplugin_factory1 *) &command_creator<CheckVariable>, nullptr},
    {"command", "default_log",
     "The log into a run's directory when no -log was given (sawtooth " SAWTOOTH_VERSION ")",
     (lammpsplugin_factory1 *) &command_creator<DefaultLog>, nullptr},
};

extern "C" void sawtooth_register_styles(void *lmp, void *handle, void *regfunc)
{
  auto register_style = (lammpsplugin_regfunc) regfunc;
  for (const Style &s : STYLES) {
    lammpsplugin_t plugin;
    plugin.version = LAMMPS_VERSION;
    plugin.style = s.style;
    plugin.name = s.name;
    plugin.info = s.info;
    plugin.author = "sawtooth project";
    if (s.v1)
      plugin.creator.v1 = s.v1;
    else
      plugin.creator.v2 = s.v2;
    plugin.handle = handle;
    (*register_style)(&plugin, lmp);
  }
}
