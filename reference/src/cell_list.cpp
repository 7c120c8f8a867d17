// SPDX-License-Identifier: GPL-2.0-or-later
// Copyright (C) 2026 the sawtooth authors; see LICENSE
// Binning by counting sort and neighbour-list construction over the 3 x 3 cell stencil.
#include "sawtooth_ref/cell_list.h"

#include <stdexcept>
#include <string>

#include "sawtooth_ref/contact.h"
#include "sawtooth_ref/dispatch.h"

namespace sawtooth_ref {

void CellGrid::build(const std::vector<Eigen::Vector2d> &points,
                     const std::vector<double> &diameters, double yShift, double xlo, double length,
                     double ylo, double yhi, double minCell)
{
  xlo_ = xlo;
  ylo_ = ylo;
  nx_ = static_cast<int>(std::floor(length / minCell));
  // Fewer than 3 columns would make the x stencil visit one column twice.
  if (nx_ < 3)
    throw std::invalid_argument("box width " + std::to_string(length) +
                                " is below 3 interaction ranges (" + std::to_string(3 * minCell) +
                                "): too narrow for the cell list");
  cellW_ = length / nx_;
  const double extent = std::max(yhi - ylo, 0.0);
  const double rows = std::floor(extent / minCell);
  if (rows > 1e6)
    throw std::runtime_error("cell list: grains spread over y = " + std::to_string(ylo) + " .. " +
                             std::to_string(yhi));
  ny_ = std::max(1, static_cast<int>(rows));
  cellH_ = std::max(extent / ny_, minCell);

  const int cells = nx_ * ny_;
  start_.assign(cells + 1, 0);
  cellOf_.resize(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    const int cy = std::clamp(static_cast<int>(std::floor((points[k].y() - yShift - ylo) / cellH_)),
                              0, ny_ - 1);
    cellOf_[k] = cy * nx_ + cellX(points[k].x());
    ++start_[cellOf_[k] + 1];
  }
  maxOccupancy_ = 0;
  for (int c = 0; c < cells; ++c)
    maxOccupancy_ = std::max(maxOccupancy_, start_[c + 1]);
  for (int c = 0; c < cells; ++c)
    start_[c + 1] += start_[c];
  cursor_.assign(start_.begin(), start_.end() - 1);
  items_.resize(points.size());
  for (std::size_t k = 0; k < points.size(); ++k)
    items_[cursor_[cellOf_[k]]++] = static_cast<int>(k);
  binnedX_.resize(points.size());
  binnedY_.resize(points.size());
  binnedD_.resize(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    binnedX_[k] = points[items_[k]].x();
    binnedY_[k] = points[items_[k]].y();
    binnedD_[k] = diameters[items_[k]];
  }
}

namespace {

// Room for `room` more entries after the first count, and for a vector's width of scratch
// beyond them (Avx512Append writes whole vectors).
constexpr std::size_t scratch = 8;
void reserve(NeighbourList &list, std::size_t room)
{
  if (list.pairs.size() >= list.count + room + scratch) return;
  list.pairs.resize(2 * (list.count + room + scratch));
  list.cutoffSq.resize(list.pairs.size());
  list.innerSq.resize(list.pairs.size());
}

// The binned partners of a list build, side by side: partner items[k] at (bx[k], by[k]), of
// diameter bd[k].
struct Candidates {
  const int *items;
  const double *bx, *by, *bd;
  double length, reachFactor, skin, shell; // reachFactor = 2^(1/6) / 2; shell: the inner one
};

Candidates candidates(const CellGrid &grid, double length, double skin, double shell)
{
  return {grid.items(), grid.binnedX(),       grid.binnedY(), grid.binnedD(),
          length,       cutoffFactor() * 0.5, skin,           shell};
}

// Where a build writes, from the lists' counts on: the list and its inner list.
struct Output {
  PairIndex *pairs, *innerPairs;
  double *cutoffSq, *innerSq, *innerCutoffSq;
  std::size_t n, innerN;
};
Output output(NeighbourList &list, NeighbourList &inner)
{
  return {list.pairs.data(),     inner.pairs.data(), list.cutoffSq.data(), list.innerSq.data(),
          inner.cutoffSq.data(), list.count,         inner.count};
}

// Appends to a list and its inner list: point(a, ...) sets the point a at (xa, ya) of diameter
// da, range(k0, k1) appends (a, partner), 2^(1/3) sigma^2 and (2^(1/6) sigma + shell)^2 for
// each partner of [k0, k1) within 2^(1/6) sigma + skin, and (a, partner) and 2^(1/3) sigma^2
// to the inner list for each within 2^(1/6) sigma + shell (innerSq only with Refreshed: for a
// list whose inner list is refreshed from it). Every candidate is written and kept by advancing
// the counts only when it qualifies: the tests are unpredictable, and branch-free appends are
// several times faster.
template <bool Refreshed> class ScalarAppend {
public:
  ScalarAppend(const Candidates &cand, const Output &out) : cand_(cand), out_(out) {}
  void point(int a, double xa, double ya, double da)
  {
    a_ = a;
    xa_ = xa;
    ya_ = ya;
    da_ = da;
  }
  void range(int k0, int k1)
  {
    Output &o = out_;
    for (int k = k0; k < k1; ++k) {
      const double dx = minimumImage(xa_ - cand_.bx[k], cand_.length);
      const double dy = ya_ - cand_.by[k];
      const double reach = cand_.reachFactor * (da_ + cand_.bd[k]);
      const double range = reach + cand_.skin, inner = reach + cand_.shell;
      const double sigma = 0.5 * (da_ + cand_.bd[k]);
      const double rsq = dx * dx + dy * dy, cutoffSq = cutoffFactorSq * sigma * sigma;
      const PairIndex pair{a_, cand_.items[k]};
      o.pairs[o.n] = o.innerPairs[o.innerN] = pair;
      o.cutoffSq[o.n] = o.innerCutoffSq[o.innerN] = cutoffSq;
      if constexpr (Refreshed) o.innerSq[o.n] = inner * inner;
      o.n += rsq < range * range;
      o.innerN += rsq < inner * inner;
    }
  }
  const Output &output() const { return out_; }

private:
  const Candidates cand_;
  Output out_;
  int a_ = 0;
  double xa_ = 0.0, ya_ = 0.0, da_ = 0.0;
};

// The grain-grain lists of one build, or one grain's grain-base pairs, through Append.
template <class Append>
Output appendGrainPairs(const CellGrid &grid, const Candidates &cand, const Output &out)
{
  Append append(cand, out);
  grid.forEachNearbyRange(
      [&](int ka) { append.point(cand.items[ka], cand.bx[ka], cand.by[ka], cand.bd[ka]); },
      [&](int k0, int k1) { append.range(k0, k1); });
  return append.output();
}
template <class Append>
Output appendBasePairs(const CellGrid &baseGrid, const Candidates &cand, int i,
                       const Eigen::Vector2d &p, double d, const Output &out)
{
  Append append(cand, out);
  append.point(i, p.x(), p.y(), d);
  baseGrid.forNeighbourRanges(p, [&](int k0, int k1) { append.range(k0, k1); });
  return append.output();
}

// Each build in one function with everything inlined (flatten), once per version.
[[gnu::flatten]] Output grainPairsScalar(const CellGrid &grid, const Candidates &cand,
                                         const Output &out)
{
  return appendGrainPairs<ScalarAppend<false>>(grid, cand, out);
}
[[gnu::flatten]] Output basePairsScalar(const CellGrid &baseGrid, const Candidates &cand, int i,
                                        const Eigen::Vector2d &p, double d, const Output &out)
{
  return appendBasePairs<ScalarAppend<true>>(baseGrid, cand, i, p, d, out);
}

#ifdef SAWTOOTH_REF_AVX512
// ScalarAppend eight candidates at a time, with the same IEEE operations in the same order (no
// fused multiply-add: the kernel is compiled with -ffp-contract=off), so the same lists. It
// writes whole vectors: up to 7 entries of scratch past the counts.
template <bool Refreshed> class Avx512Append {
public:
  SAWTOOTH_REF_AVX512 Avx512Append(const Candidates &cand, const Output &out)
      : items_(cand.items), bx_(cand.bx), by_(cand.by), bd_(cand.bd), out_(out),
        length_(_mm512_set1_pd(cand.length)), half_(_mm512_set1_pd(0.5 * cand.length)),
        minusHalf_(_mm512_set1_pd(-0.5 * cand.length)), reach_(_mm512_set1_pd(cand.reachFactor)),
        skin_(_mm512_set1_pd(cand.skin)), shell_(_mm512_set1_pd(cand.shell)),
        pointFive_(_mm512_set1_pd(0.5)), factor_(_mm512_set1_pd(cutoffFactorSq)),
        spread_(_mm512_set_epi32(7, 7, 6, 6, 5, 5, 4, 4, 3, 3, 2, 2, 1, 1, 0, 0))
  {
  }
  SAWTOOTH_REF_AVX512 void point(int a, double xa, double ya, double da)
  {
    first_ = _mm512_set1_epi64(static_cast<unsigned>(a)); // PairIndex{i, j}: i in the low half
    x_ = _mm512_set1_pd(xa);
    y_ = _mm512_set1_pd(ya);
    d_ = _mm512_set1_pd(da);
  }
  SAWTOOTH_REF_AVX512 void range(int k0, int k1)
  {
    Output &o = out_;
    for (int k = k0; k < k1; k += 8) {
      const __mmask8 live = k1 - k >= 8 ? 0xff : static_cast<__mmask8>((1u << (k1 - k)) - 1);
      __m512d dx = _mm512_sub_pd(x_, _mm512_maskz_loadu_pd(live, bx_ + k));
      const __mmask8 above = _mm512_cmp_pd_mask(dx, half_, _CMP_GT_OQ); // minimumImage
      const __mmask8 below = _mm512_cmp_pd_mask(dx, minusHalf_, _CMP_LT_OQ);
      dx = _mm512_mask_sub_pd(dx, above, dx, length_);
      dx = _mm512_mask_add_pd(dx, below, dx, length_);
      const __m512d dy = _mm512_sub_pd(y_, _mm512_maskz_loadu_pd(live, by_ + k));
      const __m512d sum = _mm512_add_pd(d_, _mm512_maskz_loadu_pd(live, bd_ + k));
      const __m512d reach = _mm512_mul_pd(reach_, sum);
      const __m512d range = _mm512_add_pd(reach, skin_), inner = _mm512_add_pd(reach, shell_);
      const __m512d sigma = _mm512_mul_pd(pointFive_, sum);
      const __m512d rsq = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy));
      const __m512d innerSq = _mm512_mul_pd(inner, inner);
      const __mmask8 keep =
          _mm512_mask_cmp_pd_mask(live, rsq, _mm512_mul_pd(range, range), _CMP_LT_OQ);
      const __mmask8 keepInner = _mm512_mask_cmp_pd_mask(live, rsq, innerSq, _CMP_LT_OQ);
      // partner c into the upper half of 64-bit lane c, beside a (AVX-512F only)
      const __m512i pair = _mm512_mask_permutexvar_epi32(
          first_, 0xaaaa, spread_, _mm512_maskz_loadu_epi32(live, items_ + k));
      const __m512d cutoffSq = _mm512_mul_pd(_mm512_mul_pd(factor_, sigma), sigma);
      _mm512_storeu_si512(o.pairs + o.n, _mm512_maskz_compress_epi64(keep, pair));
      _mm512_storeu_pd(o.cutoffSq + o.n, _mm512_maskz_compress_pd(keep, cutoffSq));
      if constexpr (Refreshed)
        _mm512_storeu_pd(o.innerSq + o.n, _mm512_maskz_compress_pd(keep, innerSq));
      _mm512_storeu_si512(o.innerPairs + o.innerN, _mm512_maskz_compress_epi64(keepInner, pair));
      _mm512_storeu_pd(o.innerCutoffSq + o.innerN, _mm512_maskz_compress_pd(keepInner, cutoffSq));
      o.n += static_cast<std::size_t>(__builtin_popcount(keep));
      o.innerN += static_cast<std::size_t>(__builtin_popcount(keepInner));
    }
  }
  const Output &output() const { return out_; }

private:
  const int *const items_;
  const double *const bx_, *const by_, *const bd_;
  Output out_;
  const __m512d length_, half_, minusHalf_, reach_, skin_, shell_, pointFive_, factor_;
  const __m512i spread_;
  __m512i first_{};
  __m512d x_{}, y_{}, d_{};
};

SAWTOOTH_REF_AVX512 [[gnu::flatten]] Output
grainPairsAvx512(const CellGrid &grid, const Candidates &cand, const Output &out)
{
  return appendGrainPairs<Avx512Append<false>>(grid, cand, out);
}
SAWTOOTH_REF_AVX512 [[gnu::flatten]] Output basePairsAvx512(const CellGrid &baseGrid,
                                                            const Candidates &cand, int i,
                                                            const Eigen::Vector2d &p, double d,
                                                            const Output &out)
{
  return appendBasePairs<Avx512Append<true>>(baseGrid, cand, i, p, d, out);
}
#endif

void setCounts(const Output &out, NeighbourList &list, NeighbourList &inner)
{
  list.count = out.n;
  inner.count = out.innerN;
}

} // namespace

void buildGrainPairs(const CellGrid &grid, double length, double skin, double shell,
                     NeighbourList &list, NeighbourList &inner)
{
  // Each point meets at most the points of 5 cells (own, right, three above).
  const std::size_t room = static_cast<std::size_t>(grid.points()) * 5 * grid.maxOccupancy();
  list.count = inner.count = 0;
  reserve(list, room);
  reserve(inner, room);
  const Candidates cand = candidates(grid, length, skin, shell);
#ifdef SAWTOOTH_REF_AVX512
  if (hasAvx512()) {
    setCounts(grainPairsAvx512(grid, cand, output(list, inner)), list, inner);
    return;
  }
#endif
  setCounts(grainPairsScalar(grid, cand, output(list, inner)), list, inner);
}

void buildGrainBasePairs(const CellGrid &baseGrid, const std::vector<Eigen::Vector2d> &x,
                         const std::vector<double> &diameter, double baseOffset, double length,
                         double skin, double shell, NeighbourList &list, NeighbourList &inner)
{
  const std::size_t room = 9 * static_cast<std::size_t>(baseGrid.maxOccupancy());
  const Candidates cand = candidates(baseGrid, length, skin, shell);
#ifdef SAWTOOTH_REF_AVX512
  const auto append = hasAvx512() ? basePairsAvx512 : basePairsScalar;
#else
  const auto append = basePairsScalar;
#endif
  list.count = inner.count = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    reserve(list, room);
    reserve(inner, room);
    const Eigen::Vector2d p(x[i].x(), x[i].y() - baseOffset);
    setCounts(append(baseGrid, cand, static_cast<int>(i), p, diameter[i], output(list, inner)),
              list, inner);
  }
}

} // namespace sawtooth_ref
