// The solver's particle arrays replaced by the caller (after inserting or removing particles, or
// a frozen step putting its layout back): the per-particle flags follow the new count.
#include "flow/projection.hpp"
#include "pamg/error.hpp"

namespace pamg::mps::flow {

template <int D>
void FlowSolver<D>::reset_particles(std::vector<Vec<D>> x, std::vector<Vec<D>> u) {
  if (x.size() != u.size()) throw Error("flow: positions and velocities differ in size");
  if (x.empty()) throw Error("flow: no fluid particles");
  x_ = std::move(x);
  u_ = std::move(u);
  p_.resize(x_.size(), 0.0);
  surface_.assign(x_.size(), 0);
  if (!prescribed_.empty()) prescribed_.resize(x_.size(), 0);
  if (!outlet_.empty()) outlet_.resize(x_.size(), 0);
  if (!outlet_p_.empty()) outlet_p_.resize(x_.size(), 0.0);
}

template <int D>
void FlowSolver<D>::reset_particles(std::vector<Vec<D>> x, std::vector<Vec<D>> u, std::vector<double> p) {
  if (p.size() != x.size()) throw Error("flow: positions and pressures differ in size");
  reset_particles(std::move(x), std::move(u));
  p_ = std::move(p);
}

template void FlowSolver<2>::reset_particles(std::vector<Vec<2>>, std::vector<Vec<2>>);
template void FlowSolver<3>::reset_particles(std::vector<Vec<3>>, std::vector<Vec<3>>);
template void FlowSolver<2>::reset_particles(std::vector<Vec<2>>, std::vector<Vec<2>>, std::vector<double>);
template void FlowSolver<3>::reset_particles(std::vector<Vec<3>>, std::vector<Vec<3>>, std::vector<double>);

}  // namespace pamg::mps::flow
