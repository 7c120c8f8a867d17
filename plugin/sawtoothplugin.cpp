/* Registers every sawtooth style with LAMMPS: called by 'plugin load' in a PLUGIN-enabled LAMMPS,
   and directly by the lmp_sawtooth launcher, so both modes register the same list. */

#include "lammpsplugin.h"
#include "version.h"

#include "command_check_variable.h"
#include "fix_flow_strata.h"
#include "fix_nve_disc.h"
#include "fix_vibrate.h"
#include "pair_gran_lj.h"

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

static Fix *nve_disc_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixNVEDisc(lmp, argc, argv);
}

static Command *check_variable_creator(LAMMPS *lmp)
{
  return new CheckVariable(lmp);
}

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  auto register_style = (lammpsplugin_regfunc) regfunc;
  lammpsplugin_t plugin;
  plugin.version = LAMMPS_VERSION;
  plugin.author = "sawtooth project";
  plugin.handle = handle;

  plugin.style = "pair";
  plugin.name = "gran/lj";
  plugin.info = "Levanon-Rapaport grain contact: LJ repulsion, normal damping, capped friction";
  plugin.creator.v1 = (lammpsplugin_factory1 *) &gran_lj_creator;
  (*register_style)(&plugin, lmp);

  plugin.style = "fix";
  plugin.name = "flow/strata";
  plugin.info = "Stratified horizontal flow of a vibrated granular layer, in blocks";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &flow_strata_creator;
  (*register_style)(&plugin, lmp);

  plugin.style = "fix";
  plugin.name = "vibrate";
  plugin.info = "Rigid vibration A(1 - cos 2 pi f t) of a group along one axis, exact velocity";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &vibrate_creator;
  (*register_style)(&plugin, lmp);

  plugin.style = "fix";
  plugin.name = "nve/disc";
  plugin.info = "Velocity Verlet for 2D disks with optional gravity, in two passes";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &nve_disc_creator;
  (*register_style)(&plugin, lmp);

  plugin.style = "command";
  plugin.name = "check_variable";
  plugin.info = "Range check of deck variables with a named error";
  plugin.creator.v1 = (lammpsplugin_factory1 *) &check_variable_creator;
  (*register_style)(&plugin, lmp);
}
