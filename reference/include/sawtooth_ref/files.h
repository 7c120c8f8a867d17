// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// Writing text files so that a reader never sees half of one: atomic replacement, and files of
// records flushed one by one.
#pragma once

#include <cstdio>
#include <memory>
#include <string>

namespace sawtooth_ref {

// Writes content to path + ".tmp" and renames it over path, so readers never see half a file.
void writeFileAtomically(const std::string &path, const std::string &content);

// printf into a string (up to 511 characters: one record line).
std::string formatText(const char *format, ...) __attribute__((format(printf, 1, 2)));

// A text file written record by record, each flushed at once, so that a reader (or what an
// interrupted run leaves) has every finished record.
class RecordFile {
public:
  RecordFile(const std::string &path, const std::string &header);
  void write(const std::string &record);

private:
  struct Close {
    void operator()(std::FILE *file) const { std::fclose(file); }
  };
  std::unique_ptr<std::FILE, Close> file_;
  std::string path_;
};

} // namespace sawtooth_ref
