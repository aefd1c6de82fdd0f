#pragma once
// Packing state at the peak of a cycle (Sec. III, Fig. 2; Sec. II's interpenetration):
// mean coordination with and without rattlers, porosity, mean interpenetration. Pure functions
// of a /peak configuration; docs/ANALYSIS.md defines each one.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "analyzer/report.hpp"
#include "analyzer/run_data.hpp"

namespace gs::analysis {

// A contact bears force when its normal force is positive (the dashpot may hold a touching
// pair at fn = 0; such a contact transmits nothing).
bool bears_force(double normal_force);

struct Coordination {
  std::size_t grains = 0;
  std::size_t contacts = 0;      // grain-grain contacts bearing force
  double Z = 0;                  // 2 contacts / grains: rattlers included, walls excluded
  std::vector<std::int64_t> contacts_per_grain;  // force-bearing contacts incl. walls
  std::vector<bool> rattler;
  std::size_t rattlers = 0;
  std::size_t backbone_contacts = 0;  // grain-grain contacts between two non-rattlers
  double Z_without_rattlers = 0;      // 2 backbone_contacts / (grains - rattlers); walls excluded
};

// Rattler rule for frictional disks: a grain with fewer than 2 force-bearing contacts
// (grain-grain and grain-wall contacts alike) cannot be in stable equilibrium, so it carries
// no load; remove it with its contacts and repeat until no grain falls below 2.
Coordination coordination(const Peak& p);

// Area of the lens where two disks of radii r1, r2 at centre distance d overlap [m^2]
// (0 when apart, the smaller disk when one lies inside the other).
double lens_area(double r1, double r2, double d);
// Area of the part of a disk of radius r beyond a line at distance h from its centre [m^2].
double segment_area(double r, double h);

// Void fraction of the box W x (y_top - y_bottom): 1 - (sum pi r^2 - sum over contacts of the
// overlap lens - sum over wall contacts of the segment beyond the wall) / area. Exact while no
// point lies in three disks. A disk beyond a wall without a wall contact is not cut (it cannot
// be, in a simulation).
double void_fraction(const Peak& p);

// Mean interpenetration xi over the grain-grain contacts [m].
struct Interpenetration {
  std::size_t contacts = 0;
  double mean = 0, max = 0;  // [m]
};
Interpenetration interpenetration(const Peak& p);

// Adds the section "packing" and the table "packing/grains" (contacts per grain and the
// rattler flag) for the peak of the chosen cycle. sample_porosity: the /samples porosity at
// the peak, for comparison (NaN when unknown).
void add_packing(const Peak& peak, double sample_porosity, Report& report);

}  // namespace gs::analysis
