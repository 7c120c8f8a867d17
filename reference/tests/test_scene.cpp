// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// The sizes a built scene would have, refused before any atom is made when a parameter makes
// them absurd, with the parameters they come from named.
#include <gtest/gtest.h>

#include <string>

#include "sawtooth_ref/scene.h"

using namespace sawtooth_ref;

namespace {

// The message of the UsageError building the scene raises ("" if it builds).
std::string refusal(const Params &p)
{
  try {
    buildScene(p);
  } catch (const UsageError &e) {
    return e.what();
  }
  return "";
}

bool mentions(const std::string &text, const std::string &part)
{
  return text.find(part) != std::string::npos;
}

} // namespace

TEST(SceneSizes, TooManyBaseDisksNameWidthTeethAndSpacing)
{
  Params p;
  p.baseSpacing = 1e-300; // 1e302 disks: more than any integer holds
  std::string m = refusal(p);
  EXPECT_TRUE(mentions(m, "--width 90") && mentions(m, "--s 20") &&
              mentions(m, "--base_spacing 1e-300") && mentions(m, "fewer than 1e+07"))
      << m;
  p = Params();
  p.width = 1e308;
  m = refusal(p);
  EXPECT_TRUE(mentions(m, "--width 1e+308") && mentions(m, "--base_spacing")) << m;
  // a flat base: round(width/spacing) disks; 2e6 of 0.5 each is 1e6 wide (then 4e6 grains)
  p = Params();
  p.base = BaseShape::Flat;
  p.width = 1e7;
  p.baseSpacing = 0.5; // 2e7 disks
  m = refusal(p);
  EXPECT_TRUE(mentions(m, "--width 1e+07") && mentions(m, "--base_spacing 0.5") &&
              mentions(m, "2e+07 disks"))
      << m;
}

TEST(SceneSizes, ABoxTooHighNamesWhatMakesItsTop)
{
  // the top tooth_height + 2 A + 3 h + 2 (2 pi f A)^2/g + 20: g -> 0 sends it to infinity
  Params p;
  p.gravity = 1e-300;
  std::string m = refusal(p);
  EXPECT_TRUE(mentions(m, "--h 4") && mentions(m, "--A 1") && mentions(m, "--f 0.5") &&
              mentions(m, "--g 1e-300") && mentions(m, "--tooth_height 2") &&
              mentions(m, "below 1e+09"))
      << m;
  p = Params();
  p.yTop = 1e300;
  m = refusal(p);
  EXPECT_TRUE(mentions(m, "--y_top") && mentions(m, "below 1e+09")) << m;
  p = Params();
  p.layers = 10;
  p.yTop = 1e6;
  EXPECT_EQ(refusal(p), "") << "a box a million high is allowed";
}
