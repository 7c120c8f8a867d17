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
#include "pair_gran_lj.h"
#include "sawtooth_provenance.h"

using namespace LAMMPS_NS;

static Pair *gran_lj_creator(LAMMPS *lmp)
{
  return new PairGranLJ(lmp);
}

static Fix *flow_strata_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixFlowStrata(lmp, argc, argv);
}

static Fix *flow_field_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixFlowField(lmp, argc, argv);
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

static Command *default_log_creator(LAMMPS *lmp)
{
  return new DefaultLog(lmp);
}

extern "C" void sawtooth_register_styles(void *lmp, void *handle, void *regfunc)
{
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
  plugin.name = "flow/field";
  plugin.info = "Flow field of a vibrated granular layer over one tooth and one base cycle, in "
                "blocks (sawtooth " SAWTOOTH_VERSION ")";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &flow_field_creator;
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

  plugin.name = "default_log";
  plugin.info = "The log into a run's directory when no -log was given (sawtooth " SAWTOOTH_VERSION
                ")";
  plugin.creator.v1 = (lammpsplugin_factory1 *) &default_log_creator;
  (*register_style)(&plugin, lmp);
}
