#pragma once
// The liquid's initial particles (docs/tank.md, session 10). fill_liquid (tank/geometry.hpp)
// keeps the lattice points at least half a spacing from every wall: a wall whose plane lies
// 0 to 0.5 l0 in front of a lattice plane then faces its first row 1 to 1.5 l0 away (a void).
// At 3e4 the disk's upper face is 0.16 l0 below the lattice plane z = 0.341 m, so the first
// row over the disk was 1.16 l0 from it, and the frozen march's slow mode sat in that plane.
//
// The wall-conforming fill keeps the lattice's columns in x and y but places each column's
// particles per liquid interval along z: every tank face is either horizontal or vertical
// (the tank is a union of z-extruded solids), so along a column the liquid is a few intervals
// [a, b] between horizontal faces (bottom, lid, the caps of the disk, hub and blades), and
// round((b - a) / l0) particles spaced evenly in each put the first one h/2 ~ l0/2 from both
// faces. Particles still closer than `clearance` to a wall (the vertical faces: tank wall,
// baffles, blade sides, hub, shaft, the disk's rim) are moved along that wall's normal out to
// `clearance` instead of being removed, unless that brings them within `min_spacing` of a
// particle already placed; such a one is tried up to 0.9 l0 out and l0/2 along the wall (then
// keeping min_spacing + 0.1 l0: it fills a hole, not a row) and removed if nothing fits. A
// plate thinner than l0 (the disk) gets one such candidate per column beside its rim.
#include <string>
#include <vector>

#include "tank/geometry.hpp"

namespace pamg::mps::tank {

struct FillRule {
  bool conforming = false;   // false: fill_liquid's lattice (the moving run's layout)
  double offset = 0.5;       // the x, y lattice planes at (i + offset) l0
  double clearance = 0.5;    // in l0: the least distance of a particle from every wall
  double min_spacing = 0.6;  // conforming: in l0, the least distance of a moved particle from any other
};

// The quasi-static run's rule from the scene (quasi_static.lattice_offset, .fill, .fill_min_spacing).
FillRule quasi_static_fill(const Scene& s);

// The moving run's rule (particles.fill): the lattice one, or the quasi-static run's conforming
// rule whatever quasi_static.fill says.
FillRule moving_fill(const Scene& s);

// The particles of `rule` at spacing l0 (the impeller at the geometry's current angle).
std::vector<pp::Vec<3>> fill_tank(const TankGeometry& g, double l0, const FillRule& rule);

// For each polygon, the largest gap (in l0) between its face and the first liquid particle in
// front of it: over sample points w on the face (every 0.25 l0), the least normal distance
// (x - w).n of a particle within 0.75 l0 of the normal through w (a square lattice of spacing l0
// has one within 0.71 l0). Samples whose point l0 in front is nearer another wall than this
// face (corners, parts covered by another solid) are skipped; a polygon without samples gets
// -1, one with no particle within 3 l0 of a sample gets 3. where: the worst sample per polygon.
// only: the polygons to sample (the others get -1); all when empty.
std::vector<double> first_row_gaps(const TankGeometry& g, const std::vector<pp::Vec<3>>& x, double l0,
                                   std::vector<pp::Vec<3>>* where = nullptr, const std::vector<index_t>& only = {});

// The smallest distance between two particles, in l0.
double min_distance(const std::vector<pp::Vec<3>>& x, double l0);

}  // namespace pamg::mps::tank
