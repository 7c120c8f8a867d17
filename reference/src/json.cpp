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

std::string jsonString(const std::string &text)
{
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\u%04x", c);
      out += buffer;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

} // namespace sawtooth_ref
