// restricted_upper() (cycle_kernels.hpp): the restricted upper part that the fused restricted
// residual reads after the first forward sweep, and the first sweep's row ranges beside it.
// Built from the matrix, the smoother's blocks and the aggregates in three passes: a count per
// row, the aggregates' row pointers, a copy per row.
#include <bit>
#include <cstdint>
#include <vector>

#include "pamg/cycle_kernels.hpp"
#include "pamg/error.hpp"
#include "pamg/huge_vector.hpp"
#include "parallel.hpp"
#include "sweep_order.hpp"

namespace pamg {
namespace {

// A row is "plain" when its columns are strictly increasing, all in its own block (rows
// [lo, lo + br)) and its diagonal is among them: then its later entries are exactly those after
// the diagonal, its first-sweep range is the entries before it, and the copy pass copies one run.
// Most rows of a particle matrix are (blocks of 16384 rows). Returns the diagonal's place in the
// row, or kPlainNone. Counts and flags without branches (a branch per entry on the ordering made
// this pass 2.4 ns an entry on the seed, 2.4 fine SpMV-equivalents; session 13): with the
// columns increasing, the diagonal is at the number of columns below it, and the row lies in
// its block when its first and last columns do.
constexpr std::uint32_t kPlainNone = ~std::uint32_t{0};
// restricted_upper()'s flags beside a row's count and place (below 2^60 entries).
constexpr std::uint64_t kPlain = std::uint64_t{1} << 63;    // plain_diagonal found it plain
constexpr std::uint64_t kRounded = std::uint64_t{1} << 62;  // plain, its a_ii not a float
constexpr std::uint64_t kMember = std::uint64_t{1} << 61;   // in an aggregate
constexpr std::uint64_t kFlags = kPlain | kRounded | kMember;
// Compact columns: a member's distance from its aggregate's first member in the bits from
// kOffShift (15 bits), its place below them; a later column lies within kNear of its row.
// Then every column is within 2 kNear + 1 < 2^15 of the base (compact only below 2^44 entries).
constexpr int kOffShift = 44;
constexpr std::uint64_t kPlaceBits = (std::uint64_t{1} << kOffShift) - 1;
constexpr index_t kNear = 16383;

std::uint32_t plain_diagonal(const index_t* c, offset_t len, index_t i, index_t lo, index_t br) {
  if (len <= 0 || len >= static_cast<offset_t>(kPlainNone)) return kPlainNone;
  index_t below = 0;
  unsigned unsorted = 0;
  for (offset_t q = 0; q < len; ++q) below += c[q] < i ? 1 : 0;
  for (offset_t q = 1; q < len; ++q) unsorted |= c[q] <= c[q - 1] ? 1u : 0u;
  const auto ubr = static_cast<std::uint32_t>(br);
  const bool inside = static_cast<std::uint32_t>(c[0] - lo) < ubr &&
                      static_cast<std::uint32_t>(c[len - 1] - lo) < ubr;
  if (unsorted != 0 || !inside || below == len || c[below] != i) return kPlainNone;
  return static_cast<std::uint32_t>(below);
}

// A plain row's later entries: the columns less base (0, or the aggregate's first member for
// compact columns), the values negated (-U). One loop, not std::copy_n and a loop: a call per
// row of ~6 entries cost more than the copy.
template <class C, class V>
void copy_negated(const index_t* col, const V* val, offset_t run, index_t base, C* out_col,
                  V* out_val) {
  for (offset_t q = 0; q < run; ++q) {
    out_col[q] = static_cast<C>(col[q] - base);
    out_val[q] = -val[q];
  }
}

}  // namespace

RestrictedUpper restricted_upper(const CsrView& a, std::span<const float> val32,
                                 const SmootherBlocks& sb, std::span<const index_t> members_ptr,
                                 std::span<const index_t> members,
                                 std::span<std::uint32_t> first_ranges, bool compact_columns) {
  if (members_ptr.empty()) throw Error("restricted_upper: no aggregates");
  if (!first_ranges.empty() && first_ranges.size() != 2 * static_cast<std::size_t>(a.rows))
    throw Error("restricted_upper: the first-sweep ranges do not match the matrix");
  std::uint32_t* ranges = first_ranges.empty() ? nullptr : first_ranges.data();
  if (!val32.empty() && static_cast<offset_t>(val32.size()) != a.nnz())
    throw Error("restricted_upper: the float values do not match the matrix");
  const index_t n = a.rows;
  const index_t nc = static_cast<index_t>(members_ptr.size()) - 1;
  const detail::SweepOrder order(sb);  // relaxed after row i: order.later(order.row(i), j)
  const offset_t* rp = a.row_ptr.data();
  const index_t* col = a.col.data();
  // With float values the sweep divides by the double a_ii but the unfused residual reads the
  // float one: r_i = (a_ii - a32_ii) x_i - (U x)_i. That diagonal term (a relative 6e-8) is kept
  // as one more entry, so that the fused residual is the unfused one up to the order of the sums.
  const bool single = !val32.empty();
  auto diagonal_rounding = [&](index_t i, offset_t k) {
    return single && col[k] == i ? a.val[k] - static_cast<double>(val32[k]) : 0.0;
  };
  const bool parallel = n > detail::kParallelRows;
  // Each aggregate's row holds its rows' later entries one after the other, in member order:
  // columns are not merged, so that the rows of A are read once in order (twice: count, copy)
  // and each row's entries go to a place known in advance. Merging them per column saved 41 % of
  // the entries on the seed's matrix, but needs a search per entry and built 1.4x slower.
  // Per row, written before it is read (not initialised): its count of entries, then its place
  // in the result, with three flags in the high bits. Plain rows (plain_diagonal) keep their
  // diagonal's place and its float rounding for the copy pass, which then reads no double value
  // of theirs (reading a_ii again touched every cache line of A's values, 105 MB on the seed):
  // in the first-sweep ranges when they are asked for, whose plain entries are {0, place} (the
  // rounding's bits stand in the 0 until the copy pass restores it), else in arrays of their own.
  // Fresh pages cost more than the walk in a process's first setup (a 1 MB array in 4 KB pages:
  // 256 faults, 3-6 ms), so no array is added where one can hold it (session 13).
  detail::HugeBuffer<std::uint64_t> start(static_cast<std::size_t>(n));
  const std::size_t own = ranges == nullptr ? static_cast<std::size_t>(n) : 0;
  detail::HugeBuffer<std::uint32_t> own_place(own), own_rounding(single ? own : 0);
  std::uint32_t* place = ranges != nullptr ? ranges + 1 : own_place.data();
  std::uint32_t* round_bits = ranges != nullptr ? ranges : own_rounding.data();
  const std::size_t stride = ranges != nullptr ? 2 : 1;
  bool compact = compact_columns && a.nnz() + n < static_cast<offset_t>(kPlaceBits);
  bool near = compact;  // every later column within kNear of its row
#pragma omp parallel for schedule(static) reduction(&& : near) if (parallel)
  for (index_t i = 0; i < n; ++i) {
    const detail::SweepOrder::Row row = order.row(i);
    const offset_t b = rp[i], e = rp[i + 1];
    const std::uint32_t at = plain_diagonal(col + b, e - b, i, row.lo, order.block_rows());
    if (at != kPlainNone) {
      const offset_t d = b + at;
      near = near && (d + 1 == e || col[e - 1] - i <= kNear);  // its last column is its farthest
      const double r = diagonal_rounding(i, d);
      place[stride * i] = at;  // with ranges: the range's end
      if (r != 0)
        round_bits[stride * i] = std::bit_cast<std::uint32_t>(static_cast<float>(r));
      else if (ranges != nullptr)
        ranges[2 * static_cast<std::size_t>(i)] = 0;
      start[i] = static_cast<std::uint64_t>(e - d - 1 + (r != 0 ? 1 : 0)) | kPlain |
                 (r != 0 ? kRounded : 0);
      continue;
    }
    // Values read only at the diagonal: the count is a pass over the columns alone (reading
    // both value arrays at every entry made this pass as slow as the copy).
    // The first sweep's range (first_sweep_ranges) from the same test, when asked for.
    offset_t count = 0;
    detail::FirstRange range(b);
    for (offset_t k = b; k < e; ++k) {
      const index_t j = col[k];
      if (j == i) {
        count += single && a.val[k] != static_cast<double>(val32[k]) ? 1 : 0;
      } else if (order.later(row, j)) {
        ++count;
        near = near && j - i <= kNear && i - j <= kNear;
      } else {
        range.add(k);
      }
    }
    start[i] = static_cast<std::uint64_t>(count);
    if (ranges != nullptr) range.store(ranges, i);
  }
  RestrictedUpper ru;
  ru.rows = nc;
  ru.cols = a.cols;
  ru.row_ptr.assign(static_cast<std::size_t>(nc) + 1, 0);
  compact = compact && near;
  // With compact columns asked for and possible, every place lies below kOffShift's bits (the
  // rows' offsets above them), whether or not a member further on turns compact off.
  const std::uint64_t place_bits = compact ? kPlaceBits : ~kFlags;
  if (compact) ru.base.resize(static_cast<std::size_t>(nc));
  std::uint64_t at = 0;
  for (index_t c = 0; c < nc; ++c) {
    // Members in increasing order (Hierarchy::finish_aggregates): the first is the smallest.
    const index_t first = members_ptr[c] < members_ptr[c + 1] ? members[members_ptr[c]] : 0;
    if (compact) ru.base[c] = first;
    for (index_t m = members_ptr[c]; m < members_ptr[c + 1]; ++m) {
      const std::uint64_t s = start[members[m]];
      const index_t off = members[m] - first;
      compact = compact && 0 <= off && off <= kNear + 1;
      const std::uint64_t off_bits = compact ? static_cast<std::uint64_t>(off) << kOffShift : 0;
      start[members[m]] = at | off_bits | (s & kFlags) | kMember;
      at += s & ~kFlags;
    }
    ru.row_ptr[c + 1] = static_cast<offset_t>(at);
  }
  if (!compact) ru.base = {};  // a member too far from its first: the columns in full
  (compact ? ru.col16.resize(at) : ru.col.resize(at));
  (single ? ru.val32.resize(at) : ru.val.resize(at));
  // Written row by row in the copy pass below, in full or less the row's aggregate's base.
  index_t* out_col = ru.col.data();
  std::int16_t* out_col16 = ru.col16.data();
  double* out_val = ru.val.data();
  float* out_val32 = ru.val32.data();
#pragma omp parallel for schedule(static) if (parallel)
  for (index_t i = 0; i < n; ++i) {
    const std::uint64_t s = start[i];
    const bool rounded = (s & kRounded) != 0;
    float r = 0;
    if (rounded) {
      r = std::bit_cast<float>(round_bits[stride * i]);
      if (ranges != nullptr) ranges[2 * static_cast<std::size_t>(i)] = 0;  // the range's start
    }
    if ((s & kMember) == 0) continue;
    offset_t e = static_cast<offset_t>(s & place_bits);
    // Compact: the columns less base, the row's aggregate's first member.
    const index_t base = compact ? i - static_cast<index_t>((s & ~kFlags) >> kOffShift) : 0;
    auto put_col = [&](offset_t at_e, index_t j) {
      if (compact)
        out_col16[at_e] = static_cast<std::int16_t>(j - base);
      else
        out_col[at_e] = j;
    };
    if ((s & kPlain) != 0) {  // the rounding of the diagonal, then the run after it
      const offset_t d = rp[i] + place[stride * i];
      if (rounded) {
        put_col(e, i);
        out_val32[e++] = r;
      }
      const offset_t run = rp[i + 1] - d - 1;
      const index_t* from = col + d + 1;
      if (single && compact)
        copy_negated(from, val32.data() + d + 1, run, base, out_col16 + e, out_val32 + e);
      else if (single)
        copy_negated(from, val32.data() + d + 1, run, 0, out_col + e, out_val32 + e);
      else if (compact)
        copy_negated(from, a.val.data() + d + 1, run, base, out_col16 + e, out_val + e);
      else
        copy_negated(from, a.val.data() + d + 1, run, 0, out_col + e, out_val + e);
      continue;
    }
    const detail::SweepOrder::Row row = order.row(i);
    for (offset_t k = rp[i]; k < rp[i + 1]; ++k) {
      if (col[k] == i) {  // never later than itself; kept only for its rounding
        if (const double d = diagonal_rounding(i, k); d != 0) {
          put_col(e, i);
          out_val32[e++] = static_cast<float>(d);
        }
        continue;
      }
      if (!order.later(row, col[k])) continue;
      put_col(e, col[k]);
      if (single)
        out_val32[e] = -val32[k];
      else
        out_val[e] = -a.val[k];
      ++e;
    }
  }
  return ru;
}

}  // namespace pamg
