// The pairing kernels' rewrites for speed (session 12: the block work arrays, the fused
// dominance and crossing pass, the quality pass's branch-free candidate search) must not change
// a single aggregate. The hashes below are those of the code before the rewrite (main 0c4ffea),
// for both passes of a level (the second on the pair matrix, with the summed row sums), plain
// and quality pairing, at 1 and 2 threads, on the gallery's families at sizes past the parallel
// threshold and in several blocks. A change of the pairing rule changes them on purpose: then
// regenerate them (PAMG_PRINT_PAIRING_HASHES=1 prints the new ones) and say why in the log.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "pamg/aggregation.hpp"
#include "pamg/gallery.hpp"
#include "pamg/quality_aggregation.hpp"
#include "problems.hpp"

namespace {

using pamg::index_t;

std::uint64_t hash(const pamg::Aggregates& a) { return pamg::aggregates_hash(a); }

struct Case {
  const char* name;
  pamg::CsrMatrix a;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  out.push_back({"perturbed", pamg::gallery::perturbed_poisson2d(300, 300, 0.4, 7)});
  out.push_back({"poisson3d", pamg::gallery::poisson3d(40, 40, 40)});
  out.push_back({"aniso-1e-3", pamg::gallery::poisson2d(260, 260, 1e-3)});
  out.push_back({"convdiff-pe100", pamg::gallery::convection_diffusion2d(260, 260, 100)});
  out.push_back({"jump-1e4", pamg::gallery::jump_poisson2d(260, 260, 1e4)});
  out.push_back({"random-m", pamg::testing::random_m_matrix(70000, 11)});
  return out;
}

// Both passes of one level as Hierarchy::build runs them; the hashes of the two passes.
std::pair<std::uint64_t, std::uint64_t> two_passes(const pamg::CsrMatrix& a, bool quality,
                                                   index_t block_rows) {
  const bool symmetric = pamg::is_symmetric(a.view());
  pamg::AggregationParams p;
  p.block_rows = block_rows;
  std::vector<double> sums;
  if (quality) sums = pamg::symmetric_row_sums(a.view(), symmetric);
  const pamg::Aggregates first = quality
                                     ? pamg::quality_aggregation(a.view(), p, true, symmetric, sums)
                                     : pamg::pairwise_aggregation(a.view(), p, true, symmetric);
  const pamg::CsrMatrix pairs = pamg::galerkin(a.view(), first);
  if (quality) sums = pamg::aggregate_sums(first, sums);
  const pamg::Aggregates second =
      quality ? pamg::quality_aggregation(pairs.view(), p, false, symmetric, sums)
              : pamg::pairwise_aggregation(pairs.view(), p, false, symmetric);
  return {hash(first), hash(second)};
}

struct Expected {
  const char* name;
  bool quality;
  index_t block_rows;
  std::uint64_t first, second;
};

// From main 0c4ffea (before the session-12 rewrite), identical at 1 and 2 threads.
const Expected kExpected[] = {
#include "pairing_identity_hashes.inc"
};

}  // namespace

TEST(PairingIdentity, AggregatesAreThoseOfTheCodeBeforeTheRewrite) {
  const bool print = std::getenv("PAMG_PRINT_PAIRING_HASHES") != nullptr;
  const int saved = omp_get_max_threads();
  int checked = 0;
  for (const Case& c : cases())
    for (const bool quality : {false, true})
      for (const index_t block_rows : {index_t{0}, index_t{16384}, index_t{30000}}) {
        for (const int threads : {1, 2}) {
          omp_set_num_threads(threads);
          const auto [first, second] = two_passes(c.a, quality, block_rows);
          if (print && threads == 1)
            std::printf("    {\"%s\", %s, %d, 0x%016llxull, 0x%016llxull},\n", c.name,
                        quality ? "true" : "false", block_rows,
                        static_cast<unsigned long long>(first),
                        static_cast<unsigned long long>(second));
          for (const Expected& e : kExpected) {
            if (std::string(e.name) == c.name && e.quality == quality &&
                e.block_rows == block_rows) {
              EXPECT_EQ(first, e.first)
                  << c.name << (quality ? " quality" : " pairwise") << " blocks " << block_rows
                  << " threads " << threads << ": first pass";
              EXPECT_EQ(second, e.second)
                  << c.name << (quality ? " quality" : " pairwise") << " blocks " << block_rows
                  << " threads " << threads << ": second pass";
              ++checked;
            }
          }
        }
      }
  omp_set_num_threads(saved);
  if (!print) {
    EXPECT_EQ(checked, 6 * 2 * 3 * 2);  // every case has its expected hashes
  }
}

// The dominance test sums |a_ij| in two interleaved halves for speed and must leave out exactly
// the rows the column-order sum does. Row 0 below: a_00 = 5 and off-diagonal magnitudes 1, u, u,
// u (u = 2^-53). In column order 1 + u + u + u rounds to 1, so a_00 >= 5 * 1 leaves the row out;
// the halves give 1 + 2^-52, whose bound 5 (1 + 2^-52) rounds above 5. The re-check in column
// order near the bound must keep the row out; with a_00 one ulp below 5 it must pair.
TEST(PairingIdentity, DominanceTestIsTheColumnOrderOneAtItsBound) {
  const double u = std::ldexp(1.0, -53);
  for (const double a00 : {5.0, std::nextafter(5.0, 0.0)}) {
    std::vector<index_t> ri, ci;
    std::vector<double> v;
    auto add = [&](index_t i, index_t j, double x) {
      ri.push_back(i), ci.push_back(j), v.push_back(x);
    };
    add(0, 0, a00);
    const double off[] = {-1.0, -u, -u, -u};
    for (index_t j = 1; j <= 4; ++j) {
      add(0, j, off[j - 1]);
      add(j, 0, off[j - 1]);
      add(j, j, 1.0);
    }
    const pamg::CsrMatrix a = pamg::from_triplets(5, 5, ri, ci, v, pamg::Duplicates::sum);
    // The definition: a_ii >= delta sum_{j != i} |a_ij|, summed in column order.
    pamg::AggregationParams p;
    double column_order = 0;
    for (const double x : off) column_order += std::abs(x);
    const bool dominant = a00 >= p.diagonal_dominance * column_order;
    EXPECT_EQ(dominant, a00 == 5.0);  // the case is what the comment says
    const pamg::Aggregates plain = pamg::pairwise_aggregation(a.view(), p, true, true);
    const std::vector<double> sums = pamg::symmetric_row_sums(a.view(), true);
    const pamg::Aggregates quality = pamg::quality_aggregation(a.view(), p, true, true, sums);
    EXPECT_EQ(plain.aggregate[0] < 0, dominant) << "plain pairing, a_00 = " << a00;
    EXPECT_EQ(quality.aggregate[0] < 0, dominant) << "quality pairing, a_00 = " << a00;
  }
}
