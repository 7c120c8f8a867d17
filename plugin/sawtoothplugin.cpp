// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* sawtoothplugin.so, what 'plugin load' opens: a loader that links no C++ symbol of LAMMPS (the
   dynamic loader resolves only functions of LAMMPS's C library interface in it), so that it opens
   in any LAMMPS version. It asks the running LAMMPS for its version and integer sizes through
   that interface, and only if they are those it was compiled for opens the styles,
   sawtoothstyles.so beside it (compiled with the same headers), and lets them register.
   Otherwise it stops with one ERROR naming both versions: the styles themselves would fail in the
   dynamic loader with a mangled "undefined symbol", or corrupt memory. */

#include "lammps.h"
#include "lammpsplugin.h"
#include "library.h"
#include "lmptype.h"
#include "version.h"

#include <cstdio>
#include <cstdlib>
#include <dlfcn.h>
#include <string>

namespace {

constexpr const char *STYLES = "sawtoothstyles.so";
constexpr const char *REGISTER = "sawtooth_register_styles";

// LAMMPS's version number (YYYYMMDD) as LAMMPS writes its version, "4 Feb 2025".
std::string version_date(int number)
{
  static const char *months[] = {"Jan", "Feb", "Mar", "Apr", "May", "Jun",
                                 "Jul", "Aug", "Sep", "Oct", "Nov", "Dec"};
  const int day = number % 100, month = number / 100 % 100, year = number / 10000;
  if (month < 1 || month > 12) return std::to_string(number);
  return std::to_string(day) + " " + months[month - 1] + " " + std::to_string(year);
}

// This file's path, for the messages and to find the styles beside it (beside the file itself:
// a symbolic link to it, in a LAMMPS_PLUGIN_PATH directory say, is followed).
std::string own_path()
{
  Dl_info info;
  if (!dladdr((void *) &version_date, &info) || !info.dli_fname) return "sawtoothplugin.so";
  char *real = realpath(info.dli_fname, nullptr);
  const std::string path = real ? real : info.dli_fname;
  free(real);
  return path;
}

// Why this LAMMPS is not the one the styles were compiled for ("" if it is).
std::string mismatch(void *lmp)
{
  const int version = lammps_version(lmp);
  if (version != LAMMPS_VERSION_NUMBER)
    return "it was built for LAMMPS " LAMMPS_VERSION " (" + std::to_string(LAMMPS_VERSION_NUMBER) +
        "), but this LAMMPS is " + version_date(version) + " (" + std::to_string(version) + ")";
  const char *types[] = {"bigint", "tagint", "imageint"};
  const int sizes[] = {(int) sizeof(LAMMPS_NS::bigint), (int) sizeof(LAMMPS_NS::tagint),
                       (int) sizeof(LAMMPS_NS::imageint)};
  for (int k = 0; k < 3; k++)
    if (lammps_extract_setting(lmp, types[k]) != sizes[k])
      return "it was built with " + std::to_string(sizes[k]) + "-byte " + types[k] +
          ", but this LAMMPS has " + std::to_string(lammps_extract_setting(lmp, types[k])) +
          "-byte ones (its LAMMPS_SIZES differ)";
  return "";
}

// Stops with LAMMPS's Error::all(file, line, message) of lmp->error (the second member of class
// LAMMPS in every version since 29 Sep 2021), found by name at run time in the library that
// holds the C interface: the signature every such version has, else the one later versions
// forward it to (with the argument index NOPOINTER = -2). A LAMMPS with neither gets the message
// on stderr and no styles; the deck then says that they are missing.
using ErrorAll3 = void (*)(void *, const std::string &, int, const std::string &);
using ErrorAll4 = void (*)(void *, const std::string &, int, int, const std::string &);

void fail(void *lmp, const std::string &message)
{
  void *library = nullptr;
  Dl_info info;
  if (dladdr((void *) &lammps_version, &info) && info.dli_fname)
    library = dlopen(info.dli_fname, RTLD_LAZY | RTLD_NOLOAD);
  void *error = ((LAMMPS_NS::LAMMPS *) lmp)->error;
  if (library) {
    if (auto all = (ErrorAll3) dlsym(library,
                                     "_ZN9LAMMPS_NS5Error3allERKNSt7__cxx1112basic_"
                                     "stringIcSt11char_traitsIcESaIcEEEiS8_"))
      all(error, __FILE__, __LINE__, message);
    if (auto all = (ErrorAll4) dlsym(library,
                                     "_ZN9LAMMPS_NS5Error3allERKNSt7__cxx1112basic_"
                                     "stringIcSt11char_traitsIcESaIcEEEiiS8_"))
      all(error, __FILE__, __LINE__, -2, message);
  }
  std::fprintf(stderr, "sawtoothplugin.so: %s\n", message.c_str());
}

}    // namespace

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  const std::string self = own_path();
  const std::string problem = mismatch(lmp);
  if (!problem.empty())
    return fail(lmp,
                self + " cannot be loaded: " + problem +
                    ". Load the plugin built for this LAMMPS, or build one: cmake -S plugin -B "
                    "build-plugin -DLAMMPS_BUILD_DIR=<the build directory of this LAMMPS> "
                    "(docs/install.md)");
  const std::string styles = self.substr(0, self.rfind('/') + 1) + STYLES;
  void *library = dlopen(styles.c_str(), RTLD_NOW | RTLD_GLOBAL);
  if (!library)
    return fail(lmp,
                self + " cannot open the sawtooth styles: " + dlerror() +
                    " (the plugin is two files, sawtoothplugin.so and " + STYLES + " beside it)");
  auto register_styles = (lammpsplugin_initfunc) dlsym(library, REGISTER);
  if (!register_styles) return fail(lmp, styles + " has no " + REGISTER + "()");
  register_styles(lmp, handle, regfunc);
}
