/* Registers every sawtooth style with LAMMPS: called by 'plugin load' in a PLUGIN-enabled LAMMPS,
   and directly by the lmp_sawtooth launcher, so both modes register the same list. */

#include "lammpsplugin.h"
#include "version.h"

#include "pair_gran_lj.h"

using namespace LAMMPS_NS;

static Pair *gran_lj_creator(LAMMPS *lmp)
{
  return new PairGranLJ(lmp);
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
}
