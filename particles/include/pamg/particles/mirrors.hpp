#pragma once
// Mirror particles over polygon walls, with line-of-sight (the seed's wall treatment).
//
// For a fluid particle x within `radius` of a wall polygon and in front of it, the element of
// the polygon nearest to x decides the mirror: the face's interior -> reflection through its
// plane; an edge (3D) -> through its line; a vertex -> through the point. An edge or vertex
// mirror is made only where no polygon around that element has x in its face region and the
// element is the nearest one of every polygon around it that x is in front of (so a convex
// corner gets one mirror per particle, an inner corner two face mirrors, and a convex curved
// wall of many facets one mirror, not a point mirror per vertex a few facets round). Where a face
// mirror lies in front of another face near x, that face reflects it once more (face of face:
// fills the inner corner); a mirror is never made through three or more elements. Every
// mirror needs x to see the element (the segment to it crosses no wall).
//
// Neighbours: fluid-fluid pairs must see each other; a fluid particle sees a mirror only
// through the mirror's own wall polygons (the segment crosses one of them front to back and no
// other polygon), which drops mirrors seen from the wrong side of a thin plate or past the end
// of a face. A polygon of the mirror's own body whose normal is within about 45 degrees of the
// mirror's polygons counts as its wall too (a curved wall's neighbouring facets).
#include <array>
#include <span>
#include <vector>

#include "pamg/particles/neighbors.hpp"
#include "pamg/particles/polygon_index.hpp"

namespace pamg::particles {

enum class MirrorKind : std::uint8_t { face, edge, vertex, face_face };
std::string_view to_string(MirrorKind k);

template <int D>
struct Mirror {
  index_t source = -1;      // the fluid particle mirrored
  MirrorKind kind = MirrorKind::face;
  index_t element = -1;     // face / face_face: the first polygon; edge: edge id; vertex: point id
  index_t second = -1;      // face_face: the second polygon
  Vec<D> position;
  // Vectors reflect as positions do: a tangential (slip) velocity maps by this matrix.
  Eigen::Matrix<double, D, D> reflection;
  Vec<D> wall_point;        // the midpoint of source and mirror (on the wall for one reflection)
  int body = 0;             // the body whose velocity the wall has there
};

// What the values on a mirror are.
enum class VelocityBc : std::uint8_t { no_slip, slip };

template <int D>
class MirrorWalls {
 public:
  // radius: of the operators (the mirrors needed are those within radius of a fluid particle).
  MirrorWalls(const Walls<D>& walls, double radius);

  // After the walls moved (Walls::advance).
  void update() { index_.rebuild(); }

  double radius() const { return radius_; }
  const PolygonIndex<D>& index() const { return index_; }
  // Off: the plain mirror method (no visibility test in generation or in the neighbours), kept
  // to show what the test prevents (pressure leaking through a thin plate).
  void set_line_of_sight(bool on) { line_of_sight_ = on; }
  bool line_of_sight() const { return line_of_sight_; }
  const Walls<D>& walls() const { return index_.walls(); }

  // Mirrors of the fluid particles x, in order of their source particle.
  void generate(std::span<const Vec<D>> x, std::vector<Mirror<D>>& out) const;
  std::vector<Mirror<D>> generate(std::span<const Vec<D>> x) const {
    std::vector<Mirror<D>> m;
    generate(x, m);
    return m;
  }

  // The polygons a fluid particle must see a mirror through.
  std::span<const index_t> through(const Mirror<D>& m, std::array<index_t, 2>& buffer) const;

  // Positions of fluid then mirrors (mirror k at x.size() + k), and the neighbour list over
  // them: rows of the fluid particles hold their visible neighbours (fluid and mirrors, radius
  // of the search), mirror rows are empty. Visibility as in the header comment.
  void neighbors(std::span<const Vec<D>> x, const std::vector<Mirror<D>>& mirrors,
                 NeighborSearch<D>& search, std::vector<Vec<D>>& all, NeighborList& out) const;

  // Only the visibility filter, on a list whose columns index `all` as above and whose rows are
  // the fluid particles (NeighborSearch::query of the fluid among all; a particle finding itself
  // is dropped) or all points (build; rows past the fluid are emptied). The result is square
  // over `all`. Returns the pairs removed from the fluid rows.
  offset_t filter_visible(std::span<const Vec<D>> all, index_t fluid,
                          const std::vector<Mirror<D>>& mirrors, NeighborList& nbr) const;

 private:
  PolygonIndex<D> index_;
  double radius_;
  bool line_of_sight_ = true;
};

// Values on the mirrors from those of their sources.
// Velocity: no-slip u_m = 2 u_w - u_s (the wall velocity at the mirror's wall point, so the
// mean of source and mirror moves with the wall); slip u_m = u_w + R (u_s - u_w).
template <int D>
void mirror_velocities(const Walls<D>& walls, const std::vector<Mirror<D>>& mirrors,
                       std::span<const Vec<D>> source_velocity, VelocityBc bc, std::span<Vec<D>> out);
// Pressure: zero normal gradient, plus the hydrostatic part where gravity acts:
// p_m = p_s + rho g . (x_m - x_s).
template <int D>
void mirror_pressures(const std::vector<Mirror<D>>& mirrors, std::span<const Vec<D>> source_position,
                      std::span<const double> source_pressure, double rho, const Vec<D>& gravity,
                      std::span<double> out);

}  // namespace pamg::particles
