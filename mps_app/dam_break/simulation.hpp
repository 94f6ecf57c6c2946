#pragma once
// The semi-implicit MPS dam break (Koshizuka & Oka 1996): the tank and column built from a
// Scene, the time step, and the front/height measure (compared with Martin & Moyce (1952) in
// reference.hpp). A Simulation can be stepped by hand (tests, the scaling benchmark:
// snapshot(), restore()), or run to t_end by run() (run.hpp) with the output a user sees.
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "dam_break/reference.hpp"
#include "dam_break/scene.hpp"
#include "pamg/backend.hpp"
#include "pamg/particles/assembly.hpp"
#include "pamg/particles/mirrors.hpp"
#include "pamg/particles/mps.hpp"
#include "pamg/particles/neighbors.hpp"
#include "pamg/particles/particle_set.hpp"

namespace pamg::mps {
class CheckpointWriter;
class CheckpointReader;
}  // namespace pamg::mps

namespace pamg::mps::dam_break {

using Vec2 = particles::Vec<2>;

// A run that cannot go on (unstable step, escaped or coincident particles, failed PPE); the
// message says what, at which step and for which particle.
class StopError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What one step did and what it cost (seconds).
struct StepInfo {
  double dt = 0.0;
  double courant = 0.0;       // u_max dt / l0 of the new velocities
  int ppe_iterations = 0;
  bool ppe_converged = true;
  bool ppe_fallback = false;  // solved again with the direct backend
  double ppe_residual = 0.0;
  int ppe_rows = 0;
  long long ppe_nonzeros = 0;
  std::size_t ppe_memory_bytes = 0;  // the backend's hierarchy (or factorisation) as it reports
  int retries = 0;            // adaptive steps redone with half the step
  long long collisions = 0;
  double min_distance = 1e300;  // closest fluid pair (in l0) and its particle ids
  long long closest_a = -1, closest_b = -1;
  double seconds = 0.0;        // the whole step
  double ppe_seconds = 0.0;    // backend setup + solve
  double ppe_setup_seconds = 0.0;  // the setup part of it (hierarchy, factorization)
  double ppe_cpu_seconds = 0.0;    // the same two as process CPU time (where the backend
  double ppe_setup_cpu_seconds = 0.0;  // measures it: SolveReport), free of waits for a core
  bool ppe_setup_reused = false;   // the setup carried the last step's aggregates over
  int ppe_rows_changed = -1;       // rows added plus removed since the last PPE (-1: no last)
  double search_seconds = 0.0;     // neighbour search (with mirror walls: + mirrors, visibility)
  double assembly_seconds = 0.0;
  long long mirrors = 0;           // mirror walls: the mirror particles at r*
};

struct Snapshot {
  particles::ParticleSet<2> set;
  std::vector<long long> id;
  double t = 0.0;
  long long steps = 0;
};

class Simulation {
 public:
  explicit Simulation(const Scene& scene);
  // The particles the constructor builds for a scene (fluid + wall + dummy; with mirror walls
  // the fluid only), without building.
  static long long particle_count(const Scene& scene);
  ~Simulation();

  // One time step. Throws StopError when the run cannot go on; the state is then the last good
  // one (the state before the failed step).
  StepInfo step();
  FrontSample measure() const;

  double time() const { return t_; }
  long long steps() const { return steps_; }
  double spacing() const { return l0_; }
  const Scene& scene() const { return scene_; }
  const particles::ParticleSet<2>& particles() const { return set_; }
  const std::vector<long long>& ids() const { return id_; }
  const std::vector<double>& number_density() const { return n_; }
  long long count(particles::Kind k) const;

  Snapshot snapshot() const { return {set_, id_, t_, steps_}; }
  void restore(const Snapshot& s);
  // Replaces the PPE backend (same physics, another solver); reuse as Scene::reuse.
  void set_solver(const std::string& name);
  void set_solver(const std::string& name, bool reuse);
  // The next PPE gets a full setup even when Scene::reuse would carry the aggregates over. The
  // run calls it at every checkpoint, so that a run resumed there (which starts without a
  // hierarchy) continues bitwise as the uninterrupted one.
  void rebuild_ppe() { ppe_full_setup_next_ = true; }
  // Mirror walls only (Scene::walls = mirror): these polygons instead of the tank's box, for a
  // scene of another shape given its particles by restore() (verify corner's V). The escape
  // check stays the tank's box, so the polygons must lie inside it (simulation_mirror.cpp).
  void set_walls(const particles::Walls<2>& walls);

  // The whole state a step depends on (particles, ids, time, the neighbour list carried from
  // the last step, the number density and the last step length), so that a run resumed from a
  // checkpoint continues bitwise as if it had not stopped (checkpoint.cpp).
  void save_state(CheckpointWriter& w) const;
  void load_state(CheckpointReader& r);

 private:
  struct Saved;
  StepInfo try_step(double dt);
  // The same step with mirror walls (simulation_mirror.cpp): the fluid particles only, their
  // mirrors over the tank's polygons made at r^n and again at r*.
  StepInfo try_step_mirror(double dt);
  void build_walls();
  void save_mirrors(CheckpointWriter& w) const;
  void load_mirrors(CheckpointReader& r);
  double choose_dt() const;
  // The PPE over the points x (fluid first; with mirror walls the mirrors after them, roles
  // image, options.image_of their sources), its source from n_ and u; image_constant (per
  // point, empty: none) is added to an image's value (the mirrors' hydrostatic part). Solved,
  // the fluid pressures are written to set_.pressure.
  void solve_ppe(std::span<const Vec2> x, std::span<const Vec2> u,
                 std::span<const particles::Kind> kind, const std::vector<particles::Role>& roles,
                 std::span<const index_t> image_of, std::span<const double> image_constant,
                 double dt, StepInfo& info);
  // The PPE backend's setup: a full one, or with Scene::reuse the update of the last one through
  // the particles' identities (a row continues the row of the same particle at the last setup).
  void setup_ppe(particles::LinearSystem& s, StepInfo& info);  // may take s.a over
  Params backend_params() const;
  // The end of a step: u += dt (-grad/rho + acceleration), x += dt of that change for the fluid
  // particles; the Courant number, check_state, and the clock.
  void correct(const std::vector<Vec2>& grad, const Vec2& acceleration, double dt, StepInfo& info);
  void check_state(StepInfo& info) const;

  Scene scene_;
  double l0_;
  particles::MpsParams p_density_, p_gradient_, p_laplacian_;
  particles::ParticleSet<2> set_;
  std::vector<long long> id_;
  std::vector<double> n_;
  std::vector<int> fluid_neighbors_;
  // Mirror walls with Scene::surface_pressure = half_spacing: the free-surface particles' PPE
  // values of this step (empty: all 0), made by try_step_mirror, read by solve_ppe.
  std::vector<double> surface_value_;
  particles::NeighborSearch<2> search_;
  particles::NeighborList nbr_;
  bool nbr_valid_ = false;
  // Mirror walls (Scene::walls == mirror): the tank's polygons and their mirror generator.
  std::unique_ptr<particles::Walls<2>> walls_;
  std::unique_ptr<particles::MirrorWalls<2>> mirror_walls_;
  // The mirrors of the last r* and the points (fluid, then mirrors) at r^n, moved with the
  // pressure correction: the next step's explicit part uses them with nbr_ (valid with
  // nbr_valid_), as the wall particles reuse their neighbour list.
  std::vector<particles::Mirror<2>> mirrors_;
  std::vector<Vec2> points_;
  std::unique_ptr<Backend> backend_;
  std::unique_ptr<Backend> fallback_;
  std::vector<index_t> row_of_id_;   // PPE row of each particle id at the backend's last setup
  index_t last_ppe_rows_ = 0;
  bool ppe_full_setup_next_ = true;
  double t_ = 0.0;
  long long steps_ = 0;
  double last_dt_ = 0.0;
};

}  // namespace pamg::mps::dam_break
