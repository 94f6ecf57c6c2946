#pragma once
// Where the incremental step's kept pressure fraction theta applies (FlowParams::pressure_keep_rows):
// every row (the step of sessions 10-12), or only the rows near the walls, theta = 1 elsewhere.
// The frozen step's unstable pressure modes (|lambda| >= 1 at theta = 1) sit in the rows that
// see the moving walls' mirrors (docs/tank.md, session 13): a global theta damps every row to
// remove a few modes, a confined one damps only those rows.
//
// A row's distance to a wall is read from its own mirrors: |x_s - wall point| of each single
// reflection (face, edge, vertex) of the source s. Mirrors exist only within the operators' radius,
// so a row that sees no mirror of such a wall is farther than that (infinity here).
#include <cstdint>
#include <limits>
#include <string_view>
#include <vector>

#include "pamg/particles/mirrors.hpp"

namespace pamg::mps::flow {

enum class KeepRows : std::uint8_t {
  all,           // theta in every row (the default: the step as before, bit for bit)
  moving_walls,  // theta in the rows within the distance of a moving body's polygons, 1 elsewhere
  walls,         // theta in the rows within the distance of any wall, 1 elsewhere
};
std::string_view to_string(KeepRows k);
// "all", "moving_walls", "walls"; pamg::Error naming `what` and the choices otherwise.
KeepRows keep_rows_from(std::string_view name, std::string_view what);

// Each source particle's smallest distance to the polygons of the bodies asked for (only_moving:
// bodies with a velocity or a rotation), over its single-reflection mirrors; infinity where it
// has none. n: the particle count.
template <int D>
std::vector<double> wall_distance(const particles::Walls<D>& walls, const std::vector<particles::Mirror<D>>& mirrors,
                                  const std::vector<particles::Vec<D>>& x, bool only_moving);

// theta per row: `theta` where rows says (within `distance` of the walls asked for; distance <= 0:
// every row that sees one of their mirrors), 1 elsewhere. Empty for KeepRows::all (the caller
// keeps its scalar path).
template <int D>
std::vector<double> pressure_keep_field(const particles::Walls<D>& walls,
                                        const std::vector<particles::Mirror<D>>& mirrors,
                                        const std::vector<particles::Vec<D>>& x, KeepRows rows, double theta,
                                        double distance);

}  // namespace pamg::mps::flow
