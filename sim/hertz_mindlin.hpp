#pragma once
// Hertz-Mindlin contact with a Coulomb limit, beside the linear law of contact_law.hpp and with
// the same shape: the contact's kinematics and history in, the force and the updated tangential
// spring out. Selected per run by contact.law = "hertz_mindlin" (docs/CONTACT_LAWS.md).
//
// 2D reading (docs/CONTACT_LAWS.md): the engine's disks are of unit thickness L = 1 m, forces
// are N per m of thickness. The law applied is the 3D sphere-sphere Hertz-Mindlin law of two
// spheres of the disks' radii, its force in N read as N/m (F_2D = F_sphere / L), as in the 2D
// runs of LAMMPS, LIGGGHTS or Yade. It assumes the disks stand for a plane layer of spheres in
// point contact; it is not the line contact of two cylinders (whose stiffness is nearly linear,
// with a logarithmic correction). Masses stay those of the disks (rho pi r^2 per unit thickness).
//
// For a contact of overlap xi > 0 between grains of effective radius R* = r_i r_j / (r_i + r_j)
// (a grain on a flat wall: R* = r) and effective mass m* (m_i m_j / (m_i + m_j); wall: m_i),
// made of one material (walls too) of Young modulus E and Poisson ratio nu:
//   E* = E / (2 (1 - nu^2)),  G* = G / (2 (2 - nu)),  G = E / (2 (1 + nu))   (Johnson 1985)
//   contact radius a = sqrt(R* xi)
//   normal:     fn_el = (4/3) E* a xi,   tangent stiffness S_n = d fn_el / d xi = 2 E* a
//   tangential: k_t = 8 G* a  (Mindlin's no-slip stiffness)
//   dashpots:   gamma_n = gamma_n0 + 2 eta sqrt(m* S_n),  gamma_t = gamma_t0 + tfrac 2 eta sqrt(m* S_n)
//   fn = max(0, fn_el - gamma_n vn),  ft* = -k_t s - gamma_t vt,  Coulomb |ft| <= mu fn.
// The restitution dashpot grows as xi^(1/4), the form of Tsuji, Tanaka & Ishida (Powder Technol.
// 71, 239 (1992)) used by LIGGGHTS (gamma_n = 2 sqrt(5/6) beta sqrt(S_n m*)): with it the
// restitution does not depend on the impact velocity. eta is chosen for the restitution e of the
// clamped law exactly (sim/model.cpp, hertz_damping_for_restitution), not from LIGGGHTS's
// closed form sqrt(5/6) ln(1/e) / sqrt(ln^2 e + pi^2), which is the linear law's mapping.
#include <cmath>

#include "sim/contact_law.hpp"

namespace gs {

struct HertzMindlinLaw {
  double young_eff;  // E* of a pair of grains (and of a grain and a wall) [Pa]
  double shear_eff;  // G* [Pa]
  double mu;         // Coulomb friction coefficient
  double eta;        // restitution damping: gamma_n = gamma_n0 + 2 eta sqrt(m* S_n)
  double gamma_n0;   // constant dashpots [kg/(m s)] (damping.mode = "coefficient")
  double gamma_t0;
  double tfrac;      // gamma_t / gamma_n of the restitution dashpot
};

// What Hertz-Mindlin needs of the pair beyond its kinematics: R*, m*, and the overlap at the
// previous force evaluation (the pair list's, or the wall contact's, so it is in checkpoints).
struct ContactBodies {
  double r_eff;             // R* [m]
  double m_eff;             // m* [kg/m]
  double previous_overlap;  // [m]; <= 0: the contact is new
};

// E* and G* of two bodies of one material (E [Pa], nu).
inline double hertz_effective_young(double young, double nu) { return young / (2.0 * (1.0 - nu * nu)); }
inline double hertz_effective_shear(double young, double nu) {
  const double shear = young / (2.0 * (1.0 + nu));
  return shear / (2.0 * (2.0 - nu));
}

// Stiffnesses and dashpots of one contact at overlap xi > 0.
struct HertzContact {
  double fn_elastic;  // (4/3) E* a xi [N/m]
  double kt;          // 8 G* a [Pa]
  double gamma_n, gamma_t;
};

inline HertzContact hertz_contact(const HertzMindlinLaw& law, double xi, const ContactBodies& b) {
  const double a = std::sqrt(b.r_eff * xi);
  const double sn = 2.0 * law.young_eff * a;
  const double dash = 2.0 * law.eta * std::sqrt(b.m_eff * sn);
  return {(4.0 / 3.0) * law.young_eff * a * xi, 8.0 * law.shear_eff * a, law.gamma_n0 + dash,
          law.gamma_t0 + law.tfrac * dash};
}

// The law at a given spring elongation s (ft = -k_t s - gamma_t vt), which it does not change.
inline ContactForce hertz_mindlin_force(const ContactKinematics& c, const HertzContact& h, double mu,
                                        double spring) {
  const double fn = std::fmax(0.0, h.fn_elastic - h.gamma_n * c.vn);
  double ft = -h.kt * spring - h.gamma_t * c.vt;
  const double limit = mu * fn;
  const bool sliding = std::fabs(ft) > limit;
  if (sliding) ft = std::copysign(limit, ft);
  return {fn, ft, sliding};
}

// One velocity-Verlet time step, the counterpart of linear_spring_dashpot. The history is the
// elastic tangential displacement s, with the spring force -k_t(a) s. k_t changes with the
// contact radius, and the spring is rescaled first so that normal loading and unloading act on
// the tangential force as Mindlin & Deresiewicz's theory says (the treatment of LAMMPS's
// "mindlin_rescale/force", after Thornton, Cummins & Cleary, Powder Technol. 210, 189 (2011)):
//   loading   (a > a_old): s *= a_old / a, so k_t s is unchanged: the annulus that joins the
//             contact sticks without traction, the tangential force changes only by -k_t ds;
//   unloading (a <= a_old): s is kept, so k_t s shrinks with a: the annulus that leaves the
//             contact takes its traction with it (without this, load-unload cycles at fixed
//             tangential displacement would create energy; Walton 1993).
// Then, as in the linear law: s += vt dt, the force at s, and if sliding s = -ft / k_t.
// a_old / a = sqrt(xi_old / xi) (same R*). Out of contact (xi <= 0) the history is erased.
inline ContactForce hertz_mindlin_step(const ContactKinematics& c, const HertzMindlinLaw& law,
                                       const ContactBodies& b, double dt, double& spring) {
  if (c.overlap <= 0.0) {
    spring = 0.0;
    return {0.0, 0.0, false};
  }
  if (b.previous_overlap > 0.0 && b.previous_overlap < c.overlap)
    spring *= std::sqrt(b.previous_overlap / c.overlap);
  spring += c.vt * dt;
  const HertzContact h = hertz_contact(law, c.overlap, b);
  const ContactForce f = hertz_mindlin_force(c, h, law.mu, spring);
  if (f.sliding) spring = -f.ft / h.kt;
  return f;
}

// Elastic energy stored in a contact [J/m]: the normal part int_0^xi fn_el = (8/15) E* sqrt(R*)
// xi^(5/2) = (2/5) fn_el xi, and the tangential spring's k_t s^2 / 2 at the current k_t.
inline double hertz_mindlin_energy(const HertzMindlinLaw& law, double xi, double r_eff, double spring) {
  if (xi <= 0.0) return 0.0;
  const double a = std::sqrt(r_eff * xi);
  return (8.0 / 15.0) * law.young_eff * a * xi * xi + 4.0 * law.shear_eff * a * spring * spring;
}

}  // namespace gs
