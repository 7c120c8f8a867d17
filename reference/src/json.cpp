// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// JSON number and string formatting.
#include "sawtooth_ref/json.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace sawtooth_ref {

std::string jsonNumber(double value)
{
  if (!std::isfinite(value)) return "null";
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.15g", value);
  if (std::strtod(buffer, nullptr) != value) std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

std::string jsonNumber(std::optional<double> value)
{
  return value ? jsonNumber(*value) : std::string("null");
}

namespace {

// Decodes the UTF-8 sequence starting at text[k]; its length, or 0 if it is not valid UTF-8
// (overlong forms, surrogates and code points above U+10FFFF included).
std::size_t decodeUtf8(const std::string &text, std::size_t k, char32_t &code)
{
  const auto lead = static_cast<unsigned char>(text[k]);
  std::size_t length = 0;
  char32_t minimum = 0;
  if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2, code = lead & 0x1F, minimum = 0x80;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3, code = lead & 0x0F, minimum = 0x800;
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4, code = lead & 0x07, minimum = 0x10000;
  } else {
    return 0;
  }
  if (k + length > text.size()) return 0;
  for (std::size_t n = 1; n < length; ++n) {
    const auto next = static_cast<unsigned char>(text[k + n]);
    if ((next & 0xC0) != 0x80) return 0;
    code = (code << 6) | (next & 0x3F);
  }
  if (code < minimum || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return 0;
  return length;
}

void appendEscape(std::string &out, unsigned unit)
{
  char buffer[8];
  std::snprintf(buffer, sizeof buffer, "\\u%04x", unit);
  out += buffer;
}

} // namespace

// Pure ASCII out: control characters and everything beyond ASCII as \uXXXX (UTF-16 surrogate
// pairs above U+FFFF), bytes that are not UTF-8 as U+FFFD, so any input gives valid JSON.
std::string jsonString(const std::string &text)
{
  std::string out = "\"";
  for (std::size_t k = 0; k < text.size();) {
    const auto c = static_cast<unsigned char>(text[k]);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
      ++k;
    } else if (c >= 0x20 && c < 0x7F) {
      out += static_cast<char>(c);
      ++k;
    } else if (c < 0x80) {
      appendEscape(out, c);
      ++k;
    } else {
      char32_t code = 0;
      const std::size_t length = decodeUtf8(text, k, code);
      if (length == 0) {
        appendEscape(out, 0xFFFD);
        ++k;
        continue;
      }
      if (code > 0xFFFF) {
        appendEscape(out, 0xD800 + ((code - 0x10000) >> 10));
        appendEscape(out, 0xDC00 + ((code - 0x10000) & 0x3FF));
      } else {
        appendEscape(out, static_cast<unsigned>(code));
      }
      k += length;
    }
  }
  return out + "\"";
}

} // namespace sawtooth_ref
