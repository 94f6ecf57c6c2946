#pragma once
// The slowest modes of the frozen step and where they sit (docs/tank.md, session 13).
//
// On a frozen layout the step is affine, step(s) = J s + c (flow/frozen.hpp), and the plain
// march is a power iteration on J: its eigenvalues with |lambda| >= 1 are the modes that keep it
// (and Anderson) from the fixed point. J is too large to build in 3D, so Arnoldi (with classical
// Gram-Schmidt done twice) on J in the weighted coordinates y = w s (the march's own norm: u by
// a speed, p by a stress), one step per iteration: J v = (step(a v) - step(0)) / a, with a
// scaling v to |step(0)| so that the linear solves' relative tolerance is relative to the same
// size as for the march. The Ritz pairs of the Hessenberg matrix approximate the outer spectrum,
// the modes near and above 1 first; each with its Arnoldi residual |h_{m+1,m} y_m| (small: the
// pair is converged).
//
// Where a mode sits: the share of its squared weighted norm in the pressure, and within given
// distances of the walls (per particle, e.g. flow::wall_distance of the moving walls, in l0).
#include <Eigen/Dense>
#include <vector>

#include "flow/frozen.hpp"

namespace pamg::mps::flow {

struct FrozenModes {
  Eigen::VectorXcd values;   // Ritz values, largest |lambda| first
  Eigen::MatrixXcd vectors;  // their Ritz vectors (weighted coordinates, unit norm), one a column
  Eigen::VectorXd residuals;  // |J x - lambda x| of each (Arnoldi's estimate)
  int steps = 0;             // Arnoldi steps taken (fewer than asked when the space closed)
};

// `steps` Arnoldi steps of the frozen step of `solver` on `layout`, from `start` (weighted
// coordinates; the march's last change is a good start: it is rich in the slow modes). The
// solver's state is left at the last application. pamg::Error on sizes that do not match.
template <int D>
FrozenModes frozen_modes(FlowSolver<D>& solver, const std::vector<Vec<D>>& layout, const std::vector<double>& weight,
                         const std::vector<double>& start, int steps);

// Where a mode (weighted coordinates, D + 1 entries a particle) sits.
struct ModePlace {
  double pressure = 0.0;          // share of |x|^2 in the pressure entries
  std::vector<double> within;     // share in the particles with distance <= each of the limits
  std::size_t largest = 0;        // the particle with the largest share
};
ModePlace mode_place(int dim, const Eigen::VectorXcd& x, const std::vector<double>& distance,
                     const std::vector<double>& limits);

}  // namespace pamg::mps::flow
