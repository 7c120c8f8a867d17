// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// The ground floor of the run's files: atomic replacement and flushed records, with I/O errors
// that name the file.
#include "sawtooth_ref/files.h"

#include <cerrno>
#include <cstdarg>
#include <cstring>
#include <stdexcept>

namespace sawtooth_ref {

namespace {

[[noreturn]] void ioFailure(const std::string &what, const std::string &path)
{
  throw std::runtime_error("cannot " + what + " '" + path + "': " + std::strerror(errno));
}

std::FILE *openFile(const std::string &path, const char *mode)
{
  std::FILE *file = std::fopen(path.c_str(), mode);
  if (!file) ioFailure("open", path);
  return file;
}

} // namespace

void writeFileAtomically(const std::string &path, const std::string &content)
{
  const std::string temporary = path + ".tmp";
  std::FILE *file = openFile(temporary, "w");
  const bool written = std::fwrite(content.data(), 1, content.size(), file) == content.size();
  if (std::fclose(file) != 0 || !written) ioFailure("write", temporary);
  if (std::rename(temporary.c_str(), path.c_str()) != 0) ioFailure("rename to", path);
}

std::string formatText(const char *format, ...)
{
  char buffer[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buffer, sizeof buffer, format, args);
  va_end(args);
  return buffer;
}

RecordFile::RecordFile(const std::string &path, const std::string &header)
    : file_(openFile(path, "w")), path_(path)
{
  write(header);
}

void RecordFile::write(const std::string &record)
{
  if (std::fwrite(record.data(), 1, record.size(), file_.get()) != record.size() ||
      std::fflush(file_.get()) != 0)
    ioFailure("write", path_);
}

} // namespace sawtooth_ref
