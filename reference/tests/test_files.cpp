// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// The run's files: a failed replacement leaves the old file whole, one run per directory, and
// the files of an earlier run found and removed, the kept ones kept.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "sawtooth_ref/files.h"

using namespace sawtooth_ref;

namespace {

std::string freshDirectory(const std::string &name)
{
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / ("sawtooth_ref_files_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

std::string contents(const std::string &path)
{
  std::ostringstream text;
  text << std::ifstream(path).rdbuf();
  return text.str();
}

} // namespace

TEST(Files, AReplacementThatFailsLeavesTheOldFileAndNoTemporaryOne)
{
  const std::string dir = freshDirectory("atomic");
  const std::string path = dir + "/summary.json";
  writeFileAtomically(path, "old\n");
  writeFileAtomically(path, "new\n");
  EXPECT_EQ(contents(path), "new\n");
  // a directory where the temporary file would go: its creation fails
  std::filesystem::create_directory(path + ".tmp");
  try {
    writeFileAtomically(path, "newer\n");
    ADD_FAILURE() << "no io_error";
  } catch (const IoError &e) {
    EXPECT_EQ(e.tag(), "io_error");
    EXPECT_NE(std::string(e.what()).find("summary.json.tmp': Is a directory"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(contents(path), "new\n");
  // a directory in the file's place: the rename fails, the temporary file goes
  const std::string blocked = dir + "/blocked";
  std::filesystem::create_directories(blocked + "/inside");
  try {
    writeFileAtomically(blocked, "text\n");
    ADD_FAILURE() << "no io_error";
  } catch (const IoError &e) {
    EXPECT_NE(std::string(e.what()).find("/blocked'"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(blocked + ".tmp"));
}

TEST(Files, ASecondLockOnADirectoryIsBusyAndNamesTheHolder)
{
  const std::string dir = freshDirectory("lock") + "/made/by/the/lock";
  {
    const DirectoryLock first(dir);
    try {
      // a second open file description, as a second process has: flock excludes it
      const DirectoryLock second(dir);
      ADD_FAILURE() << "a second lock on " << dir;
    } catch (const RunStop &e) {
      EXPECT_EQ(e.tag(), "busy");
      EXPECT_EQ(std::string(e.what()), "another run (pid " + std::to_string(getpid()) +
                                           " on host " + hostName() + ") is writing into " + dir);
      EXPECT_EQ(e.exitStatus(), busyStatus);
    }
    EXPECT_EQ(contents(dir + "/.lock"), std::to_string(getpid()) + " " + hostName() + "\n")
        << "the refused run leaves the holder's record alone";
  }
  const DirectoryLock again(dir); // released with the first
}

TEST(Files, TheFilesOfAnEarlierRunAreRemovedAndNothingElse)
{
  const std::string dir = freshDirectory("clean");
  for (const char *name : {"summary.json", "restart.400", "restart.800", "control", "notes.txt",
                           "restarts.txt", "own.data"})
    std::ofstream(dir + "/" + name) << "x\n";
  std::filesystem::create_directory(dir + "/restart.dir");
  const std::string elsewhere = freshDirectory("clean_elsewhere") + "/final.data";
  std::ofstream(elsewhere) << "x\n";
  const std::vector<std::string> removed =
      removeFiles(dir, {"summary.json", "strata.dat", "restart.*", "control"},
                  {elsewhere, dir + "/missing.data", dir + "/own.data", ""}, {dir + "/control"});
  EXPECT_EQ(removed,
            (std::vector<std::string>{dir + "/restart.400", dir + "/restart.800",
                                      dir + "/summary.json", elsewhere, dir + "/own.data"}));
  for (const char *name : {"control", "notes.txt", "restarts.txt", "restart.dir"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + name)) << name;
  EXPECT_FALSE(std::filesystem::exists(elsewhere));
}
