#pragma once
// Beyond the paper: the contact-fabric tensor F = <n (x) n> and its anisotropy a_c (Rothenburg
// and Bathurst 1989): a contact-orientation density 1 + a_c cos(2 (phi - phi_c)) over 180 deg
// has F's eigenvalues 1/2 +- a_c/4, so a_c = 2 (lambda_1 - lambda_2). phi_c is the major
// direction from +y towards +x, as the contact angle (folded_angle, analyzer/network.hpp).
#include <cstddef>
#include <vector>

#include "analyzer/report.hpp"
#include "analyzer/run_data.hpp"

namespace gs::analysis {

struct Fabric {
  double xx = 0, xy = 0, yy = 0;   // <n_a n_b> (trace 1)
  double a_c = 0;                  // 2 (lambda_1 - lambda_2)
  double phi_c = 0;                // major direction [rad] in (-pi/2, pi/2]
  std::size_t contacts = 0;
};
// nx, ny: unit normals, one per contact (the sign of n does not matter).
Fabric fabric_tensor(const std::vector<double>& nx, const std::vector<double>& ny);

// Contact-orientation rose: fraction of contacts per bin of phi over (-90, 90] deg divided by the
// bin width in rad times pi, so an isotropic set gives 1 in every bin and the Rothenburg-Bathurst
// form is 1 + a_c cos(2(phi - phi_c)).
struct Rose {
  std::vector<double> centre_deg, density, count;
};
Rose contact_rose(const std::vector<double>& nx, const std::vector<double>& ny, std::size_t bins = 18);

// Section "fabric": components, a_c, phi_c for all, long and short contacts; table "fabric/rose".
void add_fabric(const Peak& peak, Report& report, std::size_t bins = 18);

}  // namespace gs::analysis
