// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// Reading and writing LAMMPS data files of atom_style sphere (the 2D scene with z = 0; a 3D
// file's spheres as they are).
#include "sawtooth_ref/data_file.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "sawtooth_ref/files.h"

namespace sawtooth_ref {

namespace {

constexpr double pi = 3.14159265358979323846;

std::string trim(const std::string &s)
{
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return "";
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

std::vector<std::string> words(const std::string &s)
{
  std::istringstream in(s);
  std::vector<std::string> out;
  for (std::string w; in >> w;)
    out.push_back(w);
  return out;
}

class Reader {
public:
  explicit Reader(const std::string &path) : path_(path), in_(path)
  {
    // a directory opens as a stream that reads nothing: named for what it is
    if (std::filesystem::is_directory(path))
      throw std::runtime_error("data file '" + path + "' is a directory");
    if (!in_)
      throw std::runtime_error("cannot open data file '" + path + "': " + std::strerror(errno));
  }

  // Next non-blank line with its comment removed; the raw text is kept for "Atoms # sphere".
  bool next(std::string &line, std::string &raw)
  {
    while (std::getline(in_, raw)) {
      ++lineNumber_;
      line = trim(raw.substr(0, raw.find('#')));
      if (!line.empty()) return true;
    }
    return false;
  }

  bool nextRaw(std::string &raw)
  {
    if (!std::getline(in_, raw)) return false;
    ++lineNumber_;
    return true;
  }

  [[noreturn]] void fail(const std::string &what) const
  {
    throw std::runtime_error(path_ + ":" + std::to_string(lineNumber_) + ": " + what);
  }

  double number(const std::string &word) const
  {
    char *end = nullptr;
    const double x = std::strtod(word.c_str(), &end);
    if (word.empty() || *end != '\0' || !std::isfinite(x)) fail("'" + word + "' is not a number");
    return x;
  }

  long integer(const std::string &word) const
  {
    char *end = nullptr;
    const long k = std::strtol(word.c_str(), &end, 10);
    if (word.empty() || *end != '\0') fail("'" + word + "' is not an integer");
    return k;
  }

private:
  std::string path_;
  std::ifstream in_;
  long lineNumber_ = 0;
};

bool isSectionName(const std::string &line)
{
  static const char *names[] = {"Atoms",     "Velocities",  "Masses",       "Bonds", "Angles",
                                "Dihedrals", "Impropers",   "Ellipsoids",   "Lines", "Triangles",
                                "Bodies",    "Pair Coeffs", "PairIJ Coeffs"};
  for (const char *n : names)
    if (line.rfind(n, 0) == 0) return true;
  return false;
}

} // namespace

double sphereDensity(double mass, double diameter)
{
  return mass / (4.0 * pi / 3.0 * std::pow(0.5 * diameter, 3));
}

double sphereMass(double density, double diameter)
{
  return 4.0 * pi / 3.0 * std::pow(0.5 * diameter, 3) * density;
}

DataSpheres readDataSpheres(const std::string &path)
{
  Reader reader(path);
  std::string line, raw;
  reader.nextRaw(raw); // title line

  long natoms = -1;
  double xlo = 0, xhi = 0, ylo = 0, yhi = 0, zlo = -0.5, zhi = 0.5;
  bool haveX = false, haveY = false;
  std::vector<DataSphere> atoms;
  std::map<long, std::pair<Eigen::Vector3d, Eigen::Vector3d>> velocities; // v, omega

  bool more = reader.next(line, raw);
  for (; more && !isSectionName(line); more = reader.next(line, raw)) {
    const std::vector<std::string> w = words(line);
    if (w.size() == 2 && w[1] == "atoms") {
      natoms = reader.integer(w[0]);
    } else if (w.size() == 3 && w[1] == "atom" && w[2] == "types") {
      // types other than 1 and 2 are rejected atom by atom
    } else if (w.size() == 4 && w[2] == "xlo" && w[3] == "xhi") {
      xlo = reader.number(w[0]);
      xhi = reader.number(w[1]);
      haveX = true;
    } else if (w.size() == 4 && w[2] == "ylo" && w[3] == "yhi") {
      ylo = reader.number(w[0]);
      yhi = reader.number(w[1]);
      haveY = true;
    } else if (w.size() == 4 && w[2] == "zlo" && w[3] == "zhi") {
      zlo = reader.number(w[0]);
      zhi = reader.number(w[1]);
    } else if (line.find("xy xz yz") != std::string::npos) {
      reader.fail("triclinic boxes are not supported");
    } else if (w.size() >= 2 && w[0] == "0") {
      // zero bonds, angles, ...: nothing to read
    } else {
      reader.fail("unsupported header line '" + line + "' (need a 2D orthogonal sphere system)");
    }
  }
  if (natoms < 0 || !haveX || !haveY) reader.fail("header lacks 'atoms', 'xlo xhi' or 'ylo yhi'");
  if (!(xhi > xlo && yhi > ylo)) reader.fail("the box is empty: need xlo < xhi and ylo < yhi");

  for (; more; more = reader.next(line, raw)) {
    if (line == "Atoms") {
      const auto hash = raw.find('#');
      if (hash != std::string::npos && trim(raw.substr(hash + 1)) != "sphere")
        reader.fail("Atoms section is '" + trim(raw.substr(hash + 1)) + "', need '# sphere'");
      for (long k = 0; k < natoms; ++k) {
        if (!reader.next(line, raw)) reader.fail("file ends inside the Atoms section");
        const std::vector<std::string> w = words(line);
        if (w.size() != 7 && w.size() != 10)
          reader.fail("Atoms line needs 'id type diameter density x y z [ix iy iz]'");
        DataSphere a;
        a.id = reader.integer(w[0]);
        a.type = static_cast<int>(reader.integer(w[1]));
        a.diameter = reader.number(w[2]);
        const double density = reader.number(w[3]);
        a.x = Eigen::Vector3d(reader.number(w[4]), reader.number(w[5]), reader.number(w[6]));
        a.ix = w.size() == 10 ? static_cast<int>(reader.integer(w[7])) : 0;
        if (a.type != 1 && a.type != 2)
          reader.fail("atom type " + w[1] + ": only 1 (grain) and 2 (base disk) are known");
        if (!(a.diameter > 0.0) || !(density > 0.0))
          reader.fail("atom " + w[0] + " needs diameter > 0 and density > 0");
        a.mass = sphereMass(density, a.diameter);
        atoms.push_back(a);
      }
    } else if (line == "Velocities") {
      for (long k = 0; k < natoms; ++k) {
        if (!reader.next(line, raw)) reader.fail("file ends inside the Velocities section");
        const std::vector<std::string> w = words(line);
        if (w.size() != 7) reader.fail("Velocities line needs 'id vx vy vz wx wy wz'");
        velocities[reader.integer(w[0])] = {
            Eigen::Vector3d(reader.number(w[1]), reader.number(w[2]), reader.number(w[3])),
            Eigen::Vector3d(reader.number(w[4]), reader.number(w[5]), reader.number(w[6]))};
      }
    } else {
      reader.fail("unsupported section '" + line + "'");
    }
  }
  if (static_cast<long>(atoms.size()) != natoms) reader.fail("no Atoms section");

  std::sort(atoms.begin(), atoms.end(),
            [](const DataSphere &a, const DataSphere &b) { return a.id < b.id; });
  for (std::size_t k = 1; k < atoms.size(); ++k)
    if (atoms[k].id == atoms[k - 1].id)
      throw std::runtime_error(path + ": atom id " + std::to_string(atoms[k].id) +
                               " appears twice");
  for (DataSphere &a : atoms) {
    const auto v = velocities.find(a.id);
    if (v != velocities.end()) std::tie(a.v, a.omega) = v->second;
  }
  return DataSpheres{xlo, xhi, ylo, yhi, zlo, zhi, atoms};
}

Scene readDataFile(const std::string &path)
{
  return planeScene(readDataSpheres(path), path);
}

Scene planeScene(const DataSpheres &data, const std::string &path)
{
  const double xlo = data.xlo, xhi = data.xhi;
  Scene scene;
  scene.box.xlo = xlo;
  scene.box.length = xhi - xlo;
  const double length = xhi - xlo;
  for (const DataSphere &a : data.atoms) {
    Eigen::Vector2d x(a.x.x(), a.x.y());
    int image = a.ix;
    // into the box, by whole box lengths at once: a far atom would take a loop forever
    const double shift = std::floor((x.x() - xlo) / length);
    if (!(std::fabs(shift) < 1e9))
      throw std::runtime_error(path + ": atom " + std::to_string(a.id) + " at x = " +
                               std::to_string(a.x.x()) + " lies 1e9 box lengths or more outside");
    if (shift != 0.0) {
      x.x() -= shift * length;
      image += static_cast<int>(shift);
    }
    if (x.x() >= xhi) { // round-off at the upper edge
      x.x() -= length;
      ++image;
    }
    if (a.type == 1) {
      scene.grains.add(a.id, x, Eigen::Vector2d(a.v.x(), a.v.y()), a.omega.z(), a.diameter, a.mass,
                       image);
    } else {
      scene.base.id.push_back(a.id);
      scene.base.rest.push_back(x);
      scene.base.diameter.push_back(a.diameter);
      scene.base.mass.push_back(a.mass);
    }
  }
  scene.valleyY = 0.0;
  if (scene.base.size() > 0) {
    scene.valleyY = scene.base.rest[0].y();
    for (const Eigen::Vector2d &r : scene.base.rest)
      scene.valleyY = std::min(scene.valleyY, r.y());
  }
  scene.box.yLow = std::max(data.ylo, scene.valleyY - 5.0);
  scene.box.yHigh = data.yhi;
  return scene;
}

void writeDataFile(const std::string &path, const Simulation &sim)
{
  const Grains &grains = sim.grains();
  const BaseDisks &base = sim.base();
  const Box &box = sim.box();

  const std::vector<AtomRef> order = atomsInIdOrder(grains, base);

  std::ostringstream out;
  out.precision(17);
  out << "LAMMPS data file written by sawtooth-ref at step " << sim.stepIndex() << ", time "
      << sim.time() << "\n\n"
      << order.size() << " atoms\n2 atom types\n\n"
      << box.xlo << " " << box.xlo + box.length << " xlo xhi\n"
      << box.yLow << " " << box.yHigh << " ylo yhi\n"
      << "-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n";
  for (const auto &[id, isBase, k] : order) {
    if (isBase) {
      const Eigen::Vector2d x = sim.basePosition(k);
      out << id << " 2 " << base.diameter[k] << " " << sphereDensity(base.mass[k], base.diameter[k])
          << " " << x.x() << " " << x.y() << " 0 0 0 0\n";
    } else {
      out << id << " 1 " << grains.diameter[k] << " "
          << sphereDensity(grains.mass[k], grains.diameter[k]) << " " << grains.x[k].x() << " "
          << grains.x[k].y() << " 0 " << grains.image[k] << " 0 0\n";
    }
  }
  out << "\nVelocities\n\n";
  for (const auto &[id, isBase, k] : order) {
    if (isBase)
      out << id << " 0 " << sim.baseVelocity() << " 0 0 0 0\n";
    else
      out << id << " " << grains.v[k].x() << " " << grains.v[k].y() << " 0 0 0 " << grains.omega[k]
          << "\n";
  }
  writeFileAtomically(path, out.str());
}

} // namespace sawtooth_ref
