// Hierarchy::remap with the symmetry given (HierarchyParams::symmetry, as the dam break sets
// it) validates the new matrix into a spare one and swaps it in (detail::validate_into): one
// pass over A instead of validate() and a copy. It must give the hierarchy the copy gives, say
// what validate() says about a bad matrix, and leave the hierarchy as it was when it throws,
// through the alternation of the two buffers.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "pamg/backend.hpp"
#include "pamg/csr.hpp"
#include "pamg/error.hpp"
#include "pamg/gallery.hpp"
#include "pamg/hierarchy.hpp"
#include "problems.hpp"
#include "reuse_fixtures.hpp"

namespace {

using pamg::index_t;

using pamg::testing::identity_map;
using pamg::testing::rescaled;

void expect_same_levels(const pamg::Hierarchy& x, const pamg::Hierarchy& y, const char* when) {
  ASSERT_EQ(x.num_levels(), y.num_levels()) << when;
  for (int k = 0; k < x.num_levels(); ++k) {
    const pamg::Level& l = x.level(k);
    const pamg::Level& m = y.level(k);
    EXPECT_EQ(l.a.rows, m.a.rows) << when << ", level " << k;
    EXPECT_EQ(l.a.row_ptr, m.a.row_ptr) << when << ", level " << k;
    EXPECT_EQ(l.a.col, m.a.col) << when << ", level " << k;
    EXPECT_EQ(l.a.val, m.a.val) << when << ", level " << k;
    EXPECT_EQ(l.val32, m.val32) << when << ", level " << k;
    EXPECT_EQ(l.inv_diag, m.inv_diag) << when << ", level " << k;
  }
}

std::string validate_message(const pamg::CsrMatrix& m) {
  try {
    pamg::validate(m.view());
  } catch (const pamg::Error& e) {
    return e.what();
  }
  return "valid";
}

}  // namespace

TEST(ReuseValidate, SpareMatrixRemapIsTheCopyRemapAndRejectsBadMatrices) {
  const pamg::CsrMatrix a = pamg::gallery::perturbed_poisson2d(60, 60, 0.3, 7);
  pamg::HierarchyParams given;
  given.coarse_size = 100;
  given.symmetry = pamg::Symmetry::symmetric;  // validated into the spare matrix
  pamg::HierarchyParams tested = given;
  tested.symmetry = pamg::Symmetry::automatic;  // validated and tested, then copied
  pamg::Hierarchy h(a.view(), given), ref(a.view(), tested);
  ASSERT_GE(h.num_levels(), 3);
  const std::vector<index_t> id = identity_map(a.rows);

  // Corruptions, each at row 17 (validate() names the row): NaN, unsorted, duplicate, an
  // out-of-range column, a non-positive diagonal, row pointers past the end.
  const std::vector<std::function<void(pamg::CsrMatrix&)>> corrupt = {
      [](pamg::CsrMatrix& m) { m.val[m.row_ptr[17] + 1] = std::nan(""); },
      [](pamg::CsrMatrix& m) { std::swap(m.col[m.row_ptr[17]], m.col[m.row_ptr[17] + 1]); },
      [](pamg::CsrMatrix& m) { m.col[m.row_ptr[17] + 1] = m.col[m.row_ptr[17]]; },
      [](pamg::CsrMatrix& m) { m.col[m.row_ptr[17] + 1] = m.cols + 3; },
      [](pamg::CsrMatrix& m) {
        for (auto q = m.row_ptr[17]; q < m.row_ptr[18]; ++q)
          if (m.col[q] == 17) m.val[q] = -1.0;
      },
      [](pamg::CsrMatrix& m) { m.row_ptr[18] = m.row_ptr[m.rows] + 5; },
  };
  // Valid matrices alternate with bad ones, so that each buffer is the target of both.
  for (int step = 0; step < 8; ++step) {
    const pamg::CsrMatrix next = rescaled(a, 1e-3 * (step + 1), 7);
    ASSERT_TRUE(h.remap(next.view(), id));
    ASSERT_TRUE(ref.remap(next.view(), id));
    expect_same_levels(h, ref, "after a valid matrix");
    EXPECT_EQ(h.level(0).a.val, next.val);
    pamg::CsrMatrix bad = next;
    corrupt[step % corrupt.size()](bad);
    const std::string expected = validate_message(bad);
    ASSERT_NE(expected, "valid");
    ASSERT_NE(expected.find("row 17"), std::string::npos) << expected;
    try {
      (void)h.remap(bad.view(), id);
      ADD_FAILURE() << "step " << step << ": a bad matrix was accepted";
    } catch (const pamg::Error& e) {
      EXPECT_EQ(std::string(e.what()), expected) << "step " << step;
    }
    expect_same_levels(h, ref, "after a bad matrix");  // as it was
  }
}

// A matrix handed over (remap(CsrMatrix&&), as the dam break does) on the old rows is checked
// by level 0's values pass as it reads each row, not by a pass of its own: a bad one must still
// get validate()'s message and leave the hierarchy as it was, its level 0 values remade from the
// old matrix and level 1's swapped back, also right after the setup (values from the pairwise
// passes, not from a remap); a good one gives the hierarchy of the spare-matrix remap.
TEST(ReuseValidate, HandedOverMatrixIsCheckedInTheValuesPassAndRestoredWhenBad) {
  const pamg::CsrMatrix a = pamg::gallery::perturbed_poisson2d(60, 60, 0.3, 7);
  pamg::HierarchyParams given;
  given.coarse_size = 100;
  given.symmetry = pamg::Symmetry::symmetric;
  pamg::Hierarchy h(a.view(), given), ref(a.view(), given);
  ASSERT_GE(h.num_levels(), 3);
  const std::vector<index_t> id = identity_map(a.rows);
  auto at17 = [](pamg::CsrMatrix& m, int entry) -> auto& { return m.col[m.row_ptr[17] + entry]; };
  const std::vector<std::function<void(pamg::CsrMatrix&)>> corrupt = {
      [](pamg::CsrMatrix& m) { m.val[m.row_ptr[17] + 1] = std::nan(""); },
      [](pamg::CsrMatrix& m) { m.val[m.row_ptr[17]] = std::numeric_limits<double>::infinity(); },
      [&](pamg::CsrMatrix& m) { std::swap(at17(m, 0), at17(m, 1)); },
      [&](pamg::CsrMatrix& m) { at17(m, 1) = at17(m, 0); },
      [&](pamg::CsrMatrix& m) { at17(m, 1) = m.cols + 3; },
      [&](pamg::CsrMatrix& m) { at17(m, 0) = -4; },
      [](pamg::CsrMatrix& m) {
        for (auto q = m.row_ptr[17]; q < m.row_ptr[18]; ++q)
          if (m.col[q] == 17) m.val[q] = 0.0;
      },
      [](pamg::CsrMatrix& m) { m.row_ptr[18] = m.row_ptr[m.rows] + 5; },
  };
  auto refuse = [&](const pamg::CsrMatrix& bad, const std::string& when) {
    const std::string expected = validate_message(bad);
    ASSERT_NE(expected.find("row 17"), std::string::npos) << expected;
    pamg::CsrMatrix handed = bad;
    try {
      (void)h.remap(std::move(handed), id);
      ADD_FAILURE() << when << ": a bad matrix was accepted";
    } catch (const pamg::Error& e) {
      EXPECT_EQ(std::string(e.what()), expected) << when;
    }
    ASSERT_EQ(handed.val.size(), bad.val.size()) << when << ": a refused matrix stays the caller's";
    EXPECT_EQ(std::memcmp(handed.val.data(), bad.val.data(), bad.val.size() * sizeof(double)), 0)
        << when;  // bitwise: NaN is one of the corruptions
    EXPECT_EQ(handed.col, bad.col) << when;
    expect_same_levels(h, ref, when.c_str());  // as it was
  };
  for (std::size_t step = 0; step < corrupt.size(); ++step) {
    const pamg::CsrMatrix next = rescaled(a, 1e-3 * static_cast<double>(step + 1), 7);
    pamg::CsrMatrix bad = next;
    corrupt[step](bad);
    if (step == 0) refuse(bad, "right after the setup");
    pamg::CsrMatrix handed = next;
    ASSERT_TRUE(h.remap(std::move(handed), id));
    EXPECT_TRUE(handed.val.empty()) << "a matrix remapped is taken over";
    const auto& profile = h.info().setup_profile;
    EXPECT_TRUE(std::any_of(profile.begin(), profile.end(), [](const pamg::SetupPhase& ph) {
      return ph.name == "validate_pointers";
    })) << "the rows were checked in the values pass, not by a pass of their own";
    ASSERT_TRUE(ref.remap(next.view(), id));
    expect_same_levels(h, ref, "after a valid matrix");
    EXPECT_EQ(h.level(0).a.val, next.val);
    refuse(bad, "step " + std::to_string(step));
  }
}

// Through the backend (the dam break's path): update(CsrMatrix&&) solves as update(view) does,
// bit for bit, and a refused matrix leaves the backend solving as before.
TEST(ReuseValidate, BackendUpdateTakingTheMatrixOverSolvesAsTheCopy) {
  const pamg::CsrMatrix a = pamg::gallery::perturbed_poisson2d(50, 50, 0.3, 11);
  pamg::Params p;
  p.reuse.enabled = true;
  p.reuse.keep_coarse_factor = true;
  p.hierarchy.symmetry = pamg::Symmetry::symmetric;  // as the dam break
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
  for (int step = 0; step < 3; ++step) {
    const pamg::CsrMatrix next = rescaled(a, 2e-3 * (step + 1), 7);
    pamg::CsrMatrix bad = next;
    bad.val[bad.row_ptr[33]] = std::nan("");
    EXPECT_THROW(moved->update(std::move(bad), id), pamg::Error);
    moved->update(pamg::CsrMatrix(next), id);
    viewed->update(next.view(), id);
    std::vector<double> x1(b.size(), 0.0), x2(b.size(), 0.0);
    const pamg::SolveReport r1 = moved->solve(b, x1), r2 = viewed->solve(b, x2);
    EXPECT_TRUE(r1.setup_reused) << "step " << step;
    EXPECT_TRUE(r2.setup_reused) << "step " << step;
    EXPECT_TRUE(r1.converged);
    EXPECT_EQ(r1.iterations, r2.iterations) << "step " << step;
    EXPECT_EQ(x1, x2) << "step " << step;
  }
}

// Above the parallel pass's threshold (50 000 aggregates) at 2 threads: a bad row in another
// thread's share of the aggregates is found and refused as at 1 thread, and a good matrix gives
// the hierarchy of the spare-matrix remap.
TEST(ReuseValidate, HandedOverMatrixIsCheckedAtTwoThreads) {
  const pamg::CsrMatrix a = pamg::gallery::perturbed_poisson2d(480, 480, 0.3, 11);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(2);
  pamg::HierarchyParams given;
  given.symmetry = pamg::Symmetry::symmetric;
  pamg::Hierarchy h(a.view(), given), ref(a.view(), given);
  ASSERT_GT(h.level(1).a.rows, 50000);
  const std::vector<index_t> id = identity_map(a.rows);
  const pamg::CsrMatrix next = rescaled(a, 1e-3, 7);
  for (const index_t row : {index_t{17}, a.rows - 17}) {  // near either end of the aggregates
    pamg::CsrMatrix bad = next;
    bad.col[bad.row_ptr[row] + 1] = a.cols + 3;
    const std::string expected = validate_message(bad);
    ASSERT_NE(expected.find("row " + std::to_string(row)), std::string::npos) << expected;
    try {
      (void)h.remap(std::move(bad), id);
      ADD_FAILURE() << "row " << row << ": a bad matrix was accepted";
    } catch (const pamg::Error& e) {
      EXPECT_EQ(std::string(e.what()), expected);
    }
    expect_same_levels(h, ref, "after a bad matrix at 2 threads");
  }
  ASSERT_TRUE(h.remap(pamg::CsrMatrix(next), id));
  ASSERT_TRUE(ref.remap(next.view(), id));
  expect_same_levels(h, ref, "after a valid matrix at 2 threads");
  omp_set_num_threads(saved);
}
