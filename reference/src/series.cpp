// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// The series' columns and its file, in the .npy layout NumPy reads with numpy.load.
#include "sawtooth_ref/series.h"

#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace sawtooth_ref {

std::vector<std::string> seriesColumns(int nlevels, bool stratified)
{
  std::vector<std::string> columns = {"sum_vx", "count"};
  if (!stratified) return columns;
  for (int l = 0; l < nlevels; ++l) {
    columns.push_back("sum_vx_" + std::to_string(l));
    columns.push_back("count_" + std::to_string(l));
  }
  columns.push_back("count_above");
  return columns;
}

std::string npyMatrix(const std::vector<double> &values, std::size_t columns)
{
  return npyArray(values, {columns > 0 ? values.size() / columns : 0, columns});
}

std::string npyArray(const std::vector<double> &values, const std::vector<std::size_t> &shape)
{
  std::size_t size = 1;
  std::string dims;
  for (const std::size_t n : shape) {
    size *= n;
    dims += std::to_string(n) + ", ";
  }
  if (shape.size() > 1) dims.erase(dims.size() - 2); // (n,) for one axis, else (a, b, ...)
  std::string header = "{'descr': '<f8', 'fortran_order': False, 'shape': (" + dims + "), }";
  // magic (6) + version (2) + header length (2) + header, padded with spaces and ended by a
  // newline to a multiple of 64 bytes, as NumPy aligns it
  const std::size_t prefix = 10;
  header.append(63 - (prefix + header.size()) % 64, ' ');
  header += '\n';
  std::string out("\x93NUMPY\x01\x00", 8);
  out += static_cast<char>(header.size() & 0xff);
  out += static_cast<char>(header.size() >> 8);
  out += header;
  out.reserve(out.size() + 8 * size);
  const std::uint64_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  if (first == 1) { // a little-endian machine: the values' bytes as they are
    out.append(reinterpret_cast<const char *>(values.data()), 8 * size);
    return out;
  }
  for (std::size_t k = 0; k < size; ++k) {
    std::uint64_t bits;
    std::memcpy(&bits, &values[k], sizeof bits);
    for (int b = 0; b < 8; ++b) // little-endian, whatever the machine's order
      out += static_cast<char>((bits >> (8 * b)) & 0xff);
  }
  return out;
}

void CycleSeries::add(const std::vector<double> &row)
{
  if (row.size() != columns_.size())
    throw std::logic_error("a series row of " + std::to_string(row.size()) + " values for " +
                           std::to_string(columns_.size()) + " columns");
  values_.insert(values_.end(), row.begin(), row.end());
}

} // namespace sawtooth_ref
