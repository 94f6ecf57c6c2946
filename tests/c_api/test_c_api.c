/* The C interface compiled as C: a 2D Laplacian solved through pamg.h, return codes, the
 * residual, and the error paths. Prints what failed and returns non-zero on any failure. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pamg/pamg.h"

static int failures = 0;

#define CHECK(cond)                                                  \
  do {                                                               \
    if (!(cond)) {                                                   \
      fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
      ++failures;                                                    \
    }                                                                \
  } while (0)

/* 5-point -Laplacian on an m x m grid, rows sorted by column. */
static void laplacian2d(int m, int64_t* row_ptr, int32_t* col, double* val) {
  int64_t k = 0;
  row_ptr[0] = 0;
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < m; ++j) {
      const int32_t r = i * m + j;
      if (i > 0) { col[k] = r - m; val[k++] = -1.0; }
      if (j > 0) { col[k] = r - 1; val[k++] = -1.0; }
      col[k] = r; val[k++] = 4.0;
      if (j < m - 1) { col[k] = r + 1; val[k++] = -1.0; }
      if (i < m - 1) { col[k] = r + m; val[k++] = -1.0; }
      row_ptr[r + 1] = k;
    }
  }
}

static double relative_residual(int n, const int64_t* row_ptr, const int32_t* col,
                                const double* val, const double* b, const double* x) {
  double rr = 0.0, bb = 0.0;
  for (int i = 0; i < n; ++i) {
    double r = b[i];
    for (int64_t k = row_ptr[i]; k < row_ptr[i + 1]; ++k) r -= val[k] * x[col[k]];
    rr += r * r;
    bb += b[i] * b[i];
  }
  return sqrt(rr / bb);
}

int main(void) {
  enum { m = 50, n = m * m, max_nnz = 5 * n };
  int64_t* row_ptr = malloc((n + 1) * sizeof *row_ptr);
  int32_t* col = malloc(max_nnz * sizeof *col);
  double* val = malloc(max_nnz * sizeof *val);
  double* b = malloc(n * sizeof *b);
  double* x = calloc(n, sizeof *x);
  if (!row_ptr || !col || !val || !b || !x) return 2;
  laplacian2d(m, row_ptr, col, val);
  for (int i = 0; i < n; ++i) b[i] = 1.0 + (double)(i % 7);

  pamg_solver* s = pamg_solver_create(n, row_ptr, col, val);
  CHECK(s != NULL);
  if (s == NULL) {
    fprintf(stderr, "create: %s\n", pamg_last_error());
    return 1;
  }
  CHECK(strcmp(pamg_last_error(), "") == 0);

  int iterations = -1;
  double reported = -1.0;
  CHECK(pamg_solver_solve(s, b, x, 1e-9, 200, &iterations, &reported) == 0);
  const double actual = relative_residual(n, row_ptr, col, val, b, x);
  CHECK(iterations > 0 && iterations < 50);
  CHECK(reported <= 1e-9);
  CHECK(actual <= 1e-8);
  CHECK(fabs(actual - reported) <= 1e-10);

  /* Not converged within one iteration from zero. */
  memset(x, 0, n * sizeof *x);
  CHECK(pamg_solver_solve(s, b, x, 1e-14, 1, NULL, NULL) == 1);

  /* Error paths: NULL pointers and bad arguments give negative codes and a message. */
  CHECK(pamg_solver_solve(NULL, b, x, 1e-8, 10, NULL, NULL) < 0);
  CHECK(strlen(pamg_last_error()) > 0);
  CHECK(pamg_solver_solve(s, b, NULL, 1e-8, 10, NULL, NULL) < 0);
  CHECK(strstr(pamg_last_error(), "x is NULL") != NULL);
  CHECK(pamg_solver_solve(s, b, x, 0.0, 10, NULL, NULL) < 0);
  CHECK(pamg_solver_create(n, NULL, col, val) == NULL);
  CHECK(strstr(pamg_last_error(), "NULL") != NULL);
  CHECK(pamg_solver_create(0, row_ptr, col, val) == NULL);
  CHECK(pamg_solver_create(-3, row_ptr, col, val) == NULL);

  /* A column index out of range. */
  const int32_t saved = col[7];
  col[7] = n + 100;
  CHECK(pamg_solver_create(n, row_ptr, col, val) == NULL);
  CHECK(strlen(pamg_last_error()) > 0);
  fprintf(stderr, "expected error: %s\n", pamg_last_error());
  col[7] = saved;

  /* The exact quality check: set up again with it, still converging; bad values refused. */
  memset(x, 0, n * sizeof *x);
  CHECK(pamg_solver_set_exact_quality(s, 1, 6.5) == 0);
  CHECK(pamg_solver_solve(s, b, x, 1e-9, 200, &iterations, &reported) == 0);
  CHECK(relative_residual(n, row_ptr, col, val, b, x) <= 1e-8);
  CHECK(pamg_solver_set_exact_quality(s, 3, 6.5) < 0);
  CHECK(strstr(pamg_last_error(), "exact") != NULL);
  CHECK(pamg_solver_set_exact_quality(s, 1, -1.0) < 0);
  CHECK(pamg_solver_set_exact_quality(NULL, 0, 0.0) < 0);
  CHECK(pamg_solver_set_exact_quality(s, 0, 0.0) == 0);

  /* A successful call clears the message. */
  memset(x, 0, n * sizeof *x);
  CHECK(pamg_solver_solve(s, b, x, 1e-8, 200, NULL, NULL) == 0);
  CHECK(strcmp(pamg_last_error(), "") == 0);

  pamg_solver_destroy(s);
  pamg_solver_destroy(NULL);
  free(row_ptr); free(col); free(val); free(b); free(x);
  if (failures == 0) printf("c_api: all checks passed\n");
  return failures == 0 ? 0 : 1;
}
