// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// LAMMPS data files: a hand-written file is read with LAMMPS' conventions, a path that is no
// data file is named, and writing then reading a state gives it back.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "sawtooth_ref/data_file.h"
#include "sawtooth_ref/integrator.h"

using namespace sawtooth_ref;
using Eigen::Vector2d;

namespace {

std::string temporaryPath(const std::string &name)
{
  return ::testing::TempDir() + "sawtooth_ref_" + name;
}

void writeText(const std::string &path, const std::string &text)
{
  std::ofstream(path) << text;
}

const double pi = std::acos(-1.0);

} // namespace

TEST(DataFile, ReadsLammpsSphereConventions)
{
  const std::string path = temporaryPath("hand.data");
  // density 6/pi with d = 1 is unit mass under LAMMPS' (4 pi/3) r^3 rule.
  writeText(path, "LAMMPS data file\n\n3 atoms\n2 atom types\n\n0 10 xlo xhi\n-5 40 ylo yhi\n"
                  "-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n"
                  "3 2 0.33 1.0 2.0 0.5 0 0 0 0\n"
                  "1 1 1.0 1.909859317102744 4.5 3.0 0 1 0 0\n"
                  "2 1 0.9 1.0 11.0 3.0 0.0 0 0 0\n\nVelocities\n\n"
                  "1 0.1 -0.2 0 0 0 0.7\n2 0 0 0 0 0 0\n3 0 9 0 0 0 0\n");
  const Scene scene = readDataFile(path);
  ASSERT_EQ(scene.grains.size(), 2u);
  ASSERT_EQ(scene.base.size(), 1u);
  EXPECT_EQ(scene.grains.id[0], 1);
  EXPECT_NEAR(scene.grains.mass[0], 1.0, 1e-14);
  EXPECT_NEAR(scene.grains.mass[1], 4.0 * pi / 3.0 * std::pow(0.45, 3), 1e-14);
  EXPECT_EQ(scene.grains.v[0], Vector2d(0.1, -0.2));
  EXPECT_EQ(scene.grains.omega[0], 0.7);
  EXPECT_EQ(scene.grains.image[0], 1);
  EXPECT_NEAR(scene.grains.x[1].x(), 1.0, 1e-14) << "x = 11 is wrapped into [0, 10)";
  EXPECT_EQ(scene.grains.image[1], 1);
  EXPECT_EQ(scene.base.rest[0], Vector2d(2.0, 0.5));
  EXPECT_EQ(scene.valleyY, 0.5);
  EXPECT_EQ(scene.box.length, 10.0);
  EXPECT_EQ(scene.box.yHigh, 40.0);
  EXPECT_EQ(scene.box.yLow, -4.5) << "5 below the valley line is lost even if the box is larger";
  std::remove(path.c_str());
}

TEST(DataFile, RejectsWhatItCannotRepresent)
{
  const std::string path = temporaryPath("bad.data");
  writeText(path, "title\n\n1 atoms\n3 atom types\n0 10 xlo xhi\n0 10 ylo yhi\n-0.5 0.5 zlo zhi\n\n"
                  "Atoms # sphere\n\n1 3 1.0 1.0 1 1 0\n");
  try {
    readDataFile(path);
    FAIL() << "type 3 must be rejected";
  } catch (const std::runtime_error &e) {
    EXPECT_NE(std::string(e.what()).find("atom type 3"), std::string::npos) << e.what();
  }
  writeText(path, "title\n\n1 atoms\n0 10 xlo xhi\n0 10 ylo yhi\n\nAtoms # atomic\n\n1 1 1 1\n");
  EXPECT_THROW(readDataFile(path), std::runtime_error);
  // an atom 1e299 box lengths away: refused at once (wrapping it a box length at a time never
  // ends), and an empty box
  const std::string far = "title\n\n1 atoms\n0 10 xlo xhi\n0 10 ylo yhi\n\nAtoms # sphere\n\n"
                          "1 1 1.0 1.0 1e300 1 0\n";
  writeText(path, far);
  try {
    readDataFile(path);
    FAIL() << "a far atom must be rejected";
  } catch (const std::runtime_error &e) {
    EXPECT_NE(std::string(e.what()).find("atom 1 at x = "), std::string::npos) << e.what();
  }
  writeText(path, "title\n\n1 atoms\n0 0 xlo xhi\n0 10 ylo yhi\n\nAtoms # sphere\n\n"
                  "1 1 1.0 1.0 0 1 0\n");
  EXPECT_THROW(readDataFile(path), std::runtime_error);
  std::remove(path.c_str());
}

TEST(DataFile, ADirectoryOrAMissingFileIsNamedForWhatItIs)
{
  const std::string dir = temporaryPath("a_directory");
  std::filesystem::create_directories(dir);
  const auto message = [](const std::string &path) {
    try {
      readDataFile(path);
    } catch (const std::runtime_error &e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message(dir), "data file '" + dir + "' is a directory");
  EXPECT_EQ(message(dir + "/missing.data"),
            "cannot open data file '" + dir + "/missing.data': No such file or directory");
}

TEST(DataFile, WriteThenReadGivesTheStateBack)
{
  Params p;
  p.layers = 1;
  p.teeth = 9;
  ForceField ff;
  ff.law = ContactCoeffs{p.eps, p.gammaN, p.gammaS, p.mu};
  ff.gravity = p.gravity;
  Simulation sim(buildScene(p), ff, BaseMotion{p.amplitude, p.frequency, p.stepsPerCycle()},
                 IntegratorSettings{p.dtUsed(), 0.3, 0.7});
  sim.setup();
  for (int k = 0; k < p.stepsPerCycle(); ++k)
    sim.step(); // base back at its lowest

  const std::string path = temporaryPath("roundtrip.data");
  writeDataFile(path, sim);
  const Scene back = readDataFile(path);
  const Grains &g = sim.grains();
  ASSERT_EQ(back.grains.size(), g.size());
  ASSERT_EQ(back.base.size(), sim.base().size());
  for (std::size_t i = 0; i < g.size(); ++i) {
    EXPECT_EQ(back.grains.id[i], g.id[i]);
    EXPECT_EQ(back.grains.x[i], g.x[i]);
    EXPECT_EQ(back.grains.v[i], g.v[i]);
    EXPECT_EQ(back.grains.omega[i], g.omega[i]);
    EXPECT_EQ(back.grains.image[i], g.image[i]);
    EXPECT_NEAR(back.grains.mass[i], g.mass[i], 1e-14 * g.mass[i]);
  }
  for (std::size_t b = 0; b < back.base.size(); ++b)
    EXPECT_EQ(back.base.rest[b], sim.basePosition(b));
  EXPECT_EQ(back.box.length, sim.box().length);
  EXPECT_EQ(back.box.yHigh, sim.box().yHigh);
  EXPECT_EQ(back.box.yLow, sim.box().yLow);
  std::remove(path.c_str());
}
