// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* fix base/contact: the contacts of a group of grains with a rigid vibrating base (the atoms of
   a fix vibrate), found from the base's rest positions and its one displacement instead of
   through LAMMPS's neighbour lists, and computed with pair gran/lj's contact law and limits; in
   3D each base disk is a rod along z (the contact in the xy plane, the 3D law). */

#ifndef SAWTOOTH_FIX_BASE_CONTACT_H
#define SAWTOOTH_FIX_BASE_CONTACT_H

#include "fix.h"

#include "contact_batch.h"
#include "contact_law.h"

#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace LAMMPS_NS {

class FixBaseContact : public Fix {
 public:
  FixBaseContact(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  double compute_scalar() override;
  double compute_vector(int) override;
  double memory_usage() override;

  // The base's horizontal force on each grain it touched on the step of its last forces:
  // (local index, fx), valid until the atoms move to another rank or are sorted (nullptr for
  // another step).
  const std::vector<std::pair<int, double>> *horizontal_forces(bigint step) const
  {
    return step == forces_step ? &on_grain_x : nullptr;
  }

 private:
  std::string vibrate_id;
  double skin;    // a grain's base partners are those within contact range + skin
  double inner_shell, inner_slack_sq, reselect_sq;
  class FixVibrate *vibrate = nullptr;
  class PairGranLJ *pair = nullptr;

  // The base on every rank, in tag order: rest positions (phase 0) and radii.
  struct Disk {
    double x, y, radius;
    tagint tag;
    int type;
  };
  std::vector<Disk> base;
  std::vector<tagint> base_tags;    // base[k].tag, for the limit stops
  double base_ylo = 0.0, base_yhi = 0.0, base_rmax = 0.0;
  double grain_rmax = 0.0;      // the largest grain radius at the run's start: sets the cells
  std::vector<char> checked;    // grain types whose pairs with the base types were checked
  // the disks binned by rest position: cells at least one grain's partner range wide
  double cell_xlo = 0.0, cell_ylo = 0.0, cell_wx = 1.0, cell_wy = 1.0;
  int ncx = 0, ncy = 0;
  bool periodic_x = false;
  std::vector<int> cell_first, cell_disks;

  // Per grain, by tag (so that a grain keeps its partners through LAMMPS's sorting and
  // migration): its reference position in the base's frame when its partners were listed, and
  // the slot of its partners, if it has any: the disks' image positions at rest (periodic shift
  // included), radii and indices in base, `capacity` per slot.
  struct Partner {
    double x, y, radius;
    int disk;
  };
  // Of those, its inner partners (`inner`, same slot): the ones within contact range +
  // inner_shell of its position when they were selected, in partner order. While the grain is
  // within the shell of that position no other partner can touch it: the force pass tests only
  // those, and finds the same contacts in the same order. They are selected again from its
  // partners while that position is within skin - inner_shell of the reference, so that a grain
  // within the shell of it is within the skin of the reference; else it is listed again.
  // The one test of each step is against (test_x, test_y): the inner partners' position and
  // the shell, or, for a grain without partners, its reference and how far it may move from it
  // before it could touch a disk or a disk could come within its skin.
  struct Grain {    // as made: never listed (a NaN position fails every test)
    double test_x = std::numeric_limits<double>::quiet_NaN(), test_y = 0.0, test_sq = 0.0;
    double ref_x = 0.0, ref_y = 0.0;
    double radius = 0.0;    // its radius and type when listed: listed again if they change
    int type = 0, npartners = 0, ninner = 0, slot = -1;
  };
  std::vector<Grain> by_tag;         // kept between LAMMPS's builds, when local order changes
  std::vector<int> local_grains;     // local indices of the group's atoms, since the last build
  std::vector<tagint> local_tags;    // and their tags
  std::vector<Grain> local_state;    // and their state, in that order
  std::vector<int> near;             // this step: those with partners (indices into the three)
  std::vector<Partner> partners;     // per slot: the grain's partners, `capacity` of them
  std::vector<Partner> inner;        // per slot: its partners within the inner shell
  std::vector<int> free_slots;
  int nslots = 0;
  int capacity = 16;
  std::vector<Partner> found;    // one grain's, while it is listed
  bigint seen_build = -1;        // LAMMPS's last reneighbouring this fix has seen

  std::vector<Sawtooth::ContactCoeffs> law;            // [grain type][base type], (ntypes+1)^2
  const Sawtooth::ContactCoeffs *one_law = nullptr;    // &law[...] if every pair has it
  Sawtooth::ContactBatch batch;
  Sawtooth::ContactBatch3 batch3;    // in 3D: the rods' contacts of batch, for the 3D law
  bool contact_arms = true;
  Sawtooth::ContactLimits limits;
  double energy = 0.0;
  bigint forces_step = -1, energy_step = -1;    // the steps of the last forces and energy
  double contact_energy() const;
  double on_base[2] = {0.0, 0.0}, on_base_all[2] = {0.0, 0.0};    // force of the grains on it
  bigint on_base_step = -1;
  std::vector<std::pair<int, double>> on_grain_x;    // this step's, for horizontal_forces

  void gather_base();
  void bin_base();
  void forget_all();
  void widen();
  void list(int i, Grain &g, double displacement);
  void select_inner(Grain &g, double px, double py);
  void moved(int i, Grain &g, double displacement);
  void release(Grain &g);
  bool three_d = false;    // dimension 3: the disks are rods along z, the grains spheres
  template <bool CONTACT_ARMS, bool THREE_D> void compute(int vflag);
  template <bool CONTACT_ARMS> void flush(int contacts, int runs);
  template <bool CONTACT_ARMS> void flush_3d(int contacts, int runs, double base_speed);
};

}    // namespace LAMMPS_NS

#endif
