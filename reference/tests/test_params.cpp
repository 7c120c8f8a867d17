// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// Command-line parsing: defaults, spellings, and messages that name option, value and range.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "sawtooth_ref/json.h"
#include "sawtooth_ref/params.h"

using namespace sawtooth_ref;

namespace {

Params parse(std::vector<std::string> args)
{
  return parseCommandLine(args);
}

// The message of the UsageError a command line raises ("" if it parses).
std::string failure(std::vector<std::string> args)
{
  try {
    parseCommandLine(args);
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

TEST(CommandLine, DefaultsArePaperValues)
{
  const Params p = parse({});
  EXPECT_EQ(p.frequency, 0.5);
  EXPECT_EQ(p.teeth, 20);
  EXPECT_EQ(p.layers, 4);
  EXPECT_EQ(p.width, 90.0);
  EXPECT_EQ(p.gammaN, 5.0);
  EXPECT_EQ(p.mu, 0.5);
  EXPECT_EQ(p.stepsPerCycle(), 400);
  EXPECT_EQ(p.levelCount(), 20) << "ceil((2 + 3*4 + 10)/1.2) = ceil(20) = 20";
  EXPECT_TRUE(p.measuring());
  EXPECT_EQ(p.totalSteps(), 400000);
}

TEST(CommandLine, BothSpellingsAndBothSeparators)
{
  const Params p =
      parse({"--tooth-height", "3", "--gamma_n=2.5", "--base=flat", "--mirror", "yes"});
  EXPECT_EQ(p.toothHeight, 3.0);
  EXPECT_EQ(p.gammaN, 2.5);
  EXPECT_EQ(p.base, BaseShape::Flat);
  EXPECT_TRUE(p.mirror);
  EXPECT_EQ(parse({"--tooth_height=4"}).toothHeight, 4.0);
}

TEST(CommandLine, StepsPerCycleIsRoundedAndDtAdjusted)
{
  const Params p = parse({"--f", "0.3"});
  EXPECT_EQ(p.stepsPerCycle(), 667); // 1/(0.3 * 0.005) = 666.67
  EXPECT_NEAR(p.dtUsed(), 1.0 / (0.3 * 667), 1e-18);
  EXPECT_NEAR(p.stepsPerCycle() * p.dtUsed() * 0.3, 1.0, 1e-15);
}

TEST(CommandLine, StepsAloneDoNotMeasure)
{
  const Params plain = parse({"--steps", "100"});
  EXPECT_FALSE(plain.measuring());
  EXPECT_EQ(plain.totalSteps(), 100);
  const Params measured = parse({"--steps", "100", "--cycles", "30", "--equilibrate", "10"});
  EXPECT_TRUE(measured.measuring());
  EXPECT_EQ(measured.totalSteps(), 100);
}

TEST(CommandLine, BadValuesNameOptionValueAndRange)
{
  std::string m = failure({"--gentle", "1.5"});
  EXPECT_TRUE(mentions(m, "--gentle") && mentions(m, "1.5") &&
              mentions(m, "a real number in [0, 1]"))
      << m;
  m = failure({"--s", "20.5"});
  EXPECT_TRUE(mentions(m, "--s") && mentions(m, "20.5") && mentions(m, "integer")) << m;
  m = failure({"--h", "0"});
  EXPECT_TRUE(mentions(m, "--h") && mentions(m, "an integer in [1, 100000]")) << m;
  m = failure({"--f", "fast"});
  EXPECT_TRUE(mentions(m, "--f") && mentions(m, "fast") && mentions(m, "(0, inf)")) << m;
  m = failure({"--dt", "-0.1"});
  EXPECT_TRUE(mentions(m, "--dt") && mentions(m, "a real number in (0, inf)")) << m;
  m = failure({"--arms", "sideways"});
  EXPECT_TRUE(mentions(m, "--arms") && mentions(m, "contact | radius")) << m;
  m = failure({"--dz", "0"});
  EXPECT_TRUE(mentions(m, "--dz")) << m;
  m = failure({"--blocks", "0"});
  EXPECT_TRUE(mentions(m, "--blocks")) << m;
  // The deck's bounds (inputs/parameters.lmp): a seed LAMMPS takes, a diameter at most the unit.
  m = failure({"--seed", "0"});
  EXPECT_TRUE(mentions(m, "--seed") && mentions(m, "[1, 900000000]")) << m;
  m = failure({"--dmax", "1.5"});
  EXPECT_TRUE(mentions(m, "--dmax") && mentions(m, "(0, 1]")) << m;
  EXPECT_EQ(failure({"--tooth_height", "0"}), "") << "a flat-topped base is allowed";
}

TEST(CommandLine, InconsistentCombinationsAreRejected)
{
  std::string m = failure({"--cycles", "60", "--equilibrate", "10", "--blocks", "7"});
  EXPECT_TRUE(mentions(m, "--blocks") && mentions(m, "50")) << m;
  m = failure({"--dmin", "1.1"});
  EXPECT_TRUE(mentions(m, "dmin") && mentions(m, "dmax")) << m;
  m = failure({"--cycles", "10", "--equilibrate", "10"});
  EXPECT_TRUE(mentions(m, "--equilibrate")) << m;
  EXPECT_EQ(failure({"--cycles", "60", "--equilibrate", "10", "--blocks", "5"}), "");
}

TEST(CommandLine, IntegersAreDecimalIntegersOnly)
{
  // as the deck takes them: [+-]?[0-9]+, each refusal naming the allowed range
  for (const char *bad : {"0x10", "2.0", "2e1", "1_000", " 10", "10 ", "", "+", "1,000"}) {
    const std::string m = failure({"--s", bad});
    EXPECT_TRUE(mentions(m, "--s") && mentions(m, std::string("'") + bad + "'") &&
                mentions(m, "an integer in [1, 100000]"))
        << bad << ": " << m;
  }
  EXPECT_EQ(parse({"--s", "+16"}).teeth, 16);
  EXPECT_EQ(parse({"--s", "016"}).teeth, 16) << "decimal, not octal";
  const std::string m = failure({"--cycles", "99999999999999999999999"});
  EXPECT_TRUE(mentions(m, "out of range") && mentions(m, "[1, 100000000]")) << m;
}

TEST(CommandLine, RealsAreDecimalNumbersOnly)
{
  for (const char *bad : {"0x1p-1", "0x10", "inf", "nan", "1e", ".", "5e+", "1e999", "0.5f"}) {
    const std::string m = failure({"--f", bad});
    EXPECT_TRUE(mentions(m, "--f") && mentions(m, "(0, inf)")) << bad << ": " << m;
  }
  EXPECT_EQ(parse({"--f", "5e-1"}).frequency, 0.5);
  EXPECT_EQ(parse({"--f", ".5"}).frequency, 0.5);
  EXPECT_EQ(parse({"--f", "+0.5"}).frequency, 0.5);
  EXPECT_EQ(parse({"--A", "2."}).amplitude, 2.0);
}

TEST(CommandLine, StepsPerCycleBetweenTwoAndABillionNamingFAndDt)
{
  // round(1/(f dt)) >= 2 <=> dt <= 1/(1.5 f); <= 1e9 <=> dt > 1/((1e9 + 0.5) f)
  for (const char *dt : {"1e-12", "1.9", "1.34", "1e-300"}) {
    const std::string m = failure({"--f", "0.5", "--dt", dt});
    EXPECT_TRUE(mentions(m, "--f 0.5") && mentions(m, "--dt") && mentions(m, "round(1/(f dt))") &&
                mentions(m, "[2, 1000000000]"))
        << dt << ": " << m;
  }
  EXPECT_EQ(parse({"--f", "0.5", "--dt", "1.33"}).stepsPerCycle(), 2);
  EXPECT_EQ(parse({"--f", "0.5", "--dt", "2.1e-9", "--cycles", "1", "--equilibrate", "0",
                   "--blocks", "1"})
                .stepsPerCycle(),
            952380952);
}

TEST(CommandLine, AMeasuredRunHasAtMostLammpsRunLimitOfSteps)
{
  // cycles x round(1/(f dt)) <= 2^31 - 1, LAMMPS's `run` limit, kept by both engines
  const std::string m = failure({"--cycles", "100000000", "--equilibrate", "0", "--blocks", "1"});
  EXPECT_TRUE(mentions(m, "--cycles 100000000") && mentions(m, "--f 0.5") &&
              mentions(m, "--dt 0.005") && mentions(m, "4e+10") && mentions(m, "2147483647"))
      << m;
  EXPECT_EQ(failure({"--cycles", "5368709", "--equilibrate", "0", "--blocks", "1"}), "")
      << "5368709 x 400 = 2147483600 steps";
  EXPECT_NE(failure({"--cycles", "5368710", "--equilibrate", "0", "--blocks", "1"}), "");
  EXPECT_EQ(failure({"--steps", "10", "--dt", "1e-7"}), "")
      << "a plain run's length is its --steps, not cycles x steps per cycle";
  EXPECT_TRUE(mentions(failure({"--steps", "2147483648"}), "--steps"));
}

TEST(CommandLine, ARepeatedOptionIsWarnedAboutAndTheFirstValueKept)
{
  const Params p = parse({"--s", "10", "--h", "3", "--s=5", "--tooth-height", "1", "--tooth_height",
                          "2", "--s", "abc"});
  EXPECT_EQ(p.teeth, 10) << "the first value wins, as LAMMPS keeps the first -var";
  EXPECT_EQ(p.toothHeight, 1.0) << "- and _ name the same option";
  ASSERT_EQ(p.warnings.size(), 2u);
  EXPECT_TRUE(mentions(p.warnings[0], "--s is given 3 times") &&
              mentions(p.warnings[0], "first value (10)"))
      << p.warnings[0];
  EXPECT_TRUE(mentions(p.warnings[1], "--tooth_height is given 2 times")) << p.warnings[1];
  EXPECT_TRUE(parse({"--s", "10", "--h", "3"}).warnings.empty());
}

TEST(CommandLine, TheControlFileIsNoneUnlessGiven)
{
  EXPECT_FALSE(parse({}).controlled());
  EXPECT_EQ(parametersJson(parse({}))["control"], "none");
  const Params p = parse({"--control", "runs/x/control"});
  EXPECT_TRUE(p.controlled());
  EXPECT_EQ(parametersJson(p)["control"], "runs/x/control");
}

TEST(CommandLine, UnknownOrIncompleteOptions)
{
  EXPECT_TRUE(mentions(failure({"--frequency", "1"}), "unknown option --frequency"));
  EXPECT_TRUE(mentions(failure({"--f"}), "needs a value"));
  EXPECT_TRUE(mentions(failure({"stray"}), "stray"));
}

TEST(CommandLine, ParametersJsonListsEveryOption)
{
  const Json json = parametersJson(parse({"--s", "9", "--base", "symmetric"}));
  EXPECT_EQ(json["f"], 0.5);
  EXPECT_EQ(json["s"], 9);
  EXPECT_EQ(json["h"], 4);
  EXPECT_EQ(json["gentle"], 0.5);
  EXPECT_EQ(json["nlevels"], 20);
  EXPECT_EQ(json["strata"], "yes");
  EXPECT_EQ(json["arms"], "contact");
  EXPECT_EQ(json["base"], "symmetric");
  EXPECT_TRUE(json["steps"].is_null());
  EXPECT_EQ(json["seed"], 12345);
  // integral values as integers, as the deck writes them
  EXPECT_EQ(jsonText(json["width"]), "90");
}

// Any text makes valid JSON of pure ASCII: quotes, backslashes and control characters escaped,
// everything beyond ASCII as \u escapes (pairs above U+FFFF), bytes that are not UTF-8 as U+FFFD.
TEST(Json, StringsAreValidForAnyBytes)
{
  EXPECT_EQ(jsonText("a\"b\\c"), "\"a\\\"b\\\\c\"");
  EXPECT_EQ(jsonText("tab\there\nline\x01"), "\"tab\\there\\nline\\u0001\"");
  EXPECT_EQ(jsonText("caf\xc3\xa9"), "\"caf\\u00e9\"");
  EXPECT_EQ(jsonText("\xf0\x9f\x98\x80"), "\"\\ud83d\\ude00\""); // U+1F600
  EXPECT_EQ(jsonText("bad\xff\xc3"), "\"bad\\ufffd\\ufffd\"");
  EXPECT_EQ(jsonText("\xc0\xaf"), "\"\\ufffd\\ufffd\""); // overlong '/'
}

TEST(Json, NumbersReadBackExactly)
{
  for (const double x : {0.1, 1.0 / 3.0, 1.0 / (0.3 * 667), 6.02214076e23, -5e-324, 0.0, -0.0, 90.0,
                         -3.0, 1e300, 9007199254740993.0})
    EXPECT_EQ(std::strtod(jsonText(jsonNumber(x)).c_str(), nullptr), x) << jsonText(jsonNumber(x));
  EXPECT_TRUE(std::signbit(std::strtod(jsonText(jsonNumber(-0.0)).c_str(), nullptr)));
  EXPECT_EQ(jsonText(jsonNumber(std::nan(""))), "null");
  EXPECT_EQ(jsonText(jsonNumber(1.0 / 0.0)), "null");
  EXPECT_EQ(jsonText(jsonNumber(-1.0 / 0.0)), "null");
  EXPECT_EQ(jsonText(jsonNumber(std::optional<double>())), "null");
}
