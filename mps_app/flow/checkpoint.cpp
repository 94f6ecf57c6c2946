// The flow solver's part of a checkpoint: what its next step reads (positions, velocities, and
// the pressures that start the next PPE solve), with its clock. The rest is rebuilt by the step
// itself (mirrors, neighbours, surface flags, matrices: the backends set up afresh each step).
#include <string>

#include "common/checkpoint_file.hpp"
#include "flow/projection.hpp"
#include "pamg/error.hpp"

namespace pamg::mps::flow {

template <int D>
void FlowSolver<D>::save_state(CheckpointWriter& w) const {
  w.put_points<D>("flow_position", x_);
  w.put_points<D>("flow_velocity", u_);
  w.put("flow_pressure", p_);
  w.put("flow_time", t_);
  w.put("flow_steps", steps_);
}

template <int D>
void FlowSolver<D>::load_state(CheckpointReader& r) {
  auto x = r.get_points<D>("flow_position");
  auto u = r.get_points<D>("flow_velocity");
  auto p = r.get_vector<double>("flow_pressure");
  const double t = r.get<double>("flow_time");
  const long long steps = r.get<long long>("flow_steps");
  if (x.size() != x_.size() || u.size() != x_.size() || p.size() != x_.size())
    r.fail(std::to_string(x.size()) + " particles, the scene builds " + std::to_string(x_.size()) +
           " (a checkpoint of another scene?)");
  for (const auto& xi : x)
    if (!xi.allFinite()) r.fail("a particle position is not finite");
  x_ = std::move(x);
  u_ = std::move(u);
  p_ = std::move(p);
  t_ = t;
  steps_ = steps;
}

template void FlowSolver<2>::save_state(CheckpointWriter&) const;
template void FlowSolver<3>::save_state(CheckpointWriter&) const;
template void FlowSolver<2>::load_state(CheckpointReader&);
template void FlowSolver<3>::load_state(CheckpointReader&);

}  // namespace pamg::mps::flow
