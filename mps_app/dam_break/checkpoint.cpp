// The dam break's checkpoint content: the Simulation's state (everything the next step reads,
// so that a resumed run is bitwise the uninterrupted one at the same thread count).
#include <cstdint>

#include "common/checkpoint_file.hpp"
#include "dam_break/simulation.hpp"
#include "pamg/error.hpp"

namespace pamg::mps::dam_break {

void Simulation::save_state(CheckpointWriter& w) const {
  w.put_points("position", set_.position);
  w.put_points("velocity", set_.velocity);
  w.put("pressure", set_.pressure);
  w.put("kind", set_.kind);
  w.put("id", id_);
  w.put("number_density", n_);
  w.put("fluid_neighbors", fluid_neighbors_);
  // The neighbour list carried into the next step (built at r* of the last step, not at the
  // current positions: rebuilding it here would change the next step's viscosity pairs).
  w.put("neighbors_valid", static_cast<std::uint8_t>(nbr_valid_));
  w.put("neighbors_rows", nbr_.rows);
  w.put("neighbors_cols", nbr_.cols);
  w.put("neighbors_row_ptr", nbr_.row_ptr);
  w.put("neighbors_col", nbr_.col);
  w.put("t", t_);
  w.put("steps", steps_);
  w.put("last_dt", last_dt_);
}

void Simulation::load_state(CheckpointReader& r) {
  auto position = r.get_points<2>("position");
  auto velocity = r.get_points<2>("velocity");
  auto pressure = r.get_vector<double>("pressure");
  auto kind = r.get_vector<particles::Kind>("kind");
  auto id = r.get_vector<long long>("id");
  auto n = r.get_vector<double>("number_density");
  auto fluid_neighbors = r.get_vector<int>("fluid_neighbors");
  const std::size_t count = set_.position.size();
  if (position.size() != count || velocity.size() != count || pressure.size() != count ||
      kind.size() != count || id.size() != count || n.size() != count ||
      fluid_neighbors.size() != count)
    throw Error("checkpoint: " + std::to_string(position.size()) + " particles, the scene builds " +
                std::to_string(count));
  const bool valid = r.get<std::uint8_t>("neighbors_valid") != 0;
  particles::NeighborList nbr;
  nbr.rows = r.get<index_t>("neighbors_rows");
  nbr.cols = r.get<index_t>("neighbors_cols");
  nbr.row_ptr = r.get_vector<offset_t>("neighbors_row_ptr");
  nbr.col = r.get_vector<index_t>("neighbors_col");
  if (valid) {
    // The list is used unchecked by the next step: check that it is one.
    bool ok = nbr.rows == static_cast<index_t>(count) && nbr.cols == nbr.rows &&
              nbr.row_ptr.size() == count + 1 && nbr.row_ptr[0] == 0 &&
              nbr.row_ptr.back() == static_cast<offset_t>(nbr.col.size());
    for (std::size_t i = 0; ok && i < count; ++i) ok = nbr.row_ptr[i] <= nbr.row_ptr[i + 1];
    for (std::size_t k = 0; ok && k < nbr.col.size(); ++k)
      ok = nbr.col[k] >= 0 && nbr.col[k] < nbr.rows;
    if (!ok) throw Error("checkpoint: the stored neighbour list is not valid for the particles");
  }
  t_ = r.get<double>("t");
  steps_ = r.get<long long>("steps");
  last_dt_ = r.get<double>("last_dt");
  set_.position = std::move(position);
  set_.velocity = std::move(velocity);
  set_.pressure = std::move(pressure);
  set_.kind = std::move(kind);
  id_ = std::move(id);
  n_ = std::move(n);
  fluid_neighbors_ = std::move(fluid_neighbors);
  nbr_ = std::move(nbr);
  nbr_valid_ = valid;
}

}  // namespace pamg::mps::dam_break
