// Hierarchy::remap with the symmetry given (HierarchyParams::symmetry, as the dam break sets
// it) validates the new matrix into a spare one and swaps it in (detail::validate_into): one
// pass over A instead of validate() and a copy. It must give the hierarchy the copy gives, say
// what validate() says about a bad matrix, and leave the hierarchy as it was when it throws,
// through the alternation of the two buffers.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include "pamg/csr.hpp"
#include "pamg/error.hpp"
#include "pamg/gallery.hpp"
#include "pamg/hierarchy.hpp"
#include "problems.hpp"

namespace {

using pamg::index_t;

using pamg::testing::identity_map;

// D a D with d_i = 1 + by (i mod 7): new values, still symmetric.
pamg::CsrMatrix scaled(const pamg::CsrMatrix& a, double by) {
  pamg::CsrMatrix m = a;
  auto d = [&](index_t i) { return 1.0 + by * static_cast<double>(i % 7); };
  for (index_t i = 0; i < m.rows; ++i)
    for (auto q = m.row_ptr[i]; q < m.row_ptr[i + 1]; ++q) m.val[q] *= d(i) * d(m.col[q]);
  return m;
}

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
    const pamg::CsrMatrix next = scaled(a, 1e-3 * (step + 1));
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
