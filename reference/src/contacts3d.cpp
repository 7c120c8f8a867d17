// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// The contacts of a 3D data file through the 3D law, written as a table (sawtooth-ref
// --dimension 3).
#include "sawtooth_ref/contacts3d.h"

#include <cmath>
#include <cstdio>

#include "sawtooth_ref/contact3d.h"
#include "sawtooth_ref/files.h"

namespace sawtooth_ref {

namespace {

template <ArmRule Arms>
std::vector<std::array<double, 6>> allPairs(const DataSpheres &data, const ContactCoeffs &law)
{
  using Full = Variant<true, true, Arms>;
  const std::vector<DataSphere> &atoms = data.atoms;
  const double length = data.xhi - data.xlo;
  std::vector<std::array<double, 6>> out(atoms.size(), std::array<double, 6>{});
  for (std::size_t i = 0; i < atoms.size(); ++i)
    for (std::size_t j = i + 1; j < atoms.size(); ++j) {
      if (atoms[i].type == 2 && atoms[j].type == 2) continue; // base disks do not interact
      Eigen::Vector3d rij = atoms[i].x - atoms[j].x;
      rij.x() -= length * std::round(rij.x() / length);
      const PairForce3 p =
          pairForce3<Full>(rij, atoms[i].v - atoms[j].v, atoms[i].omega, atoms[j].omega,
                           atoms[i].diameter, atoms[j].diameter, law);
      for (int k = 0; k < 3; ++k) {
        out[i][k] += p.onI[k];
        out[j][k] -= p.onI[k];
        out[i][3 + k] += p.torqueI[k];
        out[j][3 + k] += p.torqueJ[k];
      }
    }
  return out;
}

} // namespace

std::vector<std::array<double, 6>> contacts3d(const DataSpheres &data, const ContactCoeffs &law,
                                              ArmRule arms)
{
  return arms == ArmRule::Contact ? allPairs<ArmRule::Contact>(data, law)
                                  : allPairs<ArmRule::Radius>(data, law);
}

int writeContacts3d(const Params &p)
{
  const DataSpheres data = readDataSpheres(p.fromData);
  const ContactCoeffs law{p.eps, p.gammaN, p.gammaS, p.mu};
  const std::vector<std::array<double, 6>> forces = contacts3d(data, law, p.arms);
  std::string text = formatText(
      "# id fx fy fz tx ty tz  (the 3D contacts of %s: eps %.17g gamma_n %.17g gamma_s %.17g mu "
      "%.17g, %s arms; periodic in x)\n",
      p.fromData.c_str(), p.eps, p.gammaN, p.gammaS, p.mu,
      p.arms == ArmRule::Contact ? "contact" : "radius");
  for (std::size_t k = 0; k < data.atoms.size(); ++k) {
    const std::array<double, 6> &f = forces[k];
    text += formatText("%ld %.17g %.17g %.17g %.17g %.17g %.17g\n", data.atoms[k].id, f[0], f[1],
                       f[2], f[3], f[4], f[5]);
  }
  writeFileAtomically(p.dumpForces, text);
  std::printf("sawtooth-ref: the 3D contacts of %zu spheres from %s written to %s\n",
              data.atoms.size(), p.fromData.c_str(), p.dumpForces.c_str());
  return 0;
}

} // namespace sawtooth_ref
