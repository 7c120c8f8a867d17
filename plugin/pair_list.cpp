// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
/* The pair style's own half neighbour list: cells by counting sort, each pair of atoms in the
   same or adjacent cells met once (a cell meets the rest of itself, its right neighbour and the
   three cells above), and every candidate written whether it is kept or not, the output
   advancing only when it is: the tests are unpredictable, and a branch per candidate is what
   made LAMMPS's generic builder slow here. Where the processor has AVX-512 the candidates are
   tested eight at a time and the kept ones compressed into the output in their order: the same
   IEEE operations, the same list. */

#include "pair_list.h"

#include <algorithm>
#include <cmath>
#include <limits>

// GCC does not vectorise appending what passes a test; the AVX-512 loop is written with
// intrinsics and runs where the processor has AVX-512 (with VL); the twin built without the
// dispatch (SAWTOOTH_NO_DISPATCH) has only the scalar loop, which gives the same list.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__gnu_linux__) && \
    !defined(SAWTOOTH_NO_DISPATCH)
#include <immintrin.h>
#define SAWTOOTH_LIST_AVX512 __attribute__((target("avx512f,avx512vl,popcnt")))
#endif

using namespace Sawtooth;

namespace {

#ifdef SAWTOOTH_LIST_AVX512
bool has_avx512()
{
  static const bool yes = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl");
  return yes;
}

// The listed atoms by cell, as the candidate tests read them.
struct Cells {
  const double *x, *y;
  const int *type, *atom;
};

// Centre p against the candidates [lo, hi), eight at a time, appended at n (returned advanced):
// the scalar loop's tests with the same IEEE operations, the kept candidates compressed in
// their order. A local centre keeps every local and each ghost above it, as its own pairs; a
// ghost centre keeps each local below it, as the local's. ONE_TYPE: every listed atom has the
// type whose reach is reach_one (no gather).
template <bool LOCAL_CENTRE, bool ONE_TYPE>
SAWTOOTH_LIST_AVX512 size_t append8(const Cells &c, int p, int lo, int hi, const double *reach_row,
                                    double reach_one, int nlocal, size_t n, int *owner,
                                    int *partner)
{
  const __m512d xa = _mm512_set1_pd(c.x[p]), ya = _mm512_set1_pd(c.y[p]);
  const __m512d one = _mm512_set1_pd(reach_one);
  const __m256i self = _mm256_set1_epi32(c.atom[p]), locals = _mm256_set1_epi32(nlocal);
  for (int q = lo; q < hi; q += 8) {
    const __mmask8 in = hi - q >= 8 ? (__mmask8) 0xff : (__mmask8) ((1u << (hi - q)) - 1u);
    const __m512d bx = _mm512_maskz_loadu_pd(in, c.x + q);
    const __m512d by = _mm512_maskz_loadu_pd(in, c.y + q);
    const __m256i atom = _mm256_maskz_loadu_epi32(in, c.atom + q);
    const __m512d reach = ONE_TYPE
        ? one
        : _mm512_mask_i32gather_pd(_mm512_setzero_pd(), in,
                                   _mm256_maskz_loadu_epi32(in, c.type + q), reach_row, 8);
    const __m512d dx = _mm512_sub_pd(xa, bx), dy = _mm512_sub_pd(ya, by);
    const __m512d rsq = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy));
    const __mmask8 near = _mm512_mask_cmp_pd_mask(in, rsq, reach, _CMP_LT_OQ);
    const __mmask8 local = _mm256_cmplt_epi32_mask(atom, locals);
    __mmask8 keep;
    if (LOCAL_CENTRE) {
      const __mmask8 above = _mm512_cmp_pd_mask(by, ya, _CMP_GT_OQ) |
          (_mm512_cmp_pd_mask(by, ya, _CMP_EQ_OQ) & _mm512_cmp_pd_mask(bx, xa, _CMP_GT_OQ));
      keep = near & (local | above);
      _mm256_mask_compressstoreu_epi32(partner + n, keep, atom);
      _mm256_storeu_si256((__m256i *) (owner + n), self);
    } else {
      const __mmask8 above = _mm512_cmp_pd_mask(ya, by, _CMP_GT_OQ) |
          (_mm512_cmp_pd_mask(ya, by, _CMP_EQ_OQ) & _mm512_cmp_pd_mask(xa, bx, _CMP_GT_OQ));
      keep = near & local & above;
      _mm256_mask_compressstoreu_epi32(owner + n, keep, atom);
      _mm256_storeu_si256((__m256i *) (partner + n), self);
    }
    n += (size_t) __builtin_popcount(keep);
  }
  return n;
}

// Centre p against both of its candidate ranges.
template <bool ONE_TYPE>
SAWTOOTH_LIST_AVX512 size_t append_avx512(const Cells &c, int p, const int (&ranges)[2][2],
                                          const double *reach_row, double reach_one, int nlocal,
                                          size_t n, int *owner, int *partner)
{
  const bool local_centre = c.atom[p] < nlocal;
  for (const auto &r : ranges)
    n = local_centre
        ? append8<true, ONE_TYPE>(c, p, r[0], r[1], reach_row, reach_one, nlocal, n, owner, partner)
        : append8<false, ONE_TYPE>(c, p, r[0], r[1], reach_row, reach_one, nlocal, n, owner,
                                   partner);
  return n;
}
#endif

// Cells per dimension for an extent, at least `width` wide, at least one.
double cells_across(double extent, double width)
{
  return std::max(1.0, std::floor(extent / width));
}

}    // namespace

int PairList::build(const ListAtoms &a, const ListRule &rule)
{
  const int stride = rule.stride;
  ilist_.clear();
  numneigh_.clear();
  neigh_.clear();
  firstneigh_.clear();
  max_radius_.assign(stride, 0.0);

  // the atoms to list: the centres, and the ghosts of the group, of types that interact at all;
  // cells at least the longest reach wide
  std::vector<char> listed_type(stride, 0);
  double reach_sq_max = 0.0;
  for (int t = 0; t < stride; t++)
    for (int u = 0; u < stride; u++)
      if (rule.reach_sq[t * stride + u] > 0.0) {
        listed_type[t] = 1;
        reach_sq_max = std::max(reach_sq_max, rule.reach_sq[t * stride + u]);
      }
  members_.clear();
  const double inf = std::numeric_limits<double>::infinity();
  double xlo = inf, xhi = -inf, ylo = inf, yhi = -inf;
  const int atom_ranges[2][2] = {{0, a.centers}, {a.nlocal, a.nall}};    // not locals past them
  for (const auto &r : atom_ranges)
    for (int k = r[0]; k < r[1]; k++) {
      if (k >= a.nlocal && a.groupbit && !(a.mask[k] & a.groupbit)) continue;
      if (!listed_type[a.type[k]]) continue;
      const double x = a.x[k][0], y = a.x[k][1];
      if (!std::isfinite(x) || !std::isfinite(y)) {
        members_.clear();
        return k;
      }
      members_.push_back(k);
      xlo = std::min(xlo, x);
      xhi = std::max(xhi, x);
      ylo = std::min(ylo, y);
      yhi = std::max(yhi, y);
      max_radius_[a.type[k]] = std::max(max_radius_[a.type[k]], a.radius[k]);
    }

  ilist_.resize(a.centers);
  for (int i = 0; i < a.centers; i++) ilist_[i] = i;
  numneigh_.assign(a.centers, 0);
  firstneigh_.assign(a.centers, nullptr);
  const int nb = (int) members_.size();
  if (nb == 0) return -1;

  // cells wider than any pair's reach (the margin keeps round-off in the cell index harmless),
  // at most about two per atom, however far apart the atoms are
  const double width = std::sqrt(reach_sq_max) * (1.0 + 1e-9);
  double fx = cells_across(xhi - xlo, width), fy = cells_across(yhi - ylo, width);
  const double most = 2.0 * nb + 16.0;
  while (fx * fy > most) {
    if (fx >= fy)
      fx = std::max(1.0, std::floor(0.5 * fx));
    else
      fy = std::max(1.0, std::floor(0.5 * fy));
  }
  const int nx = (int) fx, ny = (int) fy;
  const double wx = std::max(width, (xhi - xlo) / nx), wy = std::max(width, (yhi - ylo) / ny);

  cell_start_.assign((size_t) nx * ny + 1, 0);
  cell_of_.resize(nb);
  for (int m = 0; m < nb; m++) {
    const int k = members_[m];
    const int cx = std::min(nx - 1, (int) ((a.x[k][0] - xlo) / wx));
    const int cy = std::min(ny - 1, (int) ((a.x[k][1] - ylo) / wy));
    cell_of_[m] = cy * nx + cx;
    cell_start_[cell_of_[m] + 1]++;
  }
  for (int c = 0; c < nx * ny; c++) cell_start_[c + 1] += cell_start_[c];
  cursor_.assign(cell_start_.begin(), cell_start_.end() - 1);
  bx_.resize(nb);
  by_.resize(nb);
  bt_.resize(nb);
  bi_.resize(nb);
  for (int m = 0; m < nb; m++) {
    const int k = members_[m], p = cursor_[cell_of_[m]]++;
    bx_[p] = a.x[k][0];
    by_[p] = a.x[k][1];
    bt_[p] = a.type[k];
    bi_[p] = k;
  }

  const double *bx = bx_.data(), *by = by_.data();
  const int *bt = bt_.data(), *bi = bi_.data(), *start = cell_start_.data();
  const int nlocal = a.nlocal;
#ifdef SAWTOOTH_LIST_AVX512
  const bool avx512 = has_avx512();
  const Cells cells{bx, by, bt, bi};
  const bool one_type = std::all_of(bt_.begin(), bt_.end(), [&](int t) {
    return t == bt[0];
  });
  const double reach_one = rule.reach_sq[bt[0] * stride + bt[0]];
#endif
  size_t n = 0;
  for (int cy = 0; cy < ny; cy++)
    for (int cx = 0; cx < nx; cx++) {
      const int c = cy * nx + cx;
      // the rest of this cell and its right neighbour are one range; so are the cells above
      const int own_end = start[cx + 1 < nx ? c + 2 : c + 1];
      int above_lo = 0, above_hi = 0;
      if (cy + 1 < ny) {
        above_lo = start[(cy + 1) * nx + std::max(cx - 1, 0)];
        above_hi = start[(cy + 1) * nx + std::min(cx + 1, nx - 1) + 1];
      }
      for (int p = start[c]; p < start[c + 1]; p++) {
        // (and the 8 entries the AVX-512 loop writes past its last kept candidate)
        const size_t room = n + (size_t) (own_end - p - 1) + (size_t) (above_hi - above_lo) + 8;
        if (room > owner_.size()) {
          owner_.resize(2 * room);
          partner_.resize(2 * room);
        }
        int *owner = owner_.data(), *partner = partner_.data();
        const double xa = bx[p], ya = by[p];
        const double *reach_sq = rule.reach_sq + bt[p] * stride;
        const int ia = bi[p];
        const int ranges[2][2] = {{p + 1, own_end}, {above_lo, above_hi}};
#ifdef SAWTOOTH_LIST_AVX512
        if (avx512) {
          n = one_type ? append_avx512<true>(cells, p, ranges, reach_sq, reach_one, nlocal, n,
                                             owner, partner)
                       : append_avx512<false>(cells, p, ranges, reach_sq, reach_one, nlocal, n,
                                              owner, partner);
          continue;
        }
#endif
        if (ia < nlocal) {
          // a local centre: every local partner, a ghost only if it lies above
          for (const auto &r : ranges)
            for (int q = r[0]; q < r[1]; q++) {
              const double dx = xa - bx[q], dy = ya - by[q];
              const bool near = dx * dx + dy * dy < reach_sq[bt[q]];
              const bool above = (by[q] > ya) | ((by[q] == ya) & (bx[q] > xa));
              owner[n] = ia;
              partner[n] = bi[q];
              n += near & ((bi[q] < nlocal) | above);
            }
        } else {
          // a ghost centre: a local partner, listed as the local's, if the ghost lies above it
          for (const auto &r : ranges)
            for (int q = r[0]; q < r[1]; q++) {
              const double dx = xa - bx[q], dy = ya - by[q];
              const bool near = dx * dx + dy * dy < reach_sq[bt[q]];
              const bool above = (ya > by[q]) | ((ya == by[q]) & (xa > bx[q]));
              owner[n] = bi[q];
              partner[n] = ia;
              n += near & (bi[q] < nlocal) & above;
            }
        }
      }
    }

  // by owner, each owner's partners in the order found
  for (size_t k = 0; k < n; k++) numneigh_[owner_[k]]++;
  neigh_.resize(n);
  int offset = 0;
  for (int i = 0; i < a.centers; i++) {
    firstneigh_[i] = neigh_.data() + offset;
    offset += numneigh_[i];
  }
  cursor_.assign(a.centers, 0);
  for (size_t k = 0; k < n; k++) {
    const int i = owner_[k];
    firstneigh_[i][cursor_[i]++] = partner_[k];
  }
  return -1;
}

double PairList::memory_usage() const
{
  const double doubles = (double) (bx_.capacity() + by_.capacity());
  const double ints =
      (double) (bt_.capacity() + bi_.capacity() + cell_of_.capacity() + cell_start_.capacity() +
                cursor_.capacity() + members_.capacity() + owner_.capacity() + partner_.capacity() +
                ilist_.capacity() + numneigh_.capacity() + neigh_.capacity());
  return doubles * sizeof(double) + ints * sizeof(int) +
      (double) firstneigh_.capacity() * sizeof(int *);
}
