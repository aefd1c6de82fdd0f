#pragma once
// Macroscopic measures of a system (computes: they never change state).
#include <cstdint>

#include "sim/system.hpp"

namespace gs {

// Cauchy stress from contacts, sigma = (1/A) sum_c f_c (x) l_c (Sec. II; compression positive):
// f_c the force on grain i, l_c = x_i - x_j (minimum image) for grain pairs and
// l_c = x_i - (contact point on the wall) for wall contacts; A = W (y_top - y_bottom).
// At static equilibrium sigma_yy equals the wall force per width. No kinetic part.
struct Stress {
  double xx = 0, yy = 0, xy = 0, yx = 0;  // [Pa]
};
Stress contact_stress(const System& s);

// Box porosity 1 - (sum pi r^2) / (W H): overlaps counted twice. Depends on the wall gap
// alone; the compaction criterion of Sec. II (walls stop when it falls below 15 %).
double porosity(const System& s);
// Void fraction with the lens-shaped overlap of every contact (grain-grain and grain-wall)
// removed from the covered area: exact while no point lies in three disks, which holds for
// overlaps much smaller than the radii. This is the porosity the samples record.
double void_fraction(const System& s);
// Area of the lens where two disks of radii r1, r2 at distance d overlap [m^2].
double lens_area(double r1, double r2, double d);
// The same from the overlap xi = r1 + r2 - d, which the contacts know without the rounding of d.
double lens_area_of_overlap(double r1, double r2, double xi);
// Area of the circular segment of a disk of radius r cut by a line at distance h < r [m^2].
double segment_area(double r, double h);
// The same from the segment's height delta = r - h (thin segments: no cancellation).
double segment_area_of_height(double r, double delta);

// Mean coordination Z = 2 C / N over grain-grain contacts in force (fn > 0); walls excluded.
double coordination(const System& s);
std::int64_t contacts_in_force(const System& s);

// Kinetic energy, translational plus rotational [J/m].
double kinetic_energy(const System& s);

// Forces the grains exert on the walls (compression positive) [N/m]:
// bottom = sum of normal forces pushing it down, top = pushing it up.
struct WallLoad {
  double bottom = 0, top = 0, bottom_shear = 0, top_shear = 0;
};
WallLoad wall_load(const System& s);

// Largest overlap relative to the smaller radius of its contact (pairs and walls).
double max_relative_overlap(const System& s);

}  // namespace gs
