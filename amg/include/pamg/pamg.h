/* pamg C interface (C and Fortran through ISO_C_BINDING). The solver takes the library's
 * defaults: `auto` (since session 11; before, PA-AMG + BiCGSTAB): unpreconditioned BiCGSTAB below
 * 1700 rows, else the PA-AMG K-cycle with FCG for a symmetric matrix and BiCGSTAB for a
 * non-symmetric one (docs/solver.md, "Choice by size and kind"). Matrices: CSR, 0-based, 64-bit row offsets, 32-bit
 * columns, positive diagonal. Errors: NULL or a negative return, with pamg_last_error(). */
#ifndef PAMG_H
#define PAMG_H
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct pamg_solver pamg_solver;

/* Setup with defaults; NULL on error (then see pamg_last_error()). The arrays are copied. */
pamg_solver* pamg_solver_create(int64_t n, const int64_t* row_ptr, const int32_t* col,
                                const double* val);
/* x holds the initial guess on entry. Returns 0 when converged, 1 when not, < 0 on error.
 * iterations and rel_residual may be NULL. */
int pamg_solver_solve(pamg_solver* s, const double* b, double* x, double tol, int max_iter,
                      int* iterations, double* rel_residual);
/* AGMG's exact quality check in the pairing (docs/solver.md, "BiCGSTAB flatness"): exact = 1
 * pairs by quality and accepts a union of two pairs only when its exact quality is below
 * quality_bound; exact = 0 turns it off (the pairing back to the automatic rule). quality_bound:
 * kappa_bar (> 1; 6.5 gives flat BiCGSTAB iterations on anisotropic diffusion), or 0 to keep the
 * current one (10 by default). Sets the solver up again on its matrix. Returns 0, or < 0 on error
 * (then the solver is as it was). */
int pamg_solver_set_exact_quality(pamg_solver* s, int exact, double quality_bound);
void pamg_solver_destroy(pamg_solver* s);
/* The message of the last error on this thread ("" when none). */
const char* pamg_last_error(void);

#ifdef __cplusplus
}
#endif
#endif
