// Microbenchmark: the survey pass on a matrix file, best of N CPU times.
#include <omp.h>
#include <time.h>
#include <cstdio>
#include <cstdlib>
#include "matrix_survey.hpp"
#include "pamg/io.hpp"
#include "pamg/vector_ops.hpp"
static double cpu() { timespec t; clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t); return t.tv_sec + 1e-9 * t.tv_nsec; }
int main(int argc, char** argv) {
  const pamg::CsrMatrix a = pamg::read_matrix(argv[1]);
  const int reps = atoi(argv[2]);
  pamg::detail::FinestValues fv; fv.single = true;
  std::vector<double> x(a.rows, 1.0), y(a.rows);
  double best[4] = {1e9, 1e9, 1e9, 1e9};
  for (int r = 0; r < reps; ++r) {
    double t = cpu(); pamg::spmv(a.view(), x, y); best[0] = std::min(best[0], cpu() - t);
    t = cpu(); auto s1 = pamg::detail::survey_matrix(a.view(), true); best[1] = std::min(best[1], cpu() - t);
    t = cpu(); auto s2 = pamg::detail::survey_matrix(a.view(), true, &fv); best[2] = std::min(best[2], cpu() - t);
    t = cpu(); auto s3 = pamg::detail::survey_matrix(a.view(), false); best[3] = std::min(best[3], cpu() - t);
    if (!s1.symmetric || !s2.symmetric) std::printf("not symmetric?\n");
  }
  std::printf("spmv %.4f s; survey+sym %.4f (%.2f spmv); +values %.4f (%.2f); no sym %.4f (%.2f)\n", best[0], best[1],
              best[1] / best[0], best[2], best[2] / best[0], best[3], best[3] / best[0]);
}
