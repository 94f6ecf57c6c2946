#pragma once
// The reuse tests' problems and checks (test_reuse*.cpp): a water column whose surface moves,
// the row map between two of its states, a pattern changed in place, and the checks that a
// remapped hierarchy is galerkin()'s.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "pamg/aggregation.hpp"
#include "pamg/csr.hpp"
#include "pamg/hierarchy.hpp"
#include "pamg/kcycle.hpp"
#include "pamg/krylov.hpp"

namespace pamg::testing {

// A water column on an nx x ny grid: the cells below a wavy surface y < h(x) are unknowns (the
// 5-point Laplacian, Dirichlet zero above the surface and at the walls). `phase` moves the wave,
// so that from one phase to the next cells appear and disappear at the surface only; `reverse`
// numbers the rows the other way round (a reordering of the particles).
struct Column {
  pamg::CsrMatrix a;
  std::vector<long long> cell;  // per row: its cell id j * nx + i (the particle's identity)
};

inline Column column(int nx, int ny, double phase, bool reverse = false) {
  auto wet = [&](int i, int j) {
    const double h = 0.7 * ny + 0.08 * ny * std::sin(6.0 * i / nx + phase);
    return i >= 0 && i < nx && j >= 0 && j < h;
  };
  Column c;
  std::map<long long, index_t> row;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      if (wet(i, j)) c.cell.push_back(static_cast<long long>(j) * nx + i);
  if (reverse) std::reverse(c.cell.begin(), c.cell.end());
  for (std::size_t r = 0; r < c.cell.size(); ++r) row[c.cell[r]] = static_cast<index_t>(r);
  const auto n = static_cast<index_t>(c.cell.size());
  c.a.rows = c.a.cols = n;
  c.a.row_ptr.assign(1, 0);
  for (index_t r = 0; r < n; ++r) {
    const int i = static_cast<int>(c.cell[r] % nx), j = static_cast<int>(c.cell[r] / nx);
    std::vector<std::pair<index_t, double>> e = {{r, 4.0}};
    for (auto [di, dj] : {std::pair{-1, 0}, {1, 0}, {0, -1}, {0, 1}})
      if (wet(i + di, j + dj))
        e.emplace_back(row[static_cast<long long>(j + dj) * nx + i + di], -1.0);
    std::sort(e.begin(), e.end());
    for (auto [col, v] : e) {
      c.a.col.push_back(col);
      c.a.val.push_back(v);
    }
    c.a.row_ptr.push_back(static_cast<pamg::offset_t>(c.a.col.size()));
  }
  return c;
}

// old_row of `next` against `prev` through the cell ids.
inline std::vector<index_t> row_map(const Column& prev, const Column& next) {
  std::map<long long, index_t> old;
  for (std::size_t r = 0; r < prev.cell.size(); ++r) old[prev.cell[r]] = static_cast<index_t>(r);
  std::vector<index_t> map;
  for (long long id : next.cell) map.push_back(old.count(id) ? old[id] : -1);
  return map;
}

inline int kcycle_iterations(pamg::Hierarchy& h) {
  const pamg::CsrView a = h.level(0).a.view();
  pamg::KCycle cycle(h, {});
  std::vector<double> b(a.rows, 1.0), x(a.rows, 0.0);
  pamg::SolveReport rep;
  pamg::krylov_solve(a, cycle, b, x, {}, rep, 0);
  EXPECT_TRUE(rep.converged);
  return rep.iterations;
}

// Every coarse level is galerkin() of the one above on its composed aggregates, bitwise, and
// every level's 1/a_ii and float copy are those of its values.
inline void expect_one_pass_galerkin(const pamg::Hierarchy& h) {
  for (int k = 0; k < h.num_levels(); ++k) {
    const pamg::Level& l = h.level(k);
    if (k + 1 < h.num_levels()) {
      const pamg::CsrMatrix one_pass = pamg::galerkin(l.a.view(), l.to_coarse);
      EXPECT_EQ(h.level(k + 1).a.row_ptr, one_pass.row_ptr) << "level " << k + 1;
      EXPECT_EQ(h.level(k + 1).a.col, one_pass.col) << "level " << k + 1;
      // Bit for bit (== would take -0.0 for +0.0).
      const std::vector<double>& val = h.level(k + 1).a.val;
      EXPECT_TRUE(val.size() == one_pass.val.size() &&
                  std::memcmp(val.data(), one_pass.val.data(), val.size() * sizeof(double)) == 0)
          << "level " << k + 1;
    }
    ASSERT_EQ(l.inv_diag.size(), static_cast<std::size_t>(l.a.rows));
    for (index_t i = 0; i < l.a.rows; ++i)
      for (pamg::offset_t q = l.a.row_ptr[i]; q < l.a.row_ptr[i + 1]; ++q) {
        if (l.a.col[q] == i) {
          ASSERT_EQ(l.inv_diag[i], 1.0 / l.a.val[q]) << "level " << k;
        }
      }
    ASSERT_EQ(l.val32.size(), l.a.val.size()) << "level " << k;
    for (std::size_t q = 0; q < l.a.val.size(); ++q)
      ASSERT_EQ(l.val32[q], static_cast<float>(l.a.val[q])) << "level " << k;
  }
}

// How many phases of the last setup or remap have this name.
inline int phases(const pamg::Hierarchy& h, const std::string& name) {
  int count = 0;
  for (const pamg::SetupPhase& p : h.info().setup_profile) count += p.name == name;
  return count;
}

inline pamg::HierarchyParams small_coarse() {
  pamg::HierarchyParams p;
  p.coarse_size = 50;  // several levels on these small problems
  return p;
}

// c's matrix with its pattern changed but not its rows: every 97th row coupled to the row two
// after it (-0.5 both ways, the diagonals raised to match), every 89th row's coupling to the next
// row taken away (both ways, the diagonals lowered to match).
inline pamg::CsrMatrix changed_pattern(const pamg::CsrMatrix& a) {
  const index_t n = a.rows;
  std::vector<std::map<index_t, double>> rows(n);
  for (index_t i = 0; i < n; ++i)
    for (pamg::offset_t q = a.row_ptr[i]; q < a.row_ptr[i + 1]; ++q) rows[i][a.col[q]] = a.val[q];
  auto couple = [&](index_t i, index_t j, double v) {
    rows[i][j] += v, rows[j][i] += v, rows[i][i] -= v, rows[j][j] -= v;
    if (rows[i][j] == 0.0) rows[i].erase(j), rows[j].erase(i);
  };
  for (index_t i = 0; i + 2 < n; i += 97)
    if (!rows[i].count(i + 2)) couple(i, i + 2, -0.5);
  for (index_t i = 5; i + 1 < n; i += 89)
    if (rows[i].count(i + 1)) couple(i, i + 1, -rows[i][i + 1]);
  pamg::CsrMatrix m;
  m.rows = m.cols = n;
  m.row_ptr.assign(1, 0);
  for (const auto& r : rows) {
    for (auto [j, v] : r) m.col.push_back(j), m.val.push_back(v);
    m.row_ptr.push_back(static_cast<pamg::offset_t>(m.col.size()));
  }
  return m;
}


// D a D with d_i = 1 + by (i mod period): new values on a's pattern, still symmetric (the
// values a time step changes while the aggregates may stay).
inline pamg::CsrMatrix rescaled(const pamg::CsrMatrix& a, double by, index_t period) {
  pamg::CsrMatrix m = a;
  auto d = [&](index_t i) { return 1.0 + by * static_cast<double>(i % period); };
  for (index_t i = 0; i < m.rows; ++i)
    for (auto q = m.row_ptr[i]; q < m.row_ptr[i + 1]; ++q) m.val[q] *= d(i) * d(m.col[q]);
  return m;
}

}  // namespace pamg::testing
