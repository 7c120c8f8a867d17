// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* pair_style gran/lj: the Levanon-Rapaport grain contact (LJ repulsion with per-atom diameters,
   normal damping, Coulomb-capped tangential damping with rotation) for granular layers of disks
   in 2D and of spheres in 3D. */

#ifndef SAWTOOTH_PAIR_GRAN_LJ_H
#define SAWTOOTH_PAIR_GRAN_LJ_H

#include "pair.h"

#include "contact_batch.h"
#include "contact_law.h"
#include "pair_list.h"

#include <vector>

namespace LAMMPS_NS {

class PairGranLJ : public Pair {
 public:
  PairGranLJ(class LAMMPS *);
  ~PairGranLJ() override;

  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  double single(int, int, int, int, double, double, double, double &) override;
  // contact range of one atom with its own kind, and of two radii (for 'neighbor multi')
  double atom2cut(int) override;
  double radii2cut(double, double) override;

  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;
  void write_data(FILE *) override;
  void write_data_all(FILE *) override;
  double memory_usage() override;

  // For fix base/contact, which computes the contacts of a rigid base with this law: the
  // coefficients of a type pair, whether the arms are the contact point's, the limits at the
  // current time step, and whether a type pair is left out of the lists.
  Sawtooth::ContactCoeffs pair_coeffs(int i, int j) const;
  bool contact_point_arms() const { return contact_arms != 0; }
  Sawtooth::ContactLimits limits() const;
  bool type_pair_excluded(int i, int j) const;

 private:
  double **eps, **gamma_n, **gamma_s, **mu;
  double **cut_user;      // explicit cutoff from pair_coeff, or -1 (automatic)
  double *maxrad_type;    // largest radius per type over all ranks, set in init_style
  std::vector<Sawtooth::ContactCoeffs> table;    // (ntypes+1)^2 packed copy for the batches
  int contact_arms;        // 1: arms a_i = r sigma_i/(sigma_i+sigma_j); 0: the radii (Rapaport)
  double overlap_limit;    // error when r < overlap_limit * sigma_ij (0 = no check)
  double step_limit;       // error when a step moves a pair by more than step_limit sigma_ij

  // Whose neighbour list the contacts come from: its own (Sawtooth::PairList, rebuilt whenever
  // LAMMPS reneighbours) where that gives the pairs LAMMPS's would, else LAMMPS's.
  enum ListMode { LIST_AUTO, LIST_OWN, LIST_LAMMPS };
  int list_mode;
  bool own_list = false;
  Sawtooth::PairList own;
  std::vector<double> own_reach_sq;      // LAMMPS's cutoff of each type pair, 0: not listed
  int own_nlocal = -1, own_nall = -1;    // the atoms at its last build (-1: none since init)
  bigint init_natoms = 0;                // the atoms at the last init
  const char *own_list_obstacle() const;
  void build_own_list();

  Sawtooth::ListContacts contacts;         // the law's variant and its batches
  Sawtooth::ContactCoeffs common_law{};    // the coefficients of type pair 1 1, and
  bool one_law = false;                    // whether every type pair has them: none gathered
  bool three_d = false;                    // dimension 3: the 3D law, omega and torque as 3-vectors
  static void tally(void *self, int i, int j, int nlocal, int newton, double evdwl, double fx,
                    double fy, double fz, double dx, double dy, double dz);
  double single_3d(int i, int j, int itype, int jtype, double rsq, double &fforce);

  void allocate();
  void multi_binning_warning();
  void damping_stability_warnings();
};

}    // namespace LAMMPS_NS

#endif
