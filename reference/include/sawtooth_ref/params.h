// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// Run parameters of the reference kernel (names follow docs/model.md) and their command-line
// parsing.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sawtooth_ref/defaults.h"
#include "sawtooth_ref/json.h"

namespace sawtooth_ref {

enum class BaseShape { Sawtooth, Flat, Symmetric };
enum class ArmRule { Contact, Radius };
// The 3D cell (docs/model.md "The cell in 3D"): walls a gap apart, periodic in depth with period
// gap, or the z-locked slab of disks (the 2D limit).
enum class CellKind { Walls, Periodic, Slab };

struct Params {
  // Base geometry and motion.
  double frequency = defaults::frequency; // f, cycles per time unit
  int teeth = 20;                         // s
  int layers = 4;                         // h, rows of the initial grid
  double amplitude = defaults::amplitude; // A
  double toothHeight = 2.0;
  double gentle = 0.99; // projected fraction of the tooth taken by the gentle edge
  double width = 90.0;  // L, periodic in x
  double baseDiameter = 0.33;
  double baseSpacing = 0.165;
  BaseShape base = BaseShape::Sawtooth;
  bool mirror = false;

  // Grains and contact law.
  double dmin = 0.9;
  double dmax = 1.0;
  double gravity = defaults::gravity;
  double eps = defaults::eps;
  double gammaN = defaults::gammaN;
  double gammaS = defaults::gammaS;
  double mu = defaults::mu;
  ArmRule arms = ArmRule::Contact;

  // Integration and safety nets.
  double dt = defaults::dt;
  double skin = defaults::skin;
  double overlapLimit = defaults::overlapLimit;
  double stepLimit = defaults::stepLimit;
  std::optional<double> yTop; // grains above are lost: error

  // Protocol and measurement.
  long cycles = 1000;
  long equilibrate = 100;
  long blocks = 10;
  bool cyclesGiven = false;
  std::optional<long> steps;
  double dz = 1.2; // level thickness
  std::optional<int> nlevels;
  std::uint64_t seed = 12345;
  bool strata = true;
  // The flow field (field.json, field.npy): bins across a tooth, of height dz, of the phase.
  bool field = false;
  int fieldNx = 20;
  int fieldNz = 20;
  int fieldNphase = 8;
  long fieldEvery = 10;     // steps between samples, dividing the steps per cycle
  bool fieldMoving = false; // height above the base where it is now, else at the cycle's start
  std::optional<long> fieldBlocks; // auto: blocks
  bool fieldForces = false;        // the levels' horizontal momentum balance (field.forces.npy)

  // Files.
  std::string out = "runs/scene";
  std::string control = "none"; // read at every block end: "stop" ends the run there
  std::string fromData;
  // 3: the cell of spheres in 3D (cell, gap, mu_w, gamma_s_w), built or read from a data file
  int dimension = 2;
  CellKind cell = CellKind::Walls;
  double gap = 1.05;
  std::optional<double> muW, gammaSW; // the walls' mu and gamma_s; unset (mu, gamma_s): the grains'
  std::string writeData;
  std::string dumpForces;
  std::string trajectory;
  long every = 1;
  bool image = false; // snapshot.dump of every atom at the end (the Fig. 1 picture)

  bool help = false;
  // What parsing the command line warns about (an option given more than once).
  std::vector<std::string> warnings;

  // N = round(1/(f dt)): the base is at its lowest exactly every N steps.
  long stepsPerCycle() const;
  // dt actually integrated with, 1/(f N).
  double dtUsed() const;
  // nlevels, or ceil((tooth_height + 3 h + 10)/dz) when not given.
  int levelCount() const;
  // --steps alone is a plain run for cross-checks; with --cycles as well it is measured.
  bool measuring() const { return !steps || cyclesGiven; }
  long totalSteps() const;
  long blockCycles() const { return (cycles - equilibrate) / blocks; }
  long fieldBlockCount() const { return fieldBlocks.value_or(blocks); }
  long fieldBlockCycles() const { return (cycles - equilibrate) / fieldBlockCount(); }
  bool controlled() const { return control != "none"; }
  double wallMu() const { return muW.value_or(mu); }
  double wallGammaS() const { return gammaSW.value_or(gammaS); }
  // Depths of the cell's initial grid, max(1, floor(gap)); one in the slab.
  int depths() const;
  // Top of the box for the built scene, the deck's formula: valley + tooth_height + 2A + 3 h
  // + 2 (2 pi f A)^2/g + 20, the highest a grain thrown up by the base flies. Needs g > 0.
  double defaultTop() const;
};

// The longest run, in steps: LAMMPS's `run` takes at most 2^31 - 1, and the kernel keeps the
// same limit so that both engines accept the same runs.
inline constexpr long maxRunSteps = 2147483647;
// Steps per cycle round(1/(f dt)): at least 2, as the deck asks, and at most 1e9.
inline constexpr long minStepsPerCycle = 2;
inline constexpr long maxStepsPerCycle = 1000000000;

// A bad command line; the message names the option, the value and the allowed range.
class UsageError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

Params parseCommandLine(const std::vector<std::string> &args);
std::string usageText();
// Every command-line parameter with its effective value, as one JSON object.
Json parametersJson(const Params &params);

} // namespace sawtooth_ref
