// pamg-bench-pairing: the pairing passes of a hierarchy's first two levels alone, on one matrix
// (issue 12, item 1: the pairing's cost per entry, and its 2-thread speed-up). Each pass is
// called as Hierarchy::build calls it (plain pairing, or quality pairing with its row sums, on
// the level matrix and then on the pair matrix), best of --repeats calls, process CPU and wall
// time per call, nanoseconds per entry of the matrix paired, and a hash of the aggregates, so
// that two binaries (or two thread counts) can be compared for identical aggregates; likewise
// each pass's Galerkin product (best of --repeats, a hash of its pattern and value bits).
//   OMP_NUM_THREADS=2 pamg-bench-pairing --matrix seed.petsc --kinds pairwise,quality
//       --threads 1,2 --repeats 5
#include <malloc.h>
#include <omp.h>
#include <sys/resource.h>

#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include "pamg/aggregation.hpp"
#include "pamg/error.hpp"
#include "pamg/io.hpp"
#include "pamg/quality_aggregation.hpp"

namespace {

double cpu_now() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

long long minor_faults() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_minflt;
}

double wall_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::uint64_t hash(const pamg::Aggregates& a) { return pamg::aggregates_hash(a); }

// FNV-1a of a coarse matrix's row pointers, columns and value bits: two binaries' Galerkin
// products compared bitwise.
std::uint64_t hash(const pamg::CsrMatrix& m) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](const void* p, std::size_t bytes) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t k = 0; k < bytes; ++k) {
      h ^= b[k];
      h *= 1099511628211ull;
    }
  };
  mix(m.row_ptr.data(), m.row_ptr.size() * sizeof(pamg::offset_t));
  mix(m.col.data(), m.col.size() * sizeof(pamg::index_t));
  mix(m.val.data(), m.val.size() * sizeof(double));
  return h;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::size_t at = 0;
  while (at <= s.size()) {
    const std::size_t comma = s.find(',', at);
    const std::size_t end = comma == std::string::npos ? s.size() : comma;
    if (end > at) out.push_back(s.substr(at, end - at));
    if (comma == std::string::npos) break;
    at = comma + 1;
  }
  return out;
}

struct Timing {
  double cpu = INFINITY, wall = INFINITY;
  long long faults = 0;  // minor page faults of the last call
};

// Best of `repeats` calls of f (returning Aggregates); the last result is kept.
template <class F>
Timing best_of(int repeats, F&& f, pamg::Aggregates& out) {
  Timing t;
  for (int r = 0; r < repeats; ++r) {
    const double c0 = cpu_now(), w0 = wall_now();
    const long long f0 = minor_faults();
    out = f();
    t.faults = minor_faults() - f0;
    t.cpu = std::min(t.cpu, cpu_now() - c0);
    t.wall = std::min(t.wall, wall_now() - w0);
  }
  return t;
}

void report(const char* kind, int threads, int level, int pass, const pamg::CsrView& a,
            const Timing& t, const pamg::Aggregates& agg) {
  const double nnz = static_cast<double>(a.nnz());
  std::printf(
      "%-9s t=%d level %d pass %d  rows %9d nnz %10.0f  cpu %.4f s wall %.4f s  "
      "%.2f ns/entry (cpu)  faults %lld  aggregates %d  hash %016" PRIx64 "\n",
      kind, threads, level, pass, a.rows, nnz, t.cpu, t.wall, 1e9 * t.cpu / nnz, t.faults,
      agg.count, hash(agg));
}

}  // namespace

int main(int argc, char** argv) {
  std::string matrix, kinds = "pairwise,quality", threads = "1";
  int repeats = 5, levels = 2;
  bool keep_memory = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "pamg-bench-pairing: %s needs a value\n", arg.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (arg == "--matrix")
      matrix = value();
    else if (arg == "--kinds")
      kinds = value();
    else if (arg == "--threads")
      threads = value();
    else if (arg == "--repeats")
      repeats = std::stoi(value());
    else if (arg == "--levels")
      levels = std::stoi(value());
    else if (arg == "--keep-memory")
      keep_memory = true;
    else {
      std::fprintf(stderr,
                   "usage: pamg-bench-pairing --matrix FILE [--kinds pairwise,quality] "
                   "[--threads 1,2] [--repeats 5] [--levels 2] [--keep-memory]\n");
      return 2;
    }
  }
  if (matrix.empty() || repeats < 1 || levels < 1) {
    std::fprintf(stderr, "pamg-bench-pairing: --matrix is required; repeats, levels >= 1\n");
    return 2;
  }
  if (keep_memory) {
    // glibc keeps what a call frees and hands it to the next call: the kernel's cost without
    // the first touch of fresh pages (a warm setup in a long-running process comes close).
    mallopt(M_MMAP_THRESHOLD, 1 << 30);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
  }
  try {
    const pamg::CsrMatrix a0 = pamg::read_matrix(matrix);
    pamg::AggregationParams p;  // the defaults: block_rows, strength, quality bound
    for (const std::string& kind : split(kinds)) {
      const bool quality = kind == "quality";
      if (!quality && kind != "pairwise") throw pamg::Error("unknown kind " + kind);
      for (const std::string& ts : split(threads)) {
        const int t = std::stoi(ts);
        omp_set_num_threads(t);
        pamg::CsrMatrix level = pamg::copy(a0.view());
        for (int k = 0; k < levels; ++k) {
          pamg::CsrMatrix pairs;
          pamg::CsrView view = level.view();
          std::vector<double> sums;
          pamg::Aggregates agg;
          if (quality) {
            Timing ts_sums;
            for (int r = 0; r < repeats; ++r) {
              const double c0 = cpu_now(), w0 = wall_now();
              sums = pamg::symmetric_row_sums(view, true);
              ts_sums.cpu = std::min(ts_sums.cpu, cpu_now() - c0);
              ts_sums.wall = std::min(ts_sums.wall, wall_now() - w0);
            }
            std::printf("%-9s t=%d level %d row sums             cpu %.4f s wall %.4f s\n",
                        kind.c_str(), t, k, ts_sums.cpu, ts_sums.wall);
          }
          for (int pass = 0; pass < 2; ++pass) {
            const bool first = pass == 0;
            // The blocks Hierarchy::build pairs the pass in (coarse levels: pairing_block_rows).
            pamg::AggregationParams q = p;
            if (k > 0) q.block_rows = pamg::pairing_block_rows(view.rows, p.block_rows);
            // A level's first quality pass makes the row sums in its own scan, as
            // Hierarchy::build calls it; checked against symmetric_row_sums bitwise.
            std::vector<double> fused;
            const Timing tm = best_of(
                repeats,
                [&] {
                  if (quality && first)
                    return pamg::quality_aggregation_with_sums(view, q, true, fused);
                  return quality ? pamg::quality_aggregation(view, q, first, true, sums)
                                 : pamg::pairwise_aggregation(view, q, first, true);
                },
                agg);
            if (quality && first &&
                (fused.size() != sums.size() ||
                 std::memcmp(fused.data(), sums.data(), sums.size() * sizeof(double)) != 0))
              throw pamg::Error("the pass's row sums differ from symmetric_row_sums");
            report(kind.c_str(), t, k, pass, view, tm, agg);
            pamg::CsrMatrix next;
            Timing tg;
            for (int r = 0; r < repeats; ++r) {
              const double c0 = cpu_now(), w0 = wall_now();
              next = pamg::galerkin(view, agg);
              tg.cpu = std::min(tg.cpu, cpu_now() - c0);
              tg.wall = std::min(tg.wall, wall_now() - w0);
            }
            std::printf("%-9s t=%d level %d galerkin %d  rows %9d nnz %10lld  cpu %.4f s "
                        "wall %.4f s  %.2f ns/entry (cpu)  hash %016" PRIx64 "\n",
                        kind.c_str(), t, k, pass, next.rows, static_cast<long long>(next.nnz()),
                        tg.cpu, tg.wall, 1e9 * tg.cpu / static_cast<double>(view.nnz()),
                        hash(next));
            if (quality && first) sums = pamg::aggregate_sums(agg, sums);
            pairs = std::move(next);
            view = pairs.view();
          }
          level = std::move(pairs);
          if (level.rows < 2000) break;
        }
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pamg-bench-pairing: %s\n", e.what());
    return 1;
  }
  return 0;
}
