// The numbering of a coarse level (pamg/coarse_numbering.hpp): reverse Cuthill-McKee, the
// symmetric permutation of the coarse matrix and the matching renumbering of the aggregates.
// Sequential where the order is decided (the BFS), so the numbering is the same at any thread
// count; the permutation of the matrix is parallel over rows.
#include "pamg/coarse_numbering.hpp"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <string>
#include <utility>

#include "large_arrays.hpp"
#include "pamg/error.hpp"
#include "parallel.hpp"

namespace pamg {
namespace {

constexpr std::array<std::pair<std::string_view, CoarseNumbering>, 3> kNames{{
    {"first-row", CoarseNumbering::first_row},
    {"centroid", CoarseNumbering::centroid},
    {"rcm", CoarseNumbering::rcm},
}};

constexpr index_t kNumbered = -1;  // mark of a row already in the order

// Breadth-first search from root over the unvisited rows (mark = stamp), appending them to
// order in Cuthill-McKee order (each row's new neighbours in increasing degree, ties by index).
// Returns where the last level starts in order and the number of levels (the eccentricity of
// root plus one); order grows by the component.
std::pair<std::size_t, std::size_t> bfs(const CsrView& a, const std::vector<index_t>& degree,
                                        index_t root, std::vector<index_t>& mark, index_t stamp,
                                        std::vector<index_t>& order) {
  const std::size_t begin = order.size();
  order.push_back(root);
  mark[root] = stamp;
  std::size_t level_start = begin, level_end = order.size(), last_level = begin, levels = 0;
  while (level_start < level_end) {
    last_level = level_start;
    ++levels;
    for (std::size_t q = level_start; q < level_end; ++q) {
      const index_t i = order[q];
      const std::size_t first_new = order.size();
      for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k) {
        const index_t j = a.col[k];
        if (mark[j] == stamp || mark[j] == kNumbered) continue;  // non-symmetric patterns
        mark[j] = stamp;
        order.push_back(j);
      }
      std::sort(order.begin() + static_cast<std::ptrdiff_t>(first_new), order.end(),
                [&](index_t x, index_t y) {
                  return degree[x] != degree[y] ? degree[x] < degree[y] : x < y;
                });
    }
    level_start = level_end;
    level_end = order.size();
  }
  return {last_level, levels};
}

}  // namespace

std::string_view to_string(CoarseNumbering k) {
  for (const auto& [name, value] : kNames)
    if (value == k) return name;
  return "?";
}

CoarseNumbering parse_coarse_numbering(std::string_view s) {
  for (const auto& [name, value] : kNames)
    if (name == s) return value;
  throw Error("unknown coarse numbering '" + std::string(s) +
              "' (expected first-row, centroid or rcm)");
}

std::vector<index_t> coarse_order(const CsrView& a, CoarseNumbering kind) {
  const index_t n = a.rows;
  std::vector<index_t> order;
  order.reserve(static_cast<std::size_t>(n));
  if (kind == CoarseNumbering::centroid)
    throw Error("coarse_order: the centroid order needs the aggregates (centroid_order)");
  if (kind == CoarseNumbering::first_row) {
    for (index_t i = 0; i < n; ++i) order.push_back(i);
    return order;
  }
  std::vector<index_t> degree(static_cast<std::size_t>(n));
  for (index_t i = 0; i < n; ++i) degree[i] = static_cast<index_t>(a.row_ptr[i + 1] - a.row_ptr[i]);
  // mark[i] == 0: not yet numbered; the trial searches of the pseudo-peripheral row use their
  // own stamps (> 1) and are undone by truncating the order.
  std::vector<index_t> mark(static_cast<std::size_t>(n), 0);
  index_t stamp = 1;
  for (index_t start = 0; start < n; ++start) {
    if (mark[start] == kNumbered) continue;
    // A pseudo-peripheral root (George & Liu): from the first unnumbered row, move to a row of
    // least degree in the last level while that lengthens the search; at most a few searches.
    index_t root = start;
    std::size_t depth = 0;
    for (int trial = 0; trial < 4; ++trial) {
      const std::size_t base = order.size();
      const auto [last, ecc] = bfs(a, degree, root, mark, ++stamp, order);
      index_t best = order[last];
      for (std::size_t q = last; q < order.size(); ++q)
        if (degree[order[q]] < degree[best]) best = order[q];
      order.resize(base);
      if (trial > 0 && ecc <= depth) break;
      depth = ecc;
      root = best;
    }
    const std::size_t base = order.size();
    bfs(a, degree, root, mark, ++stamp, order);
    for (std::size_t q = base; q < order.size(); ++q) mark[order[q]] = kNumbered;
  }
  std::reverse(order.begin(), order.end());
  return order;
}

std::vector<index_t> centroid_order(const Aggregates& agg) {
  std::vector<double> sum(static_cast<std::size_t>(agg.count), 0.0);
  std::vector<index_t> count(static_cast<std::size_t>(agg.count), 0);
  for (std::size_t i = 0; i < agg.aggregate.size(); ++i)
    if (const index_t c = agg.aggregate[i]; c >= 0) {
      sum[c] += static_cast<double>(i);
      ++count[c];
    }
  for (index_t c = 0; c < agg.count; ++c) sum[c] = count[c] > 0 ? sum[c] / count[c] : 0.0;
  std::vector<index_t> order(static_cast<std::size_t>(agg.count));
  for (index_t c = 0; c < agg.count; ++c) order[c] = c;
  std::stable_sort(order.begin(), order.end(),
                   [&](index_t x, index_t y) { return sum[x] < sum[y]; });
  return order;
}

CsrMatrix permute_symmetric(const CsrView& a, std::span<const index_t> new_to_old) {
  const index_t n = a.rows;
  if (a.cols != n)
    throw Error("permute_symmetric: the matrix is " + std::to_string(n) + " x " +
                std::to_string(a.cols) + ", not square");
  if (new_to_old.size() != static_cast<std::size_t>(n))
    throw Error("permute_symmetric: the order has " + std::to_string(new_to_old.size()) +
                " entries for " + std::to_string(n) + " rows");
  std::vector<index_t> old_to_new(static_cast<std::size_t>(n), -1);
  for (index_t r = 0; r < n; ++r) {
    const index_t o = new_to_old[r];
    if (o < 0 || o >= n || old_to_new[o] >= 0)
      throw Error("permute_symmetric: order[" + std::to_string(r) + "] = " + std::to_string(o) +
                  (o < 0 || o >= n ? " is out of range" : " appears twice") +
                  ": not a permutation of the rows");
    old_to_new[o] = r;
  }
  CsrMatrix p;
  p.rows = p.cols = n;
  p.row_ptr.assign(static_cast<std::size_t>(n) + 1, 0);
  for (index_t r = 0; r < n; ++r)
    p.row_ptr[r + 1] = p.row_ptr[r] + (a.row_ptr[new_to_old[r] + 1] - a.row_ptr[new_to_old[r]]);
  detail::assign_large(p.col, p.row_ptr[n], index_t{0});
  detail::assign_large(p.val, p.row_ptr[n], 0.0);
#pragma omp parallel if (n > detail::kParallelRows)
  {
    std::vector<std::pair<index_t, double>> row;
#pragma omp for schedule(static)
    for (index_t r = 0; r < n; ++r) {
      const index_t o = new_to_old[r];
      row.clear();
      for (offset_t k = a.row_ptr[o]; k < a.row_ptr[o + 1]; ++k)
        row.emplace_back(old_to_new[a.col[k]], a.val[k]);
      std::sort(row.begin(), row.end(),
                [](const auto& x, const auto& y) { return x.first < y.first; });
      offset_t at = p.row_ptr[r];
      for (const auto& [c, v] : row) {
        p.col[at] = c;
        p.val[at++] = v;
      }
    }
  }
  return p;
}

void renumber_aggregates(Aggregates& pass, std::span<const index_t> new_to_old) {
  if (new_to_old.size() != static_cast<std::size_t>(pass.count))
    throw Error("renumber_aggregates: the order has " + std::to_string(new_to_old.size()) +
                " entries for " + std::to_string(pass.count) + " aggregates");
  std::vector<index_t> old_to_new(new_to_old.size());
  for (std::size_t r = 0; r < new_to_old.size(); ++r)
    old_to_new[new_to_old[r]] = static_cast<index_t>(r);
  for (index_t& c : pass.aggregate)
    if (c >= 0) c = old_to_new[c];
}

void number_coarse_level(CoarseNumbering kind, std::vector<Aggregates>& passes, CsrMatrix& coarse) {
  if (kind == CoarseNumbering::first_row || passes.empty()) return;
  std::vector<index_t> order;
  if (kind == CoarseNumbering::centroid) {
    Aggregates agg = passes[0];
    for (std::size_t q = 1; q < passes.size(); ++q) agg = compose(agg, passes[q]);
    order = centroid_order(agg);
  } else {
    order = coarse_order(coarse.view(), kind);
  }
  coarse = permute_symmetric(coarse.view(), order);
  renumber_aggregates(passes.back(), order);
}

GatherLocality gather_locality(const CsrView& a) {
  double offsets = 0, lines = 0, far = 0, off_entries = 0;
  for (index_t i = 0; i < a.rows; ++i) {
    index_t prev_line = -1;
    for (offset_t k = a.row_ptr[i]; k < a.row_ptr[i + 1]; ++k) {
      const index_t j = a.col[k];
      const index_t line = j >> 3;  // 8 doubles per 64-byte line
      lines += line != prev_line;
      prev_line = line;
      if (j == i) continue;
      const index_t d = std::abs(j - i);
      offsets += d;
      far += d > 4096;
      off_entries += 1;
    }
  }
  GatherLocality g;
  const double entries = static_cast<double>(a.nnz());
  if (off_entries > 0) {
    g.mean_offset = offsets / off_entries;
    g.far_fraction = far / off_entries;
  }
  if (entries > 0) g.lines_per_entry = lines / entries;
  return g;
}

}  // namespace pamg
