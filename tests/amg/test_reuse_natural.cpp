// Level 0's values pass of a matrix handed over reads the fine rows in their natural order on a
// layout kept from the pass before (galerkin_values.hpp, NaturalLayout): each coarse entry's
// positions, each row's place in the restricted upper part. It must write what the aggregate
// order writes, bit for bit, also on the steps where the layout is stale: a pattern changed
// (positions searched anew, coarse rows rebuilt, upper counts moved) and changed back.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "pamg/backend.hpp"
#include "pamg/csr.hpp"
#include "pamg/gallery.hpp"
#include "pamg/hierarchy.hpp"
#include "problems.hpp"
#include "reuse_fixtures.hpp"

namespace {

using pamg::index_t;
using namespace pamg::testing;

// a with every 89th row's coupling to the next row moved to the row two after it (where it has
// none): other columns in as many entries, so that the kept positions are stale but their count
// is not.
pamg::CsrMatrix moved_couplings(const pamg::CsrMatrix& a) {
  std::vector<std::map<index_t, double>> rows(static_cast<std::size_t>(a.rows));
  for (index_t i = 0; i < a.rows; ++i)
    for (auto q = a.row_ptr[i]; q < a.row_ptr[i + 1]; ++q) rows[i][a.col[q]] = a.val[q];
  for (index_t i = 5; i + 2 < a.rows; i += 89) {
    if (!rows[i].count(i + 1) || rows[i].count(i + 2)) continue;
    const double v = rows[i][i + 1];
    rows[i].erase(i + 1), rows[i + 1].erase(i);
    rows[i][i + 2] = v, rows[i + 2][i] = v;
    rows[i + 1][i + 1] += v, rows[i + 2][i + 2] -= v;  // each row's sum as before
  }
  pamg::CsrMatrix m;
  m.rows = m.cols = a.rows;
  m.row_ptr.assign(1, 0);
  for (const auto& r : rows) {
    for (auto [j, v] : r) m.col.push_back(j), m.val.push_back(v);
    m.row_ptr.push_back(static_cast<pamg::offset_t>(m.col.size()));
  }
  return m;
}

// The steps: new values twice (the layout made, then used), moved couplings twice (positions
// stale, the layout made again), a changed pattern three times (the layout made, then used), the
// first pattern twice.
std::vector<pamg::CsrMatrix> steps(const pamg::CsrMatrix& a) {
  const pamg::CsrMatrix moved = moved_couplings(a), changed = changed_pattern(a);
  const pamg::CsrMatrix* pattern[] = {&a, &a, &moved, &moved, &changed, &changed, &changed, &a, &a};
  std::vector<pamg::CsrMatrix> out;
  for (int s = 0; s < 9; ++s) out.push_back(rescaled(*pattern[s], 1e-3 * (s + 1), 5));
  EXPECT_EQ(moved.nnz(), a.nnz());
  EXPECT_NE(moved.col, a.col);
  return out;
}

}  // namespace

TEST(ReuseNatural, HandedOverPassIsTheAggregateOrdersBitwiseThroughPatternChanges) {
  const pamg::CsrMatrix a = pamg::gallery::perturbed_poisson2d(60, 60, 0.3, 7);
  pamg::HierarchyParams given = small_coarse();
  given.symmetry = pamg::Symmetry::symmetric;  // as the dam break: the checked pass
  pamg::Hierarchy moved(a.view(), given), viewed(a.view(), given);
  ASSERT_GE(moved.num_levels(), 3);
  const std::vector<index_t> id = identity_map(a.rows);
  int step = 0;
  for (const pamg::CsrMatrix& next : steps(a)) {
    const std::string when = "step " + std::to_string(step++);
    ASSERT_TRUE(moved.remap(pamg::CsrMatrix(next), id)) << when;
    ASSERT_TRUE(viewed.remap(next.view(), id)) << when;
    ASSERT_EQ(moved.num_levels(), viewed.num_levels()) << when;
    for (int k = 0; k < moved.num_levels(); ++k) {
      const pamg::Level& l = moved.level(k);
      const pamg::Level& m = viewed.level(k);
      EXPECT_EQ(l.a.row_ptr, m.a.row_ptr) << when << ", level " << k;
      EXPECT_EQ(l.a.col, m.a.col) << when << ", level " << k;
      EXPECT_EQ(l.a.val, m.a.val) << when << ", level " << k;
      EXPECT_EQ(l.val32, m.val32) << when << ", level " << k;
      EXPECT_EQ(l.inv_diag, m.inv_diag) << when << ", level " << k;
    }
  }
}

// Through the backend (the dam break's path, with the K-cycle's restricted upper part made in
// the same pass): the same iterations and the same solution, bit for bit, on every step.
TEST(ReuseNatural, BackendSolvesAsTheViewThroughPatternChanges) {
  const pamg::CsrMatrix a = pamg::gallery::perturbed_poisson2d(50, 50, 0.3, 11);
  pamg::Params p;
  p.reuse.enabled = true;
  p.reuse.keep_coarse_factor = true;
  p.hierarchy.symmetry = pamg::Symmetry::symmetric;
  auto moved = pamg::make_backend("pa-amg", p);
  auto viewed = pamg::make_backend("pa-amg", p);
  moved->setup(a.view());
  viewed->setup(a.view());
  const std::vector<index_t> id = identity_map(a.rows);
  const std::vector<double> b(static_cast<std::size_t>(a.rows), 1.0);
  for (auto* backend : {moved.get(), viewed.get()}) {  // the reuse's yardstick: a first solve
    std::vector<double> x(b.size(), 0.0);
    ASSERT_TRUE(backend->solve(b, x).converged);
  }
  int step = 0;
  for (const pamg::CsrMatrix& next : steps(a)) {
    moved->update(pamg::CsrMatrix(next), id);
    viewed->update(next.view(), id);
    std::vector<double> x1(b.size(), 0.0), x2(b.size(), 0.0);
    const pamg::SolveReport r1 = moved->solve(b, x1), r2 = viewed->solve(b, x2);
    EXPECT_TRUE(r1.setup_reused) << "step " << step;
    EXPECT_TRUE(r1.converged) << "step " << step;
    EXPECT_EQ(r1.iterations, r2.iterations) << "step " << step;
    EXPECT_EQ(x1, x2) << "step " << step;
    ++step;
  }
}
