// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// A run that ends early for a reason outside its physics, tagged in the words both engines use
// (docs/kernel.md#exit-codes-and-stops): io_error, busy, control, signal.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

namespace sawtooth_ref {

// The tag goes into the ERROR line and the summary's stop; the exit status is the process's.
class RunStop : public std::runtime_error {
public:
  RunStop(std::string tag, const std::string &message, int exitStatus)
      : std::runtime_error(message), tag_(std::move(tag)), exitStatus_(exitStatus)
  {
  }
  const std::string &tag() const { return tag_; }
  int exitStatus() const { return exitStatus_; }

private:
  std::string tag_;
  int exitStatus_;
};

// Exit statuses besides 0 (finished), 2 (bad command line) and 3 (instability).
inline constexpr int fileErrorStatus = 1; // io_error, control, a data file that cannot be read
inline constexpr int busyStatus = 4;      // another run holds the output directory
// stopped by signal n: 128 + n, as a shell reports a process the signal ended
inline constexpr int signalStatusBase = 128;

} // namespace sawtooth_ref
