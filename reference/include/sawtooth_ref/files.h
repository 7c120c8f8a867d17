// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// Writing the files of a run so that a reader never sees half of one (atomic replacement, files
// of whole records), every failure an io_error that names the file; and the run's claim on its
// output directory.
#pragma once

#include <string>
#include <vector>

#include "sawtooth_ref/stop.h"

namespace sawtooth_ref {

// A write, sync, rename or creation of a file of the run failed: the message names the file and
// the system's error text.
class IoError : public RunStop {
public:
  IoError(const std::string &what, const std::string &path, int error);
};

// Writes content to path + ".tmp", syncs it to the disk and renames it over path: readers see
// the old file or the new one, never a part. On failure the temporary file is removed.
void writeFileAtomically(const std::string &path, const std::string &content);

// printf into a string (up to 511 characters: one record line).
std::string formatText(const char *format, ...) __attribute__((format(printf, 1, 2)));

// A file that grows record by record (a trajectory, too large to rewrite): each record is
// written whole or, if a write fails, cut off again, so the file holds only whole records.
class RecordFile {
public:
  RecordFile(const std::string &path, const std::string &header);
  ~RecordFile();
  RecordFile(const RecordFile &) = delete;
  RecordFile &operator=(const RecordFile &) = delete;
  void write(const std::string &record);
  // Syncs and closes the file; its errors are io_errors.
  void close();

private:
  int fd_;
  long long length_ = 0; // bytes of whole records
  std::string path_;
};

// This machine's name, as the lock and the summary give it.
std::string hostName();

// One run per output directory: an exclusive flock on DIR/.lock, held for the life of the
// object (the system releases it when the process ends, however it ends). The holder writes
// "pid host" into the file so that a second run can name it.
class DirectoryLock {
public:
  // Creates dir if missing; throws RunStop "busy" naming the holder if another run has it.
  explicit DirectoryLock(const std::string &dir);
  ~DirectoryLock();
  DirectoryLock(const DirectoryLock &) = delete;
  DirectoryLock &operator=(const DirectoryLock &) = delete;

private:
  int fd_;
};

// Removes the files of dir that match one of the names (a name ending in '*' matches every file
// that starts with the rest) and the files given by path, except `keep`; returns what it removed.
std::vector<std::string> removeFiles(const std::string &dir, const std::vector<std::string> &names,
                                     const std::vector<std::string> &paths,
                                     const std::vector<std::string> &keep);

} // namespace sawtooth_ref
