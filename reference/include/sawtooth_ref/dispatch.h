// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// SAWTOOTH_REF_HOT marks the loops that dominate a run: on x86-64 (GCC) each is compiled three
// times, for the baseline instruction set, for AVX2 and for AVX-512, and the loader picks the
// widest the processor runs, so one binary stays portable and uses 4- or 8-wide vectors where it
// can. All versions do the same IEEE operations in the same order (the kernel is built with
// -ffp-contract=off: no fused multiply-add), so they give the same trajectory bit for bit.
#pragma once

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__gnu_linux__) &&   \
    !defined(SAWTOOTH_REF_NO_DISPATCH)
#define SAWTOOTH_REF_HOT __attribute__((target_clones("avx512f", "avx2", "default")))
// SAWTOOTH_REF_AVX512 marks loops written with AVX-512 intrinsics, for what GCC does not
// vectorise by itself (appending the candidates that pass a test). They run where hasAvx512();
// elsewhere scalar loops with the same IEEE operations in the same order give the same results.
#include <immintrin.h>
#define SAWTOOTH_REF_AVX512 __attribute__((target("avx512f,popcnt")))
namespace sawtooth_ref {
inline bool hasAvx512()
{
  static const bool yes = __builtin_cpu_supports("avx512f");
  return yes;
}
} // namespace sawtooth_ref
#else
#define SAWTOOTH_REF_HOT
#endif
