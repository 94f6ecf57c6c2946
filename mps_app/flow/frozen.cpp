#include "flow/frozen.hpp"

#include <algorithm>

#include "pamg/error.hpp"

namespace pamg::mps::flow {

template <int D>
FrozenStepInfo frozen_step(FlowSolver<D>& solver, const std::vector<Vec<D>>& layout,
                           const std::vector<std::uint8_t>& prescribed) {
  if (layout.size() != solver.positions().size())
    throw Error("flow: frozen_step's layout has " + std::to_string(layout.size()) + " particles, the solver " +
                std::to_string(solver.positions().size()));
  const std::vector<Vec<D>> before = solver.velocities();
  FrozenStepInfo r;
  r.step = solver.step();
  const auto& u = solver.velocities();
  for (std::size_t i = 0; i < u.size(); ++i)
    if ((prescribed.empty() || !prescribed[i]) && (u[i] - before[i]).norm() > r.max_change)
      r.max_change = (u[i] - before[i]).norm(), r.max_at = i;
  solver.reset_particles(layout, u, solver.pressures());
  return r;
}

template <int D>
std::vector<double> frozen_state(const FlowSolver<D>& solver) {
  const auto& u = solver.velocities();
  const auto& p = solver.pressures();
  std::vector<double> s((D + 1) * u.size());
  for (std::size_t i = 0; i < u.size(); ++i) {
    for (int k = 0; k < D; ++k) s[(D + 1) * i + k] = u[i][k];
    s[(D + 1) * i + D] = p[i];
  }
  return s;
}

template <int D>
void set_frozen_state(FlowSolver<D>& solver, const std::vector<Vec<D>>& layout, const std::vector<double>& s) {
  if (s.size() != (D + 1) * layout.size() || layout.size() != solver.positions().size())
    throw Error("flow: set_frozen_state got " + std::to_string(s.size()) + " values for " +
                std::to_string(layout.size()) + " particles of a solver of " +
                std::to_string(solver.positions().size()));
  std::vector<Vec<D>> u(layout.size());
  std::vector<double> p(layout.size());
  for (std::size_t i = 0; i < layout.size(); ++i) {
    for (int k = 0; k < D; ++k) u[i][k] = s[(D + 1) * i + k];
    p[i] = s[(D + 1) * i + D];
  }
  solver.reset_particles(layout, std::move(u), std::move(p));
}

template std::vector<double> frozen_state<2>(const FlowSolver<2>&);
template std::vector<double> frozen_state<3>(const FlowSolver<3>&);
template void set_frozen_state<2>(FlowSolver<2>&, const std::vector<Vec<2>>&, const std::vector<double>&);
template void set_frozen_state<3>(FlowSolver<3>&, const std::vector<Vec<3>>&, const std::vector<double>&);
template FrozenStepInfo frozen_step<2>(FlowSolver<2>&, const std::vector<Vec<2>>&, const std::vector<std::uint8_t>&);
template FrozenStepInfo frozen_step<3>(FlowSolver<3>&, const std::vector<Vec<3>>&, const std::vector<std::uint8_t>&);

}  // namespace pamg::mps::flow
